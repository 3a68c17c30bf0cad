//! The `.rig` reader: defaults, every key into its field, every error kind
//! with its position, includes, and no panics on mangled input.

use glam::{Mat4, Vec2, Vec3};
use lightrig::rig::{self, Error, ErrorKind};
use lightrig::*;
use std::path::{Path, PathBuf};

fn parse(text: &str) -> Document {
    rig::parse_str(text, None).unwrap_or_else(|e| panic!("unexpected error:\n{e}"))
}

fn fail(text: &str) -> Error {
    match rig::parse_str(text, None) {
        Ok(doc) => panic!("expected an error, got {doc:#?}"),
        Err(e) => e,
    }
}

/// Asserts kind, 1-based line and column, key path and that the message
/// contains `message`.
#[track_caller]
fn check(e: &Error, kind: ErrorKind, line: usize, column: usize, key: &str, message: &str) {
    assert_eq!(e.kind(), kind, "kind of: {e}");
    assert_eq!(e.line(), Some(line), "line of: {e}");
    assert_eq!(e.column(), Some(column), "column of: {e}");
    assert_eq!(e.key(), key, "key of: {e}");
    assert!(
        e.message().contains(message),
        "message of: {e}\nwanted: {message}"
    );
    let span = e.span().expect("a span");
    assert!(span.end <= e.source_text().len());
}

/// The text the error's span covers.
fn spanned(e: &Error) -> &str {
    &e.source_text()[e.span().unwrap()]
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + a.abs().max(b.abs()))
}

/// A fresh scratch folder for include tests.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightrig-rig-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

mod defaults {
    use super::*;

    #[test]
    fn empty_file_is_the_default_document() {
        assert_eq!(parse(""), Document::default());
        assert_eq!(parse("# nothing\n"), Document::default());
    }

    #[test]
    fn minimal_tables_get_every_default() {
        let doc = parse(
            r#"
            [render]
            [camera]
            [[light]]
            name = "key"
            [[blocker]]
            name = "card"
            center = [0, 1, 0]
            normal = [0, 0, 1]
            width = 1
            height = 2
            [[material]]
            name = "m"
            [[object]]
            name = "ball"
            primitive = "sphere"
            "#,
        );
        assert_eq!(doc.render, RenderSettings::default());
        assert_eq!(doc.camera, CameraDesc::default());
        let light = &doc.lights[0];
        assert_eq!(light.name, "key");
        assert!(light.enabled);
        assert_eq!(light.params, LightParams::default());
        assert!(light.blockers.is_empty());
        assert_eq!(light.include, vec!["*".to_owned()]);
        assert!(light.exclude.is_empty());
        let b = &doc.blockers[0].params;
        assert_eq!(b.up, Vec3::Y);
        assert_eq!(b.edges, SideEdges::default());
        assert_eq!(b.roundness, 0.0);
        assert_eq!(b.density, 1.0);
        assert_eq!(b.color, Vec3::ZERO);
        assert_eq!(b.source, BlockerSource::Light);
        assert_eq!(
            doc.materials[0],
            MaterialDesc {
                name: "m".into(),
                ..MaterialDesc::default()
            }
        );
        let o = &doc.objects[0];
        assert_eq!(
            o.geometry,
            Geometry::Primitive(Primitive::Sphere { radius: 0.5 })
        );
        assert_eq!(o.transform, ObjectTransform::default());
        assert_eq!(o.material, None);
        assert!(o.casts_shadows);
        assert!(o.ignore_lights.is_empty());
    }

    #[test]
    fn default_up_follows_the_axis() {
        let doc = parse(
            "[[light]]\nname = \"a\"\nfrom = [0, 5, 0]\n\
             [[light]]\nname = \"b\"\nfrom = [0, 1, 5]\nto = [0, 1, 0]\n",
        );
        match &doc.lights[0].params.placement {
            Placement::LookAt { from, to, up } => {
                assert_eq!(*from, Vec3::new(0.0, 5.0, 0.0));
                assert_eq!(*to, Vec3::new(0.0, 4.0, 0.0));
                assert_eq!(*up, Vec3::NEG_Z);
            }
            p => panic!("{p:?}"),
        }
        match &doc.lights[1].params.placement {
            Placement::LookAt { up, .. } => assert_eq!(*up, Vec3::Y),
            p => panic!("{p:?}"),
        }
    }

    #[test]
    fn filter_radius_defaults_per_filter() {
        let r = |f: &str| {
            parse(&format!("[render]\nfilter = \"{f}\"\n"))
                .render
                .filter
        };
        assert_eq!(r("box"), PixelFilter::Box);
        assert_eq!(r("triangle"), PixelFilter::Triangle { radius: 1.0 });
        assert_eq!(r("gaussian"), PixelFilter::Gaussian { radius: 1.5 });
    }
}

mod keys {
    use super::*;

    #[test]
    fn every_light_key_reaches_its_field() {
        let doc = parse(
            r#"
            [[blocker]]
            name = "card"
            center = [0, 1, 0]
            normal = [0, 0, 1]
            width = 1
            height = 1
            [[blocker]]
            name = "flag"
            center = [0, 2, 0]
            normal = [0, 0, 1]
            width = 1
            height = 1

            [[light]]
            name = "key"
            enabled = false
            from = [1, 2, 3]
            to = [0, 0, 0]
            up = [0, 0, 1]
            shape = "superellipse"
            width = 0.3
            height = 0.2
            width_edge = 0.05
            height_edge = 0.04
            left_edge = 0.11
            bottom_edge = 0.12
            roundness = 0.25
            edge_curve = "smootherstep"
            shear = [0.1, -0.2]
            lamp_width = 0.5
            lamp_height = 0.6
            lamp_width_edge = 0.07
            lamp_height_edge = 0.08
            cuton = 1
            cuton_edge = 0.5
            cutoff = 10
            cutoff_edge = 2
            beam_distribution = 3
            falloff = 2
            falloff_distance = 4
            max_intensity = 9
            intensity = 1.5
            intensity_at = [0, 0.5, 0]
            color = [1, 0.5, 0.25]
            ultraviolet = 0.3
            id = -7
            ambient = 0.1
            diffuse = 0.9
            specular = 0.2
            rays = "parallel"
            blockers = ["flag", "card"]
            include = ["chair*", "table"]
            exclude = "floor"
            "#,
        );
        let l = &doc.lights[0];
        let expected = LightDesc {
            name: "key".into(),
            enabled: false,
            params: LightParams {
                placement: Placement::LookAt {
                    from: Vec3::new(1.0, 2.0, 3.0),
                    to: Vec3::ZERO,
                    up: Vec3::Z,
                },
                shape: Some(ShapeParams {
                    width: 0.3,
                    height: 0.2,
                    edges: SideEdges {
                        left: 0.11,
                        right: 0.05,
                        top: 0.04,
                        bottom: 0.12,
                    },
                    roundness: 0.25,
                    edge_curve: EdgeCurve::Smootherstep,
                    shear: Vec2::new(0.1, -0.2),
                    lamp_width: 0.5,
                    lamp_height: 0.6,
                    lamp_edges: SideEdges::symmetric(0.07, 0.08),
                }),
                cut: CutParams {
                    cuton: Some(1.0),
                    cuton_edge: 0.5,
                    cutoff: Some(10.0),
                    cutoff_edge: 2.0,
                    edge_curve: EdgeCurve::Smootherstep,
                },
                beam_distribution: 3.0,
                falloff: 2.0,
                falloff_distance: 4.0,
                max_intensity: Some(9.0),
                intensity: 1.5,
                intensity_at: Some(Vec3::new(0.0, 0.5, 0.0)),
                color: Vec3::new(1.0, 0.5, 0.25),
                ultraviolet: 0.3,
                id: -7,
                ambient: 0.1,
                diffuse: 0.9,
                specular: 0.2,
                rays: Rays::Parallel,
            },
            blockers: vec!["flag".into(), "card".into()],
            include: vec!["chair*".into(), "table".into()],
            exclude: vec!["floor".into()],
            ..LightDesc::default()
        };
        assert_eq!(*l, expected);
    }

    #[test]
    fn angle_is_degrees_and_sets_width_and_height() {
        let doc = parse("[[light]]\nname = \"k\"\nangle = 30\n");
        let s = doc.lights[0].params.shape.unwrap();
        assert!(close(s.width, 30f32.to_radians().tan()), "{}", s.width);
        assert_eq!(s.width, s.height);
    }

    #[test]
    fn transform_is_row_major_world_from_light() {
        let doc = parse(
            "[[light]]\nname = \"k\"\ntransform = [[1, 0, 0, 5], [0, 0, 1, 6], [0, -1, 0, 7], \
             [0, 0, 0, 1]]\n",
        );
        let Placement::Matrix(m) = doc.lights[0].params.placement else {
            panic!()
        };
        assert_eq!(m.transform_point3(Vec3::ZERO), Vec3::new(5.0, 6.0, 7.0));
        // Light +Z (its axis) goes to world −Y... no: column 2 is (0, 1, 0).
        assert_eq!(m.transform_vector3(Vec3::Z), Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(m.transform_vector3(Vec3::Y), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(m.row(3), glam::Vec4::W);
        assert_ne!(m, Mat4::IDENTITY);
    }

    #[test]
    fn shapeless_and_ray_directions() {
        let doc = parse(
            "[[light]]\nname = \"a\"\nshape = \"none\"\nray_direction = [0, -1, 0]\n\
             [[light]]\nname = \"b\"\nrays = \"parallel\"\nray_direction = [1, -1, 0]\n\
             [[light]]\nname = \"c\"\nrays = \"radial\"\n",
        );
        assert_eq!(doc.lights[0].params.shape, None);
        assert_eq!(doc.lights[0].params.rays, Rays::ParallelTo(Vec3::NEG_Y));
        assert_eq!(
            doc.lights[1].params.rays,
            Rays::ParallelTo(Vec3::new(1.0, -1.0, 0.0))
        );
        assert_eq!(doc.lights[2].params.rays, Rays::Radial);
    }

    #[test]
    fn every_blocker_key_reaches_its_field() {
        let doc = parse(
            r#"
            [[blocker]]
            name = "card"
            center = [1, 2, 3]
            normal = [0, 0, -1]
            up = [1, 0, 0]
            width = 0.5
            height = 0.25
            width_edge = 0.1
            height_edge = 0.2
            top_edge = 0.3
            right_edge = 0.4
            roundness = 0.5
            edge_curve = "linear"
            density = 0.75
            color = [0.2, 0.1, 0]
            origin = [4, 5, 6]
            [[blocker]]
            name = "flag"
            center = [0, 0, 0]
            normal = [0, 1, 0]
            width = 1
            height = 1
            direction = [0, -1, 0]
            "#,
        );
        assert_eq!(
            doc.blockers[0],
            BlockerDesc {
                name: "card".into(),
                params: BlockerParams {
                    center: Vec3::new(1.0, 2.0, 3.0),
                    normal: Vec3::NEG_Z,
                    up: Vec3::X,
                    width: 0.5,
                    height: 0.25,
                    edges: SideEdges {
                        left: 0.1,
                        right: 0.4,
                        top: 0.3,
                        bottom: 0.2
                    },
                    roundness: 0.5,
                    edge_curve: EdgeCurve::Linear,
                    density: 0.75,
                    color: Vec3::new(0.2, 0.1, 0.0),
                    source: BlockerSource::Point(Vec3::new(4.0, 5.0, 6.0)),
                },
            }
        );
        let flag = &doc.blockers[1].params;
        assert_eq!(flag.source, BlockerSource::Direction(Vec3::NEG_Y));
        // The normal is +Y, so the default up falls back to +Z.
        assert_eq!(flag.up, Vec3::Z);
    }

    #[test]
    fn render_camera_material_object_keys() {
        let doc = parse(
            r#"
            [render]
            width = 320
            height = 200
            spp = 16
            filter = "gaussian"
            filter_radius = 2
            background = [0.1, 0.2, 0.3]
            [camera]
            from = [0, 0, 10]
            to = [0, 0, 0]
            up = [0, 1, 0]
            projection = "orthographic"
            ortho_height = 4
            [[material]]
            name = "glow"
            color = [1, 0, 0]
            ka = 0.5
            kd = 0.6
            ks = 0.7
            roughness = 0.3
            specular_color = [0, 1, 0]
            fluorescence = [0, 0, 2]
            [[object]]
            name = "crate"
            primitive = "box"
            size = [1, 2, 3]
            translate = [1, 0, 0]
            rotate = [90, 0, 180]
            scale = 2
            material = "glow"
            casts_shadows = false
            ignore_lights = ["fill*"]
            [[object]]
            name = "teapot"
            mesh = "meshes/teapot.obj"
            scale = [1, -1, 1]
            "#,
        );
        assert_eq!(
            doc.render,
            RenderSettings {
                width: 320,
                height: 200,
                spp: 16,
                filter: PixelFilter::Gaussian { radius: 2.0 },
                background: Vec3::new(0.1, 0.2, 0.3),
            }
        );
        assert_eq!(
            doc.camera.projection,
            CameraProjection::Orthographic { height: 4.0 }
        );
        assert_eq!(doc.camera.from, Vec3::new(0.0, 0.0, 10.0));
        let m = &doc.materials[0];
        assert_eq!((m.ka, m.kd, m.ks, m.roughness), (0.5, 0.6, 0.7, 0.3));
        assert_eq!(m.color, Vec3::X);
        assert_eq!(m.specular_color, Vec3::Y);
        assert_eq!(m.fluorescence, Vec3::new(0.0, 0.0, 2.0));
        let o = &doc.objects[0];
        assert_eq!(
            o.geometry,
            Geometry::Primitive(Primitive::Box {
                size: Vec3::new(1.0, 2.0, 3.0)
            })
        );
        assert_eq!(o.transform.translate, Vec3::X);
        assert!(close(o.transform.rotate.x, std::f32::consts::FRAC_PI_2));
        assert!(close(o.transform.rotate.z, std::f32::consts::PI));
        assert_eq!(o.transform.scale, Vec3::splat(2.0));
        assert_eq!(o.material.as_deref(), Some("glow"));
        assert!(!o.casts_shadows);
        assert_eq!(o.ignore_lights, vec!["fill*".to_owned()]);
        assert_eq!(
            doc.objects[1].geometry,
            Geometry::Mesh(PathBuf::from("meshes/teapot.obj"))
        );
        assert_eq!(doc.objects[1].transform.scale, Vec3::new(1.0, -1.0, 1.0));
    }

    #[test]
    fn perspective_fov_is_degrees() {
        let doc = parse("[camera]\nfov = 90\n");
        assert_eq!(
            doc.camera.projection,
            CameraProjection::Perspective {
                fov_y: std::f32::consts::FRAC_PI_2
            }
        );
    }

    #[test]
    fn every_primitive_and_its_keys() {
        let doc = parse(
            r#"
            [[object]]
            name = "p"
            primitive = "plane"
            size = 3
            [[object]]
            name = "b"
            primitive = "box"
            size = 2
            [[object]]
            name = "c"
            primitive = "cylinder"
            radius = 1
            height = 2
            [[object]]
            name = "k"
            primitive = "cone"
            height = 3
            [[object]]
            name = "d"
            primitive = "disk"
            radius = 4
            [[object]]
            name = "t"
            primitive = "torus"
            major_radius = 2
            minor_radius = 0.5
            "#,
        );
        let g: Vec<Geometry> = doc.objects.iter().map(|o| o.geometry.clone()).collect();
        use Primitive as P;
        assert_eq!(
            g,
            vec![
                Geometry::Primitive(P::Plane { size: 3.0 }),
                Geometry::Primitive(P::Box {
                    size: Vec3::splat(2.0)
                }),
                Geometry::Primitive(P::Cylinder {
                    radius: 1.0,
                    height: 2.0
                }),
                Geometry::Primitive(P::Cone {
                    radius: 0.5,
                    height: 3.0
                }),
                Geometry::Primitive(P::Disk { radius: 4.0 }),
                Geometry::Primitive(P::Torus {
                    major_radius: 2.0,
                    minor_radius: 0.5
                }),
            ]
        );
    }

    #[test]
    fn integers_and_toml_number_forms_are_numbers() {
        let doc = parse("[[light]]\nname = \"k\"\nintensity = 1_000\nfalloff = 2e0\nid = 0x10\n");
        let p = &doc.lights[0].params;
        assert_eq!(p.intensity, 1000.0);
        assert_eq!(p.falloff, 2.0);
        assert_eq!(p.id, 16);
    }

    #[test]
    fn the_probe_example_reads() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/probe.rig");
        let doc = rig::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let names: Vec<&str> = doc.lights.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["key", "barn", "fill", "sun"]);
        assert_eq!(doc.lights[0].blockers, ["card"]);
        assert!(doc.lights[0].params.cut.cutoff.is_some());
        let barn = doc.lights[1].params.shape.unwrap();
        assert_eq!(barn.roundness, 0.2);
        assert_ne!(barn.edges.left, barn.edges.right);
        assert_ne!(barn.shear, Vec2::ZERO);
        assert_eq!(doc.lights[2].params.shape, None);
        assert_eq!(doc.lights[3].params.rays, Rays::Parallel);
        assert_eq!(doc.path.as_deref(), Some(path.as_path()));
    }
}

mod errors {
    use super::*;

    #[test]
    fn unknown_key_suggests_the_closest() {
        let e = fail("[[light]]\nname = \"key\"\nwidth_egde = 0.1\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            3,
            1,
            "[[light]] \"key\" → width_egde",
            "unknown key `width_egde`",
        );
        assert_eq!(e.help(), Some("did you mean `width_edge`?"));
        assert_eq!(spanned(&e), "width_egde");
    }

    #[test]
    fn unknown_key_of_another_table_says_which() {
        let e = fail("[[light]]\nname = \"key\"\ndensity = 0.5\n");
        assert_eq!(e.kind(), ErrorKind::UnknownKey);
        assert_eq!(
            e.help(),
            Some("`density` is a key of [[blocker]], not of [[light]]")
        );
        // Not a typo of a light key: no false "did you mean `rays`?".
        let e = fail("[[light]]\nname = \"key\"\nradius = 2\n");
        assert_eq!(
            e.help(),
            Some("`radius` is a key of [[object]], not of [[light]]")
        );
        let e = fail("[[light]]\nname = \"key\"\nfalloff_dist = 2\n");
        assert_eq!(e.help(), Some("did you mean `falloff_distance`?"));
        let e = fail("[render]\ninclude = \"base.rig\"\n");
        assert!(
            e.help().unwrap().contains("before the first [table]"),
            "{e}"
        );
        let e = fail("[[lights]]\nname = \"key\"\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            1,
            3,
            "lights",
            "unknown top-level key",
        );
        assert_eq!(e.help(), Some("did you mean `[[light]]`?"));
    }

    #[test]
    fn wrong_type_points_at_the_value() {
        let e = fail("[[light]]\nname = \"key\"\nintensity = \"bright\"\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            13,
            "[[light]] \"key\" → intensity",
            "expected a number, got a string",
        );
        assert_eq!(spanned(&e), "\"bright\"");
        let e = fail("[[light]]\nname = \"key\"\ncolor = [1, true, 1]\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            13,
            "[[light]] \"key\" → color[1]",
            "expected a number, got a boolean",
        );
        let e = fail("[[light]]\nname = \"key\"\ncolor = [1, 1]\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            9,
            "[[light]] \"key\" → color",
            "expected an array of 3 numbers [r, g, b], got 2 elements",
        );
        let e = fail("[render]\nwidth = 640.5\n");
        check(
            &e,
            ErrorKind::WrongType,
            2,
            9,
            "[render] → width",
            "expected an integer",
        );
    }

    #[test]
    fn negative_width_is_out_of_range() {
        let e = fail("[[light]]\nname = \"key\"\nwidth = -0.2\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            9,
            "[[light]] \"key\" → width",
            "must be >= 0, got -0.2",
        );
    }

    #[test]
    fn nan_and_inf_are_rejected() {
        let e = fail("[[light]]\nname = \"key\"\nwidth_edge = nan\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            14,
            "[[light]] \"key\" → width_edge",
            "expected a finite number, got nan",
        );
        assert_eq!(spanned(&e), "nan");
        let e = fail("[[light]]\nname = \"key\"\nfrom = [0, -inf, 0]\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            12,
            "[[light]] \"key\" → from[1]",
            "got -inf",
        );
        let e = fail("[[light]]\nname = \"key\"\nintensity = 1e39\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            13,
            "[[light]] \"key\" → intensity",
            "32-bit",
        );
    }

    #[test]
    fn ranges_of_roundness_angle_fov_and_sizes() {
        let cases = [
            (
                "[[light]]\nname = \"k\"\nroundness = 1.5\n",
                "must be in [0, 1], got 1.5",
            ),
            (
                "[[light]]\nname = \"k\"\nangle = 90\n",
                "must be in (0, 90) degrees, got 90",
            ),
            (
                "[[light]]\nname = \"k\"\nfalloff_distance = 0\n",
                "must be > 0, got 0",
            ),
            ("[camera]\nfov = 180\n", "must be in (0, 180) degrees"),
            ("[render]\nspp = 0\n", "must be in 1..=4096, got 0"),
            ("[render]\nheight = 16385\n", "must be in 1..=16384"),
            (
                "[[blocker]]\nname = \"b\"\ncenter = [0,0,0]\nnormal = [0,0,1]\nwidth = 1\n\
              height = 1\ndensity = 2\n",
                "must be in [0, 1]",
            ),
            (
                "[[material]]\nname = \"m\"\nroughness = 0\n",
                "must be in (0, 1], got 0",
            ),
        ];
        for (text, message) in cases {
            let e = fail(text);
            assert_eq!(e.kind(), ErrorKind::OutOfRange, "{e}");
            assert!(e.message().contains(message), "{e}\nwanted: {message}");
        }
    }

    #[test]
    fn cutoff_must_follow_cuton() {
        let e = fail("[[light]]\nname = \"k\"\ncuton = 5\ncutoff = 2\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            10,
            "[[light]] \"k\" → cutoff",
            "`cutoff` (2) must be greater than `cuton` (5)",
        );
    }

    #[test]
    fn unknown_blocker_suggests_the_closest() {
        let e = fail(
            "[[blocker]]\nname = \"card\"\ncenter = [0, 1, 0]\nnormal = [0, 0, 1]\nwidth = 1\n\
             height = 1\n\n[[light]]\nname = \"key\"\nblockers = [\"card\", \"crad\"]\n",
        );
        check(
            &e,
            ErrorKind::UnknownReference,
            10,
            21,
            "[[light]] \"key\" → blockers[1]",
            "no [[blocker]] named \"crad\"",
        );
        assert_eq!(e.help(), Some("did you mean \"card\"?"));
        assert_eq!(spanned(&e), "\"crad\"");
    }

    #[test]
    fn unknown_material() {
        let e = fail("[[object]]\nname = \"o\"\nprimitive = \"box\"\nmaterial = \"steel\"\n");
        check(
            &e,
            ErrorKind::UnknownReference,
            4,
            12,
            "[[object]] \"o\" → material",
            "no [[material]] named \"steel\"",
        );
        assert_eq!(e.help(), Some("define it in a [[material]] table"));
    }

    #[test]
    fn duplicate_light_name_in_one_file() {
        let e = fail("[[light]]\nname = \"key\"\n\n[[light]]\nname = \"key\"\n");
        check(
            &e,
            ErrorKind::DuplicateName,
            5,
            8,
            "[[light]] \"key\" → name",
            "a second [[light]] named \"key\" in this file",
        );
        assert!(e.help().unwrap().contains("line 2"), "{e}");
        // Different kinds of table have separate names.
        parse("[[light]]\nname = \"x\"\n[[material]]\nname = \"x\"\n");
    }

    #[test]
    fn conflicts() {
        let e = fail("[[light]]\nname = \"k\"\nwidth = 0.3\nangle = 20\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → angle",
            "`angle` cannot be used with `width`",
        );
        let e = fail("[[light]]\nname = \"k\"\nfrom = [0, 1, 0]\ntransform = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → transform",
            "`transform` cannot be used with `from`",
        );
        let e = fail("[[light]]\nname = \"k\"\nshape = \"none\"\nroundness = 0.5\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → roundness",
            "shape = \"none\"",
        );
        let e = fail("[[light]]\nname = \"k\"\nrays = \"radial\"\nray_direction = [0, -1, 0]\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → ray_direction",
            "rays = \"radial\"",
        );
        let e = fail("[[blocker]]\nname = \"b\"\ncenter = [0,0,0]\nnormal = [0,0,1]\nwidth = 1\nheight = 1\norigin = [0,0,0]\ndirection = [0,0,1]\n");
        check(
            &e,
            ErrorKind::Conflict,
            8,
            1,
            "[[blocker]] \"b\" → direction",
            "cannot be used with `origin`",
        );
        let e = fail("[[object]]\nname = \"o\"\nprimitive = \"sphere\"\nsize = 2\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[object]] \"o\" → size",
            "primitive = \"sphere\"",
        );
        assert_eq!(e.help(), Some("a sphere takes `radius`"));
        let e = fail("[[object]]\nname = \"o\"\nprimitive = \"sphere\"\nmesh = \"a.obj\"\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[object]] \"o\" → mesh",
            "either a built-in primitive or a mesh",
        );
        let e = fail("[render]\nfilter_radius = 2\n");
        check(
            &e,
            ErrorKind::Conflict,
            2,
            1,
            "[render] → filter_radius",
            "filter = \"box\"",
        );
        let e = fail("[camera]\nprojection = \"orthographic\"\northo_height = 2\nfov = 30\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[camera] → fov",
            "orthographic",
        );
    }

    #[test]
    fn missing_keys() {
        let e = fail("[[blocker]]\nname = \"card\"\nnormal = [0, 0, 1]\nwidth = 1\nheight = 1\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[blocker]] \"card\"",
            "missing `center`",
        );
        assert_eq!(spanned(&e), "[[blocker]]");
        let e = fail("\n[[light]]\nintensity = 1\n");
        check(
            &e,
            ErrorKind::MissingKey,
            2,
            1,
            "[[light]] #1",
            "has no `name`",
        );
        let e = fail("[[object]]\nname = \"o\"\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[object]] \"o\"",
            "needs `primitive` or `mesh`",
        );
        let e = fail("[camera]\nprojection = \"orthographic\"\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[camera]",
            "missing `ortho_height`",
        );
    }

    #[test]
    fn reserved_and_bad_names() {
        for name in rig::RESERVED_NAMES {
            let e = fail(&format!("[[light]]\nname = \"{name}\"\n"));
            check(
                &e,
                ErrorKind::ReservedName,
                2,
                8,
                &format!("[[light]] \"{name}\" → name"),
                "reserved",
            );
        }
        // Case-sensitive and exact.
        parse("[[light]]\nname = \"r\"\n[[light]]\nname = \"Fog\"\n[[light]]\nname = \"key_R\"\n");
        let e = fail("[[light]]\nname = \"key.R\"\n");
        assert_eq!(e.kind(), ErrorKind::ReservedName);
        let e = fail("[[light]]\nname = \"\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            2,
            8,
            "[[light]] #1 → name",
            "empty",
        );
    }

    #[test]
    fn degenerate_placements() {
        let e = fail("[[light]]\nname = \"k\"\nfrom = [1, 2, 3]\nto = [1, 2, 3]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            4,
            6,
            "[[light]] \"k\" → to",
            "no axis",
        );
        let e = fail("[[light]]\nname = \"k\"\nfrom = [0, 5, 0]\nto = [0, 0, 0]\nup = [0, 2, 0]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            5,
            6,
            "[[light]] \"k\" → up",
            "parallel",
        );
        let e = fail("[[light]]\nname = \"k\"\nup = [0, 0, 0]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            6,
            "[[light]] \"k\" → up",
            "zero",
        );
        let e = fail(
            "[[light]]\nname = \"k\"\ntransform = [[1,0,0,0],[0,1,0,0],[0,0,0,0],[0,0,0,1]]\n",
        );
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            13,
            "[[light]] \"k\" → transform",
            "singular",
        );
        let e = fail(
            "[[light]]\nname = \"k\"\ntransform = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]\n",
        );
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            44,
            "[[light]] \"k\" → transform[3]",
            "last row",
        );
        let e = fail("[[light]]\nname = \"k\"\nray_direction = [0, 0, 0]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            17,
            "[[light]] \"k\" → ray_direction",
            "zero",
        );
        let e = fail("[camera]\nfrom = [0, 1, 0]\nto = [0, 1, 0]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            6,
            "[camera] → to",
            "same point",
        );
        let e = fail("[camera]\nfrom = [0, 5, 0]\nto = [0, 0, 0]\nup = [0, -1, 0]\n");
        check(&e, ErrorKind::Degenerate, 4, 6, "[camera] → up", "parallel");
        // Without `up`, a top-down camera rolls to −Z instead.
        let doc = parse("[camera]\nfrom = [0, 5, 0]\nto = [0, 0, 0]\n");
        assert_eq!(doc.camera.up, Vec3::NEG_Z);
        let e = fail("[[blocker]]\nname = \"b\"\ncenter = [0,0,0]\nnormal = [0,0,1]\nup = [0,0,-3]\nwidth = 1\nheight = 1\n");
        check(
            &e,
            ErrorKind::Degenerate,
            5,
            6,
            "[[blocker]] \"b\" → up",
            "parallel",
        );
        // A tiny but valid transform is not singular.
        parse("[[light]]\nname = \"k\"\ntransform = [[0.001,0,0,0],[0,0.001,0,0],[0,0,0.001,0],[0,0,0,1]]\n");
    }

    #[test]
    fn bad_words_and_globs() {
        let e = fail("[[light]]\nname = \"k\"\nedge_curve = \"smoothstpe\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            14,
            "[[light]] \"k\" → edge_curve",
            "expected one of \"smoothstep\", \"linear\", \"smootherstep\", got \"smoothstpe\"",
        );
        assert_eq!(e.help(), Some("did you mean \"smoothstep\"?"));
        let e = fail("[[light]]\nname = \"k\"\ninclude = [\"chair[\"]\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            12,
            "[[light]] \"k\" → include[0]",
            "bad glob",
        );
        let e = fail("[[object]]\nname = \"o\"\nmesh = \"teapot.stl\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            8,
            "[[object]] \"o\" → mesh",
            ".obj, .gltf or .glb",
        );
        let e = fail("[[object]]\nname = \"o\"\nprimitive = \"cube\"\n");
        assert_eq!(e.kind(), ErrorKind::InvalidValue);
    }

    #[test]
    fn syntax_error_has_a_position() {
        let e = fail("[render]\nwidth = = 3\n");
        assert_eq!(e.kind(), ErrorKind::Syntax);
        assert_eq!(e.line(), Some(2));
        assert_eq!(e.key(), "");
        let e = fail("[[light]]\nname = \"a\"\nname = \"b\"\n");
        check(&e, ErrorKind::Syntax, 3, 1, "", "duplicate key `name`");
    }

    #[test]
    fn display_is_file_line_column_key_message_help() {
        let e = rig::parse_str(
            "[[light]]\nname = \"key\"\nwidht = 0.3\n",
            Some(Path::new("scenes/shot.rig")),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "scenes/shot.rig:3:1: [[light]] \"key\" → widht: unknown key `widht` in [[light]]\n  \
             help: did you mean `width`?"
        );
        assert_eq!(e.file(), Some(Path::new("scenes/shot.rig")));
        let e = fail("[render]\nspp = -1\n");
        assert_eq!(
            e.to_string(),
            "<string>:2:7: [render] → spp: must be in 1..=4096, got -1"
        );
        assert_eq!(e.file(), None);
    }

    #[test]
    fn missing_file_is_io() {
        let e = rig::load(Path::new("/nonexistent/lightrig/scene.rig")).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Io);
        assert_eq!(e.file(), Some(Path::new("/nonexistent/lightrig/scene.rig")));
        assert_eq!(e.line(), None);
        assert!(std::error::Error::source(&e).is_some());
        assert!(e
            .to_string()
            .starts_with("/nonexistent/lightrig/scene.rig: cannot read"));
    }
}

mod includes {
    use super::*;

    #[test]
    fn merge_and_override_by_name() {
        let dir = scratch("merge");
        write(
            &dir,
            "base.rig",
            r#"
            [render]
            width = 100
            spp = 8
            [[light]]
            name = "key"
            angle = 20
            intensity = 2
            color = [1, 0, 0]
            [[light]]
            name = "fill"
            shape = "none"
            [[material]]
            name = "grey"
            "#,
        );
        std::fs::create_dir_all(dir.join("lights")).unwrap();
        write(
            &dir,
            "lights/more.rig",
            "[[light]]\nname = \"rim\"\nintensity = 0.5\n[[object]]\nname = \"pot\"\nmesh = \"pot.glb\"\n",
        );
        let shot = write(
            &dir,
            "shot.rig",
            r#"
            include = ["base.rig", "lights/more.rig"]
            [render]
            width = 200
            [[light]]
            name = "key"
            width = 0.3     # replaces the included angle
            intensity = 3
            [[light]]
            name = "bounce"
            [[object]]
            name = "ball"
            primitive = "sphere"
            material = "grey"
            "#,
        );
        let doc = rig::load(&shot).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(doc.render.width, 200);
        assert_eq!(doc.render.spp, 8);
        let names: Vec<&str> = doc.lights.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["key", "fill", "rim", "bounce"]);
        let key = &doc.lights[0].params;
        assert_eq!(key.intensity, 3.0);
        assert_eq!(key.color, Vec3::X, "kept from base");
        let shape = key.shape.unwrap();
        assert_eq!(shape.width, 0.3);
        assert_eq!(shape.height, 0.5, "the default: angle was superseded");
        assert_eq!(doc.lights[1].params.shape, None);
        // The mesh resolves against the folder of the file that names it.
        assert_eq!(
            doc.objects[0].geometry,
            Geometry::Mesh(dir.join("lights").join("pot.glb"))
        );
        assert_eq!(doc.objects[1].material.as_deref(), Some("grey"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn later_keys_supersede_their_groups() {
        let dir = scratch("supersede");
        write(
            &dir,
            "base.rig",
            r#"
            [[light]]
            name = "key"
            width = 0.3
            roundness = 0.5
            from = [0, 5, 0]
            rays = "radial"
            [[object]]
            name = "o"
            primitive = "box"
            size = [1, 2, 3]
            [[blocker]]
            name = "b"
            center = [0, 0, 0]
            normal = [0, 0, 1]
            width = 1
            height = 1
            origin = [1, 1, 1]
            [camera]
            fov = 30
            [render]
            filter = "gaussian"
            filter_radius = 3
            "#,
        );
        let shot = write(
            &dir,
            "shot.rig",
            r#"
            include = "base.rig"
            [[light]]
            name = "key"
            shape = "none"
            transform = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
            ray_direction = [0, -1, 0]
            [[object]]
            name = "o"
            primitive = "sphere"
            [[blocker]]
            name = "b"
            direction = [0, 0, -1]
            [camera]
            projection = "orthographic"
            ortho_height = 3
            [render]
            filter = "box"
            "#,
        );
        let doc = rig::load(&shot).unwrap_or_else(|e| panic!("{e}"));
        let key = &doc.lights[0].params;
        assert_eq!(key.shape, None);
        assert_eq!(key.placement, Placement::Matrix(Mat4::IDENTITY));
        assert_eq!(key.rays, Rays::ParallelTo(Vec3::NEG_Y));
        assert_eq!(
            doc.objects[0].geometry,
            Geometry::Primitive(Primitive::Sphere { radius: 0.5 })
        );
        assert_eq!(
            doc.blockers[0].params.source,
            BlockerSource::Direction(Vec3::NEG_Z)
        );
        assert_eq!(
            doc.camera.projection,
            CameraProjection::Orthographic { height: 3.0 }
        );
        assert_eq!(doc.render.filter, PixelFilter::Box);
        // Without the override's keys, the same included keys now conflict.
        write(
            &dir,
            "shot.rig",
            "include = \"base.rig\"\n[[light]]\nname = \"key\"\nangle = 10\nwidth = 0.2\n",
        );
        let e = rig::load(&shot).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Conflict);
        assert_eq!(e.file(), Some(shot.as_path()));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn nested_and_diamond_includes_resolve_per_file() {
        let dir = scratch("diamond");
        std::fs::create_dir_all(dir.join("lib/sub")).unwrap();
        write(
            &dir,
            "lib/common.rig",
            "[[material]]\nname = \"grey\"\nkd = 0.5\n",
        );
        write(
            &dir,
            "lib/sub/props.rig",
            "include = \"../common.rig\"\n[[object]]\nname = \"vase\"\nmesh = \"vase.obj\"\nmaterial = \"grey\"\n",
        );
        write(
            &dir,
            "lib/lights.rig",
            "include = \"common.rig\"\n[[light]]\nname = \"key\"\n",
        );
        let shot = write(
            &dir,
            "shot.rig",
            "include = [\"lib/lights.rig\", \"lib/sub/props.rig\"]\n",
        );
        let doc = rig::load(&shot).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            doc.materials.len(),
            1,
            "a file included twice merges with itself"
        );
        assert_eq!(doc.materials[0].kd, 0.5);
        assert_eq!(
            doc.objects[0].geometry,
            Geometry::Mesh(dir.join("lib/sub").join("vase.obj"))
        );
        assert_eq!(doc.lights[0].name, "key");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn single_string_include_and_parse_str_folder() {
        let dir = scratch("single");
        write(&dir, "base.rig", "[camera]\nfov = 30\n");
        let doc = rig::parse_str(
            "include = \"base.rig\"\n[camera]\nfrom = [0, 0, 9]\n",
            Some(&dir.join("virtual.rig")),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(doc.camera.from, Vec3::new(0.0, 0.0, 9.0));
        assert_eq!(
            doc.camera.projection,
            CameraProjection::Perspective {
                fov_y: 30f32.to_radians()
            }
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn same_name_in_two_files_is_an_override_not_a_duplicate() {
        let dir = scratch("override");
        write(&dir, "a.rig", "[[light]]\nname = \"key\"\nintensity = 1\n");
        let b = write(
            &dir,
            "b.rig",
            "include = [\"a.rig\"]\n[[light]]\nname = \"key\"\nintensity = 4\n",
        );
        let doc = rig::load(&b).unwrap();
        assert_eq!(doc.lights.len(), 1);
        assert_eq!(doc.lights[0].params.intensity, 4.0);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn cycle_is_an_error() {
        let dir = scratch("cycle");
        write(&dir, "a.rig", "include = [\"b.rig\"]\n");
        write(&dir, "b.rig", "[render]\nspp = 2\ninclude = 3\n");
        write(&dir, "b.rig", "include = [\"c.rig\", \"a.rig\"]\n");
        write(&dir, "c.rig", "");
        let e = rig::load(&dir.join("a.rig")).unwrap_err();
        check(
            &e,
            ErrorKind::IncludeCycle,
            1,
            21,
            "include[1]",
            "a.rig → b.rig → a.rig",
        );
        assert_eq!(e.file(), Some(dir.join("b.rig").as_path()));
        let e = rig::load(&write(&dir, "self.rig", "include = \"self.rig\"\n")).unwrap_err();
        check(
            &e,
            ErrorKind::IncludeCycle,
            1,
            11,
            "include",
            "self.rig → self.rig",
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn error_in_an_included_file_names_that_file() {
        let dir = scratch("inner");
        let base_text = "[[light]]\nname = \"key\"\nroundness = 2\n";
        let base = write(&dir, "base.rig", base_text);
        let shot = write(&dir, "shot.rig", "include = [\"base.rig\"]\n");
        let e = rig::load(&shot).unwrap_err();
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            13,
            "[[light]] \"key\" → roundness",
            "[0, 1]",
        );
        assert_eq!(e.file(), Some(base.as_path()));
        assert_eq!(&**e.source_text(), base_text);
        // A syntax error inside an include, too.
        write(&dir, "base.rig", "[[light]\n");
        let e = rig::load(&shot).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Syntax);
        assert_eq!(e.file(), Some(base.as_path()));
        // An override in the outer file that breaks a key is the outer file's.
        write(&dir, "base.rig", "[[light]]\nname = \"key\"\n");
        let shot_text = "include = [\"base.rig\"]\n[[light]]\nname = \"key\"\nwidth = -1\n";
        write(&dir, "shot.rig", shot_text);
        let e = rig::load(&shot).unwrap_err();
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            9,
            "[[light]] \"key\" → width",
            ">= 0",
        );
        assert_eq!(e.file(), Some(shot.as_path()));
        // A reference into another file is checked after merging.
        write(&dir, "base.rig", "[[blocker]]\nname = \"card\"\ncenter = [0,0,0]\nnormal = [0,0,1]\nwidth = 1\nheight = 1\n");
        write(
            &dir,
            "shot.rig",
            "include = [\"base.rig\"]\n[[light]]\nname = \"key\"\nblockers = [\"card\"]\n",
        );
        assert_eq!(rig::load(&shot).unwrap().lights[0].blockers, ["card"]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_include_points_at_its_name() {
        let e = fail("include = [\"no/such/file.rig\"]\n");
        check(&e, ErrorKind::Io, 1, 12, "include[0]", "cannot read");
        let e = fail("include = 3\n");
        check(
            &e,
            ErrorKind::WrongType,
            1,
            11,
            "include",
            "expected a file name",
        );
        let dir = scratch("notafile");
        let e = rig::parse_str("include = \".\"\n", Some(&dir.join("x.rig"))).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Io, "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    const PROBE: &str = include_str!("../../examples/probe.rig");

    /// Characters that make TOML interesting.
    const ALPHABET: &[char] = &[
        '[', ']', '=', '"', '\'', ',', '.', '-', '+', '_', '#', '\n', ' ', '0', '1', '9', 'e', 'n',
        'a', 'i', 'f', '{', '}', 'x', 'é', '\\', ':', 't',
    ];

    fn mangle(text: &str, edits: &[(usize, u8, usize)]) -> String {
        let mut chars: Vec<char> = text.chars().collect();
        for &(pos, op, arg) in edits {
            if chars.is_empty() {
                break;
            }
            let at = pos % chars.len();
            match op % 4 {
                0 => {
                    let end = (at + arg % 12).min(chars.len());
                    chars.drain(at..end);
                }
                1 => chars.insert(at, ALPHABET[arg % ALPHABET.len()]),
                2 => chars[at] = ALPHABET[arg % ALPHABET.len()],
                _ => {
                    // Duplicate a run (repeats keys and tables).
                    let end = (at + arg % 40).min(chars.len());
                    let run: Vec<char> = chars[at..end].to_vec();
                    chars.splice(at..at, run);
                }
            }
        }
        chars.into_iter().collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        #[test]
        fn mangled_probe_never_panics(edits in prop::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..6)) {
            let text = mangle(PROBE, &edits);
            if let Err(e) = rig::parse_str(&text, None) {
                // Every error's span lies inside its text, and it displays.
                if let Some(span) = e.span() {
                    prop_assert!(span.start <= span.end && span.end <= e.source_text().len());
                    prop_assert!(e.line().unwrap() >= 1 && e.column().unwrap() >= 1);
                }
                prop_assert!(!e.to_string().is_empty());
            }
        }

        #[test]
        fn any_value_for_any_light_key_never_panics(
            key in prop::sample::select(vec![
                "from", "to", "up", "transform", "width", "angle", "roundness", "shear",
                "cutoff", "cuton", "color", "id", "rays", "ray_direction", "blockers",
                "include", "shape", "edge_curve", "intensity_at", "max_intensity",
            ]),
            value in prop::sample::select(vec![
                "nan", "-inf", "1e400", "-0.0", "0", "-1", "99999999999999999999", "\"\"",
                "\"x\"", "[]", "[1]", "[1, 2, 3]", "[[1, 2, 3, 4]]", "[nan, 0, 0]",
                "{a = 1}", "true", "1979-05-27", "[\"card\", 1]", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
            ]),
        ) {
            let text = format!("[[light]]\nname = \"k\"\n{key} = {value}\n");
            let _ = rig::parse_str(&text, None);
        }
    }
}
