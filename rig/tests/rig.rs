//! The `.rig` reader: defaults, every key into its field, every error kind
//! with its position, includes, and no panics on mangled input.

use glam::{Mat4, Vec2, Vec3};
use lightrig::*;
use lightrig_rig::*;
use lightrig_rig::{self as rig, Error, ErrorKind};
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

    #[test]
    fn visibility_defaults_to_raster() {
        assert_eq!(
            parse(
                "[render]
spp = 2
"
            )
            .render
            .visibility,
            Visibility::Raster
        );
        assert_eq!(
            parse(
                "[render]
visibility = \"raster\"
"
            )
            .render
            .visibility,
            Visibility::Raster
        );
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
            visibility = "trace"
            shading = "pixel"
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
                visibility: Visibility::Trace,
                shading: Shading::Pixel,
                frames: None,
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
            Some("`density` is a key of [fog] or [[blocker]] or [[shadow]], not of [[light]]")
        );
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"noise\"\nresolution = 64\n");
        assert_eq!(
            e.help(),
            Some("`resolution` is a key of [[shadow]], not of [[texture]]")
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
    fn shading_is_sample_or_pixel() {
        assert_eq!(parse("").render.shading, Shading::Sample);
        assert_eq!(
            parse("[render]\nshading = \"sample\"\n").render.shading,
            Shading::Sample
        );
        let e = fail("[render]\nspp = 4\nshading = \"pixle\"\n");
        assert_eq!(e.kind(), ErrorKind::InvalidValue, "{e}");
        assert_eq!(e.line(), Some(3), "{e}");
        assert_eq!(e.help(), Some("did you mean \"pixel\"?"), "{e}");
        assert_eq!(spanned(&e), "\"pixle\"");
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
        let e = fail("[render]\nvisibility = \"rastr\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            2,
            14,
            "[render] → visibility",
            "expected one of \"raster\", \"trace\", got \"rastr\"",
        );
        assert_eq!(e.help(), Some("did you mean \"raster\"?"));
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
    fn shadows_textures_and_fog_merge_across_includes() {
        let dir = scratch("shadows");
        std::fs::create_dir_all(dir.join("lib")).unwrap();
        write(
            &dir,
            "lib/base.rig",
            r#"
            [fog]
            density = 0.1
            phase = "henyey-greenstein"
            g = 0.3
            height_base = 0
            height_rate = 1
            [[shadow]]
            name = "key_shadow"
            resolution = 512
            blur = 0.01
            from = [0, 5, 0]
            to = [0, 0, 0]
            width = 0.5
            height = 0.4
            [[shadow]]
            name = "soft"
            resolution = 256
            samples = 8
            [[texture]]
            name = "leaves"
            kind = "cookie"
            file = "mattes/leaves.png"
            channel = "a"
            [[texture]]
            name = "gobo"
            kind = "slide"
            file = "gobo.png"
            "#,
        );
        let shot = write(
            &dir,
            "shot.rig",
            r#"
            include = "lib/base.rig"
            [fog]
            phase = "isotropic"   # drops the included g
            step_length = 0.5
            [[shadow]]
            name = "key_shadow"
            resolution = 2048
            angle = 30            # drops the included width and height
            [[shadow]]
            name = "soft"
            method = "raytraced"  # drops the included resolution
            soft_radius = 0.2
            [[texture]]
            name = "gobo"
            intensity = 0.5
            [[texture]]
            name = "leaves"
            kind = "noise"        # drops the included file and channel
            [[light]]
            name = "key"
            shadows = ["key_shadow", "soft"]
            textures = ["leaves", "gobo"]
            "#,
        );
        let doc = rig::load(&shot).unwrap_or_else(|e| panic!("{e}"));
        let fog = doc.fog.as_ref().unwrap();
        assert_eq!(fog.density, 0.1, "kept from base");
        assert_eq!(fog.phase, FogPhase::Isotropic);
        assert_eq!(fog.step_length, 0.5);
        assert_eq!(fog.height_falloff, Some((0.0, 1.0)));
        let key = &doc.shadows[0];
        let ShadowMethod::Map {
            resolution, blur, ..
        } = key.method
        else {
            panic!("{key:?}")
        };
        assert_eq!(resolution, 2048, "overridden");
        assert_eq!(blur, 0.01, "kept from base");
        let camera = key.camera.as_ref().unwrap();
        assert_eq!(
            camera.placement,
            Placement::LookAt {
                from: Vec3::new(0.0, 5.0, 0.0),
                to: Vec3::ZERO,
                up: Vec3::NEG_Z
            }
        );
        let half = camera.half_size.unwrap();
        assert!(close(half.x, 30f32.to_radians().tan()) && half.x == half.y);
        assert_eq!(
            doc.shadows[1].method,
            ShadowMethod::Raytraced {
                soft_radius: 0.2,
                samples: 8,
                bias: 1e-3
            }
        );
        let names: Vec<&str> = doc.textures.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["leaves", "gobo"], "order of first definition");
        assert!(matches!(doc.textures[0].kind, TextureKind::Noise { .. }));
        assert_eq!(doc.textures[0].wrap, Wrap::Repeat, "the noise default");
        // The slide's file resolves against the folder of the file that
        // names it.
        assert_eq!(
            doc.textures[1].kind,
            TextureKind::Slide {
                file: dir.join("lib").join("gobo.png")
            }
        );
        assert_eq!(doc.textures[1].intensity, 0.5);
        assert_eq!(doc.lights[0].shadows, ["key_shadow", "soft"]);
        assert_eq!(doc.lights[0].textures, ["leaves", "gobo"]);
        // Without the method override, the raytraced key meets the map's.
        write(
            &dir,
            "shot.rig",
            "include = \"lib/base.rig\"\n[[shadow]]\nname = \"soft\"\nsoft_radius = 0.2\n",
        );
        let e = rig::load(&shot).unwrap_err();
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[shadow]] \"soft\" → soft_radius",
            "method = \"map\" (the default)",
        );
        assert_eq!(e.file(), Some(shot.as_path()));
        // An error in the included shadow names the included file.
        write(
            &dir,
            "lib/base.rig",
            "[[shadow]]\nname = \"s\"\nsamples = 0\n",
        );
        write(&dir, "shot.rig", "include = \"lib/base.rig\"\n");
        let e = rig::load(&shot).unwrap_err();
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            11,
            "[[shadow]] \"s\" → samples",
            "must be in 1..=256",
        );
        assert_eq!(e.file(), Some(dir.join("lib/base.rig").as_path()));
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

    /// Every new table, with most of its keys.
    const TABLES: &str = r#"
[fog]
density = 0.1
phase = "henyey-greenstein"
g = 0.3
height_base = 0
height_rate = 0.5
[[shadow]]
name = "s"
method = "map"
resolution = 512
samples = 4
file = "maps/s.exr"
from = [0, 5, 0]
to = [0, 0, 0]
width = 0.5
height = 0.5
density = 0.8
color = [0.1, 0, 0]
include = ["torus*"]
[[texture]]
name = "c"
kind = "cookie"
file = "leaf.png"
channel = "a"
scale = [2, 2]
near_blur = 0.01
far_blur = 0.1
transform = [[1,0,0,0],[0,0,1,5],[0,-1,0,0],[0,0,0,1]]
angle = 30
[[texture]]
name = "n"
kind = "noise"
octaves = 4
offset = [0.5, 0]
[[light]]
name = "key"
from = [0, 5, 0]
shadows = ["s"]
textures = ["c", "n"]
fog_scale = 2
"#;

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

    #[test]
    fn the_unmangled_new_tables_read() {
        let doc = parse(TABLES);
        assert_eq!((doc.shadows.len(), doc.textures.len()), (1, 2));
        assert!(doc.fog.is_some());
        assert_eq!(doc.lights[0].textures, ["c", "n"]);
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
        fn mangled_new_tables_never_panic(edits in prop::collection::vec((any::<usize>(), any::<u8>(), any::<usize>()), 1..6)) {
            let text = mangle(TABLES, &edits);
            if let Err(e) = rig::parse_str(&text, None) {
                if let Some(span) = e.span() {
                    prop_assert!(span.start <= span.end && span.end <= e.source_text().len());
                    prop_assert!(e.line().unwrap() >= 1 && e.column().unwrap() >= 1);
                }
                prop_assert!(!e.to_string().is_empty());
            }
        }

        #[test]
        fn any_value_for_any_new_key_never_panics(
            key in prop::sample::select(vec![
                "method", "resolution", "samples", "file", "save", "soft_radius", "projection",
                "angle", "width", "transform", "shear", "kind", "channel", "seed", "octaves",
                "scale", "offset", "far_depth", "wrap", "color_space", "mode", "g", "phase",
                "height_rate", "shadows", "textures", "fog", "fog_scale", "surfaces",
            ]),
            table in prop::sample::select(vec![
                "[[shadow]]\nname = \"s\"\nfrom = [0, 1, 0]\n",
                "[[shadow]]\nname = \"s\"\nmethod = \"raytraced\"\n",
                "[[texture]]\nname = \"t\"\nkind = \"noise\"\n",
                "[[texture]]\nname = \"t\"\nkind = \"cookie\"\nfile = \"a.png\"\n",
                "[fog]\nphase = \"henyey-greenstein\"\n",
                "[[shadow]]\nname = \"s\"\n[[light]]\nname = \"k\"\n",
            ]),
            value in prop::sample::select(vec![
                "nan", "-inf", "1e400", "-0.0", "0", "-1", "4294967296", "99999999999999999999",
                "\"\"", "\"s\"", "\"raytraced\"", "\"parallel\"", "[]", "[1]", "[1, 2]",
                "[0, 0]", "[1, 2, 3]", "{a = 1}", "true", "false", "1979-05-27", "[\"s\", \"s\"]",
                "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
            ]),
        ) {
            let text = format!("{table}{key} = {value}\n");
            if let Err(e) = rig::parse_str(&text, None) {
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

mod shadow_table {
    use super::*;

    fn map(doc: &Document) -> ShadowMethod {
        doc.shadows[0].method.clone()
    }

    #[test]
    fn minimal_shadows_get_every_default() {
        let doc =
            parse("[[shadow]]\nname = \"s\"\n[[shadow]]\nname = \"r\"\nmethod = \"raytraced\"\n");
        assert_eq!(
            doc.shadows[0],
            ShadowDesc {
                name: "s".into(),
                method: ShadowMethod::Map {
                    resolution: 1024,
                    blur: 0.002,
                    samples: 16,
                    bias: 0.02,
                    slope_bias: 1.0,
                    file: None,
                    save: None,
                },
                camera: None,
                density: 1.0,
                color: Vec3::ZERO,
                include: vec!["*".into()],
                exclude: vec![],
            }
        );
        assert_eq!(
            doc.shadows[1].method,
            ShadowMethod::Raytraced {
                soft_radius: 0.0,
                samples: 16,
                bias: 1e-3,
            }
        );
        assert_eq!(doc.shadows[1].camera, None);
    }

    #[test]
    fn every_map_key_reaches_its_field() {
        let doc = rig::parse_str(
            r#"
            [[shadow]]
            name = "key_shadow"
            method = "map"
            resolution = 2048
            blur = 0.01
            samples = 64
            bias = 0.05
            slope_bias = 2.5
            save = "maps/key.exr"
            from = [1, 6, 2]
            to = [0, 0, 0.5]
            up = [0, 0, -1]
            projection = "parallel"
            width = 3
            height = 2
            shear = [0.1, -0.2]
            density = 0.6
            color = [0.1, 0, 0.3]
            include = ["torus", "cube*"]
            exclude = "floor"
            "#,
            Some(Path::new("/scenes/shot.rig")),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            doc.shadows[0],
            ShadowDesc {
                name: "key_shadow".into(),
                method: ShadowMethod::Map {
                    resolution: 2048,
                    blur: 0.01,
                    samples: 64,
                    bias: 0.05,
                    slope_bias: 2.5,
                    file: None,
                    save: Some(PathBuf::from("/scenes/maps/key.exr")),
                },
                camera: Some(FrameDesc {
                    placement: Placement::LookAt {
                        from: Vec3::new(1.0, 6.0, 2.0),
                        to: Vec3::new(0.0, 0.0, 0.5),
                        up: Vec3::NEG_Z,
                    },
                    projection: Projection::Parallel,
                    half_size: Some(Vec2::new(3.0, 2.0)),
                    shear: Vec2::new(0.1, -0.2),
                }),
                density: 0.6,
                color: Vec3::new(0.1, 0.0, 0.3),
                include: vec!["torus".into(), "cube*".into()],
                exclude: vec!["floor".into()],
            }
        );
        // `file` resolves against the .rig file's folder; whether it
        // exists is the renderer's to check.
        let doc = rig::parse_str(
            "[[shadow]]\nname = \"s\"\nfile = \"maps/missing.exr\"\n",
            Some(Path::new("/scenes/shot.rig")),
        )
        .unwrap();
        match map(&doc) {
            ShadowMethod::Map { file, save, .. } => {
                assert_eq!(file, Some(PathBuf::from("/scenes/maps/missing.exr")));
                assert_eq!(save, None);
            }
            m => panic!("{m:?}"),
        }
    }

    #[test]
    fn every_raytraced_key_and_a_cheated_camera() {
        let doc = parse(
            r#"
            [[shadow]]
            name = "soft"
            method = "raytraced"
            soft_radius = 0.25
            samples = 32
            bias = 0.01
            transform = [[1, 0, 0, 2], [0, 0, 1, 5], [0, -1, 0, 1], [0, 0, 0, 1]]
            angle = 45
            "#,
        );
        let s = &doc.shadows[0];
        assert_eq!(
            s.method,
            ShadowMethod::Raytraced {
                soft_radius: 0.25,
                samples: 32,
                bias: 0.01,
            }
        );
        let camera = s.camera.as_ref().unwrap();
        let Placement::Matrix(m) = camera.placement else {
            panic!("{camera:?}")
        };
        assert_eq!(m.transform_point3(Vec3::ZERO), Vec3::new(2.0, 5.0, 1.0));
        assert_eq!(camera.projection, Projection::Perspective);
        let half = camera.half_size.unwrap();
        assert!(close(half.x, 1.0) && close(half.y, 1.0), "{half}");
        assert_eq!(camera.shear, Vec2::ZERO);
        // Only `from`: the camera looks straight down, with the light's
        // default roll, and the light's window.
        let doc = parse("[[shadow]]\nname = \"s\"\nfrom = [0, 4, 0]\n");
        assert_eq!(
            doc.shadows[0].camera,
            Some(FrameDesc {
                placement: Placement::LookAt {
                    from: Vec3::new(0.0, 4.0, 0.0),
                    to: Vec3::new(0.0, 3.0, 0.0),
                    up: Vec3::NEG_Z,
                },
                projection: Projection::Perspective,
                half_size: None,
                shear: Vec2::ZERO,
            })
        );
    }

    #[test]
    fn unknown_key_suggests_the_closest() {
        let e = fail("[[shadow]]\nname = \"s\"\nresolutoin = 512\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            3,
            1,
            "[[shadow]] \"s\" → resolutoin",
            "unknown key `resolutoin` in [[shadow]]",
        );
        assert_eq!(e.help(), Some("did you mean `resolution`?"));
        let e = fail("[[shadow]]\nname = \"s\"\nsoft_radious = 1\n");
        assert_eq!(e.help(), Some("did you mean `soft_radius`?"));
    }

    #[test]
    fn a_key_of_the_other_method_is_a_conflict() {
        let e = fail("[[shadow]]\nname = \"s\"\nsoft_radius = 0.5\n");
        check(
            &e,
            ErrorKind::Conflict,
            3,
            1,
            "[[shadow]] \"s\" → soft_radius",
            "`soft_radius` cannot be used with `method = \"map\" (the default)`",
        );
        assert_eq!(
            e.help(),
            Some("set `method = \"raytraced\"` for soft ray-traced shadows")
        );
        let e = fail(
            "[[shadow]]\nname = \"s\"\nmethod = \"raytraced\"\nsamples = 4\nresolution = 512\n",
        );
        check(
            &e,
            ErrorKind::Conflict,
            5,
            1,
            "[[shadow]] \"s\" → resolution",
            "`resolution` cannot be used with `method = \"raytraced\"`: it is a key of shadow maps",
        );
        for key in [
            "blur = 0.1",
            "slope_bias = 1",
            "file = \"a.exr\"",
            "save = \"a.exr\"",
        ] {
            let e = fail(&format!(
                "[[shadow]]\nname = \"s\"\nmethod = \"raytraced\"\n{key}\n"
            ));
            assert_eq!(e.kind(), ErrorKind::Conflict, "{e}");
            assert_eq!(e.line(), Some(4), "{e}");
        }
        let e = fail("[[shadow]]\nname = \"s\"\nfile = \"a.exr\"\nsave = \"b.exr\"\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[shadow]] \"s\" → save",
            "`save` cannot be used with `file`",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nmethod = \"ray\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            10,
            "[[shadow]] \"s\" → method",
            "expected one of \"map\", \"raytraced\", got \"ray\"",
        );
    }

    #[test]
    fn ranges() {
        let cases = [
            ("density = 1.5", 11, "must be in [0, 1], got 1.5"),
            ("density = -0.1", 11, "must be in [0, 1], got -0.1"),
            ("samples = 0", 11, "must be in 1..=256, got 0"),
            ("samples = 257", 11, "must be in 1..=256, got 257"),
            ("resolution = 0", 14, "must be in 1..=16384, got 0"),
            ("resolution = 16385", 14, "must be in 1..=16384, got 16385"),
            ("blur = -1", 8, "must be >= 0"),
            ("bias = -0.01", 8, "must be >= 0"),
            ("slope_bias = nan", 14, "expected a finite number, got nan"),
            ("color = [0, -1, 0]", 13, "must be >= 0"),
        ];
        for (line, column, message) in cases {
            let e = fail(&format!("[[shadow]]\nname = \"s\"\n{line}\n"));
            let key = line.split(' ').next().unwrap();
            let path = if key == "color" {
                "[[shadow]] \"s\" → color[1]".to_owned()
            } else {
                format!("[[shadow]] \"s\" → {key}")
            };
            check(&e, ErrorKind::OutOfRange, 3, column, &path, message);
        }
        let e = fail("[[shadow]]\nname = \"s\"\nmethod = \"raytraced\"\nsoft_radius = -1\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            15,
            "[[shadow]] \"s\" → soft_radius",
            "must be >= 0",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nresolution = 512.5\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            14,
            "[[shadow]] \"s\" → resolution",
            "expected an integer",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfile = \"\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            8,
            "[[shadow]] \"s\" → file",
            "empty",
        );
    }

    #[test]
    fn camera_errors() {
        let e = fail("[[shadow]]\nname = \"s\"\nwidth = 0.5\nheight = 0.5\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[shadow]] \"s\"",
            "missing `from`",
        );
        assert!(
            e.help()
                .unwrap()
                .contains("`width` gives a shadow camera of its own"),
            "{e}"
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nwidth = 0.5\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[shadow]] \"s\"",
            "missing `height`",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nwidth = 0\nheight = 1\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            9,
            "[[shadow]] \"s\" → width",
            "must be > 0, got 0",
        );
        let e = fail(
            "[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nprojection = \"parallel\"\nangle = 30\n",
        );
        check(
            &e,
            ErrorKind::Conflict,
            5,
            1,
            "[[shadow]] \"s\" → angle",
            "`angle` cannot be used with `projection = \"parallel\"`",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nangle = 30\nheight = 1\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[shadow]] \"s\" → angle",
            "`angle` cannot be used with `height`",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nangle = 90\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            9,
            "[[shadow]] \"s\" → angle",
            "must be in (0, 90) degrees",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nto = [0, 5, 0]\n");
        check(
            &e,
            ErrorKind::Degenerate,
            4,
            6,
            "[[shadow]] \"s\" → to",
            "a shadow camera has no axis",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\ntransform = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[shadow]] \"s\" → transform",
            "a shadow camera is placed by `from`/`to`/`up` or by `transform`",
        );
        let e = fail("[[shadow]]\nname = \"s\"\nfrom = [0, 5, 0]\nprojection = \"ortho\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            4,
            14,
            "[[shadow]] \"s\" → projection",
            "expected one of \"perspective\", \"parallel\"",
        );
    }

    #[test]
    fn duplicate_shadow_name_in_one_file() {
        let e = fail("[[shadow]]\nname = \"s\"\n[[shadow]]\nname = \"s\"\n");
        check(
            &e,
            ErrorKind::DuplicateName,
            4,
            8,
            "[[shadow]] \"s\" → name",
            "a second [[shadow]] named \"s\" in this file",
        );
        // A shadow, a texture, a blocker and a light may share a name.
        parse(
            "[[shadow]]\nname = \"x\"\n[[texture]]\nname = \"x\"\nkind = \"noise\"\n\
             [[light]]\nname = \"x\"\nshadows = \"x\"\ntextures = \"x\"\n",
        );
    }
}

mod texture_table {
    use super::*;

    #[test]
    fn minimal_textures_get_every_default() {
        let doc = parse(
            "[[texture]]\nname = \"c\"\nkind = \"cookie\"\nfile = \"leaf.png\"\n\
             [[texture]]\nname = \"s\"\nkind = \"slide\"\nfile = \"slide.jpg\"\n\
             [[texture]]\nname = \"n\"\nkind = \"noise\"\n",
        );
        let common = |name: &str, kind: TextureKind, wrap: Wrap| TextureDesc {
            name: name.into(),
            kind,
            frame: None,
            intensity: 1.0,
            wrap,
            scale: Vec2::ONE,
            offset: Vec2::ZERO,
            near_blur: 0.0,
            far_blur: 0.0,
            near_depth: 0.0,
            far_depth: 10.0,
            color_space: ColorSpace::Auto,
        };
        assert_eq!(
            doc.textures,
            vec![
                common(
                    "c",
                    TextureKind::Cookie {
                        file: PathBuf::from("leaf.png"),
                        channel: Channel::Luminance,
                        invert: false,
                    },
                    Wrap::Black
                ),
                common(
                    "s",
                    TextureKind::Slide {
                        file: PathBuf::from("slide.jpg"),
                    },
                    Wrap::Black
                ),
                common(
                    "n",
                    TextureKind::Noise {
                        amplitude: 0.5,
                        frequency: 4.0,
                        offset: Vec2::ZERO,
                        octaves: 3,
                        seed: 0,
                        mode: NoiseMode::Intensity,
                    },
                    Wrap::Repeat
                ),
            ]
        );
    }

    #[test]
    fn every_cookie_key_reaches_its_field() {
        let doc = rig::parse_str(
            r#"
            [[texture]]
            name = "dapple"
            kind = "cookie"
            file = "mattes/leaves.exr"
            channel = "leaf.mask"
            invert = true
            color_space = "linear"
            intensity = 0.8
            wrap = "repeat"
            scale = [2, -3]
            offset = [0.5, 0.25]
            near_blur = 0.01
            far_blur = 0.2
            near_depth = 1
            far_depth = 20
            from = [0, 10, 0]
            to = [0, 0, 0]
            up = [1, 0, 0]
            projection = "perspective"
            width = 0.7
            height = 0.6
            shear = [0, 0.5]
            "#,
            Some(Path::new("/scenes/fig18.rig")),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            doc.textures[0],
            TextureDesc {
                name: "dapple".into(),
                kind: TextureKind::Cookie {
                    file: PathBuf::from("/scenes/mattes/leaves.exr"),
                    channel: Channel::Named("leaf.mask".into()),
                    invert: true,
                },
                frame: Some(FrameDesc {
                    placement: Placement::LookAt {
                        from: Vec3::new(0.0, 10.0, 0.0),
                        to: Vec3::ZERO,
                        up: Vec3::X,
                    },
                    projection: Projection::Perspective,
                    half_size: Some(Vec2::new(0.7, 0.6)),
                    shear: Vec2::new(0.0, 0.5),
                }),
                intensity: 0.8,
                wrap: Wrap::Repeat,
                scale: Vec2::new(2.0, -3.0),
                offset: Vec2::new(0.5, 0.25),
                near_blur: 0.01,
                far_blur: 0.2,
                near_depth: 1.0,
                far_depth: 20.0,
                color_space: ColorSpace::Linear,
            }
        );
    }

    #[test]
    fn channels_slides_and_common_shorthands() {
        let cookie = |channel: &str| {
            let doc = parse(&format!(
                "[[texture]]\nname = \"c\"\nkind = \"cookie\"\nfile = \"a.png\"\nchannel = {channel:?}\n"
            ));
            match &doc.textures[0].kind {
                TextureKind::Cookie { channel, .. } => channel.clone(),
                k => panic!("{k:?}"),
            }
        };
        assert_eq!(cookie("r"), Channel::R);
        assert_eq!(cookie("G"), Channel::G);
        assert_eq!(cookie("b"), Channel::B);
        assert_eq!(cookie("a"), Channel::A);
        assert_eq!(cookie("luminance"), Channel::Luminance);
        assert_eq!(cookie("Y"), Channel::Named("Y".into()));
        let doc = parse(
            "[[texture]]\nname = \"s\"\nkind = \"slide\"\nfile = \"/abs/slide.png\"\n\
             color_space = \"srgb\"\nwrap = \"clamp\"\nscale = 2\nnear_blur = 0.05\n",
        );
        let t = &doc.textures[0];
        assert_eq!(
            t.kind,
            TextureKind::Slide {
                file: PathBuf::from("/abs/slide.png")
            }
        );
        assert_eq!(t.color_space, ColorSpace::Srgb);
        assert_eq!(t.wrap, Wrap::Clamp);
        assert_eq!(t.scale, Vec2::splat(2.0));
        assert_eq!((t.near_blur, t.far_blur), (0.05, 0.05), "far follows near");
    }

    #[test]
    fn every_noise_key_reaches_its_field() {
        let doc = parse(
            r#"
            [[texture]]
            name = "dirt"
            kind = "noise"
            amplitude = 0.3
            frequency = 12
            offset = [0.1, 0.2]
            octaves = 8
            seed = 4294967295
            mode = "color"
            intensity = 0.5
            wrap = "black"
            scale = [1, 2]
            far_depth = 5
            "#,
        );
        let t = &doc.textures[0];
        assert_eq!(
            t.kind,
            TextureKind::Noise {
                amplitude: 0.3,
                frequency: 12.0,
                offset: Vec2::new(0.1, 0.2),
                octaves: 8,
                seed: u32::MAX,
                mode: NoiseMode::Color,
            }
        );
        assert_eq!(t.offset, Vec2::ZERO, "a noise's offset is its own");
        assert_eq!(t.intensity, 0.5);
        assert_eq!(t.wrap, Wrap::Black);
        assert_eq!(t.scale, Vec2::new(1.0, 2.0));
        assert_eq!(t.far_depth, 5.0);
        assert_eq!(t.frame, None);
    }

    #[test]
    fn unknown_key_suggests_the_closest() {
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"noise\"\nfrequncy = 3\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            4,
            1,
            "[[texture]] \"t\" → frequncy",
            "unknown key `frequncy` in [[texture]]",
        );
        assert_eq!(e.help(), Some("did you mean `frequency`?"));
    }

    #[test]
    fn missing_kind_and_file() {
        let e = fail("\n[[texture]]\nname = \"t\"\nfile = \"a.png\"\n");
        check(
            &e,
            ErrorKind::MissingKey,
            2,
            1,
            "[[texture]] \"t\"",
            "missing `kind`",
        );
        assert_eq!(spanned(&e), "[[texture]]");
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"cookie\"\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[texture]] \"t\"",
            "missing `file`",
        );
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"slide\"\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[texture]] \"t\"",
            "missing `file`",
        );
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"cookei\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            8,
            "[[texture]] \"t\" → kind",
            "expected one of \"cookie\", \"slide\", \"noise\", got \"cookei\"",
        );
        assert_eq!(e.help(), Some("did you mean \"cookie\"?"));
    }

    #[test]
    fn a_key_of_another_kind_is_a_conflict() {
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"noise\"\nfile = \"a.png\"\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[texture]] \"t\" → file",
            "`file` cannot be used with `kind = \"noise\"`",
        );
        assert_eq!(
            e.help(),
            Some("a noise takes `amplitude`, `frequency`, `octaves`, `seed`, `mode`")
        );
        let e = fail(
            "[[texture]]\nname = \"t\"\nkind = \"cookie\"\nfile = \"a.png\"\namplitude = 0.5\n",
        );
        check(
            &e,
            ErrorKind::Conflict,
            5,
            1,
            "[[texture]] \"t\" → amplitude",
            "`amplitude` cannot be used with `kind = \"cookie\"`",
        );
        let e =
            fail("[[texture]]\nname = \"t\"\nkind = \"slide\"\nfile = \"a.png\"\ninvert = true\n");
        check(
            &e,
            ErrorKind::Conflict,
            5,
            1,
            "[[texture]] \"t\" → invert",
            "`invert` cannot be used with `kind = \"slide\"`",
        );
        assert_eq!(e.help(), Some("a slide takes `file`, `color_space`"));
        let e = fail("[[texture]]\nname = \"t\"\nkind = \"noise\"\ncolor_space = \"srgb\"\n");
        assert_eq!(e.kind(), ErrorKind::Conflict, "{e}");
    }

    #[test]
    fn ranges_and_bad_values() {
        let noise = |line: &str| {
            fail(&format!(
                "[[texture]]\nname = \"t\"\nkind = \"noise\"\n{line}\n"
            ))
        };
        let cases = [
            ("amplitude = 1.5", 13, "must be in [0, 1], got 1.5"),
            ("frequency = 0", 13, "must be > 0, got 0"),
            ("octaves = 9", 11, "must be in 1..=8, got 9"),
            ("octaves = 0", 11, "must be in 1..=8, got 0"),
            ("seed = -1", 8, "must be in 0..=4294967295, got -1"),
            ("seed = 4294967296", 8, "must be in 0..=4294967295"),
            ("intensity = 2", 13, "must be in [0, 1], got 2"),
            ("near_blur = -0.1", 13, "must be >= 0"),
            ("far_blur = -1", 12, "must be >= 0"),
        ];
        for (line, column, message) in cases {
            let key = line.split(' ').next().unwrap();
            check(
                &noise(line),
                ErrorKind::OutOfRange,
                4,
                column,
                &format!("[[texture]] \"t\" → {key}"),
                message,
            );
        }
        let e = noise("scale = [1, 0]");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            9,
            "[[texture]] \"t\" → scale",
            "non-zero in s and t",
        );
        let e = noise("scale = 0");
        assert_eq!(e.kind(), ErrorKind::OutOfRange, "{e}");
        let e = noise("near_depth = 2\nfar_depth = 2");
        check(
            &e,
            ErrorKind::OutOfRange,
            5,
            13,
            "[[texture]] \"t\" → far_depth",
            "`far_depth` (2) must be greater than `near_depth` (2)",
        );
        let e = noise("near_depth = 12");
        check(
            &e,
            ErrorKind::OutOfRange,
            4,
            14,
            "[[texture]] \"t\" → near_depth",
            "`near_depth` (12) must be less than `far_depth` (10, the default)",
        );
        assert_eq!(e.help(), Some("set `far_depth` beyond it"));
        let e = noise("mode = \"colour\"");
        check(
            &e,
            ErrorKind::InvalidValue,
            4,
            8,
            "[[texture]] \"t\" → mode",
            "expected one of \"intensity\", \"color\"",
        );
        assert_eq!(e.help(), Some("did you mean \"color\"?"));
        let e = noise("wrap = \"mirror\"");
        check(
            &e,
            ErrorKind::InvalidValue,
            4,
            8,
            "[[texture]] \"t\" → wrap",
            "expected one of \"clamp\", \"repeat\", \"black\"",
        );
        let cookie = |line: &str| {
            fail(&format!(
                "[[texture]]\nname = \"t\"\nkind = \"cookie\"\nfile = \"a.png\"\n{line}\n"
            ))
        };
        let e = cookie("channel = \"luminence\"");
        check(
            &e,
            ErrorKind::InvalidValue,
            5,
            11,
            "[[texture]] \"t\" → channel",
            "got \"luminence\"",
        );
        assert_eq!(e.help(), Some("did you mean \"luminance\"?"));
        let e = cookie("channel = \"\"");
        check(
            &e,
            ErrorKind::InvalidValue,
            5,
            11,
            "[[texture]] \"t\" → channel",
            "empty",
        );
        let e = cookie("color_space = \"sRGB\"");
        check(
            &e,
            ErrorKind::InvalidValue,
            5,
            15,
            "[[texture]] \"t\" → color_space",
            "expected one of \"auto\", \"linear\", \"srgb\"",
        );
        assert_eq!(e.help(), Some("did you mean \"srgb\"?"));
        let e = cookie("from = [0, 1, 0]\nangle = 20\nprojection = \"parallel\"");
        check(
            &e,
            ErrorKind::Conflict,
            6,
            1,
            "[[texture]] \"t\" → angle",
            "projection = \"parallel\"",
        );
        let e = cookie("shear = [1]");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[[texture]] \"t\"",
            "missing `from` (where a texture frame sits)",
        );
    }
}

mod fog_table {
    use super::*;

    #[test]
    fn an_empty_fog_table_is_the_default_fog() {
        assert_eq!(parse("[fog]\n").fog, Some(FogDesc::default()));
        assert_eq!(parse("[render]\n").fog, None, "no [fog], no fog");
    }

    #[test]
    fn every_fog_key_reaches_its_field() {
        let doc = parse(
            r#"
            [fog]
            density = 0.2
            color = [0.9, 0.9, 1]
            phase = "henyey-greenstein"
            g = -0.4
            step_length = 0.05
            extinction = true
            height_base = -1
            height_rate = 0.5
            "#,
        );
        assert_eq!(
            doc.fog,
            Some(FogDesc {
                density: 0.2,
                color: Vec3::new(0.9, 0.9, 1.0),
                phase: FogPhase::HenyeyGreenstein { g: -0.4 },
                step_length: 0.05,
                extinction: true,
                height_falloff: Some((-1.0, 0.5)),
            })
        );
        let doc = parse("[fog]\nphase = \"isotropic\"\ndensity = 0\n");
        let fog = doc.fog.unwrap();
        assert_eq!(fog.phase, FogPhase::Isotropic);
        assert_eq!(fog.density, 0.0);
    }

    #[test]
    fn errors() {
        let e = fail("[fog]\ndensty = 0.1\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            2,
            1,
            "[fog] → densty",
            "unknown key `densty` in [fog]",
        );
        assert_eq!(e.help(), Some("did you mean `density`?"));
        let e = fail("[fog]\ng = 0.5\n");
        check(
            &e,
            ErrorKind::Conflict,
            2,
            1,
            "[fog] → g",
            "`g` cannot be used with `an isotropic phase`",
        );
        assert_eq!(e.help(), Some("add `phase = \"henyey-greenstein\"`"));
        let e = fail("[fog]\nphase = \"henyey-greenstein\"\n");
        check(&e, ErrorKind::MissingKey, 1, 1, "[fog]", "missing `g`");
        for g in ["1", "-1", "1.5"] {
            let e = fail(&format!("[fog]\nphase = \"henyey-greenstein\"\ng = {g}\n"));
            check(
                &e,
                ErrorKind::OutOfRange,
                3,
                5,
                "[fog] → g",
                &format!("must be in (-1, 1), got {g}"),
            );
        }
        let e = fail("[fog]\ndensity = -0.5\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            2,
            11,
            "[fog] → density",
            "must be >= 0, got -0.5",
        );
        let e = fail("[fog]\nstep_length = 0\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            2,
            15,
            "[fog] → step_length",
            "must be > 0, got 0",
        );
        let e = fail("[fog]\nheight_rate = -1\nheight_base = 0\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            2,
            15,
            "[fog] → height_rate",
            "must be >= 0",
        );
        let e = fail("[fog]\nheight_base = 2\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[fog]",
            "missing `height_rate`",
        );
        let e = fail("[fog]\nheight_rate = 2\n");
        check(
            &e,
            ErrorKind::MissingKey,
            1,
            1,
            "[fog]",
            "missing `height_base`",
        );
        let e = fail("[fog]\nphase = \"hg\"\n");
        check(
            &e,
            ErrorKind::InvalidValue,
            2,
            9,
            "[fog] → phase",
            "expected one of \"isotropic\", \"henyey-greenstein\"",
        );
        let e = fail("[fog]\nextinction = 1\n");
        check(
            &e,
            ErrorKind::WrongType,
            2,
            14,
            "[fog] → extinction",
            "expected true or false",
        );
        let e = fail("[[fog]]\ndensity = 1\n");
        assert_eq!(e.kind(), ErrorKind::WrongType, "{e}");
        assert_eq!(
            e.help(),
            Some("write a `[fog]` header line and the keys under it")
        );
    }
}

mod light_references {
    use super::*;

    const TABLES: &str = r#"
[[shadow]]
name = "key_shadow"
[[shadow]]
name = "torus_only"
include = "torus"
[[texture]]
name = "leaves"
kind = "cookie"
file = "leaves.png"
[[texture]]
name = "dirt"
kind = "noise"
"#;

    #[test]
    fn every_new_light_key_reaches_its_field() {
        let doc = parse(&format!(
            "{TABLES}[[light]]\nname = \"key\"\nshadows = [\"torus_only\", \"key_shadow\"]\n\
             textures = [\"dirt\", \"leaves\"]\nfog_scale = 2.5\n\
             [[light]]\nname = \"beam\"\nsurfaces = false\nshadows = \"key_shadow\"\n\
             [[light]]\nname = \"fill\"\nfog = false\n[[light]]\nname = \"plain\"\n"
        ));
        let key = &doc.lights[0];
        assert_eq!(key.shadows, ["torus_only", "key_shadow"], "in order");
        assert_eq!(key.textures, ["dirt", "leaves"]);
        assert!(key.fog && key.surfaces);
        assert_eq!(key.fog_scale, 2.5);
        let beam = &doc.lights[1];
        assert_eq!(beam.shadows, ["key_shadow"], "shared with the key");
        assert!(!beam.surfaces && beam.fog);
        let fill = &doc.lights[2];
        assert!(!fill.fog && fill.surfaces);
        assert_eq!(
            doc.lights[3],
            LightDesc {
                name: "plain".into(),
                ..LightDesc::default()
            }
        );
        assert_eq!(doc.lights[3].fog_scale, 1.0);
    }

    #[test]
    fn unknown_references_suggest_the_closest() {
        let e = fail(&format!(
            "{TABLES}[[light]]\nname = \"key\"\nshadows = [\"key_shadow\", \"key_shadwo\"]\n"
        ));
        check(
            &e,
            ErrorKind::UnknownReference,
            16,
            26,
            "[[light]] \"key\" → shadows[1]",
            "no [[shadow]] named \"key_shadwo\"",
        );
        assert_eq!(e.help(), Some("did you mean \"key_shadow\"?"));
        assert_eq!(spanned(&e), "\"key_shadwo\"");
        let e = fail(&format!(
            "{TABLES}[[light]]\nname = \"key\"\ntextures = \"leafs\"\n"
        ));
        check(
            &e,
            ErrorKind::UnknownReference,
            16,
            12,
            "[[light]] \"key\" → textures",
            "no [[texture]] named \"leafs\"",
        );
        assert_eq!(e.help(), Some("did you mean \"leaves\"?"));
        let e = fail(&format!(
            "{TABLES}[[light]]\nname = \"key\"\ntextures = [\"zebra\"]\n"
        ));
        assert_eq!(
            e.help(),
            Some("the textures are \"leaves\", \"dirt\""),
            "{e}"
        );
        let e = fail("[[light]]\nname = \"key\"\nshadows = [\"s\"]\n");
        check(
            &e,
            ErrorKind::UnknownReference,
            3,
            12,
            "[[light]] \"key\" → shadows[0]",
            "no [[shadow]] named \"s\"",
        );
        assert_eq!(e.help(), Some("define it in a [[shadow]] table"));
        // A shadow named like a blocker is not a blocker.
        let e = fail(&format!(
            "{TABLES}[[light]]\nname = \"key\"\nblockers = \"key_shadow\"\n"
        ));
        assert_eq!(e.kind(), ErrorKind::UnknownReference);
        assert_eq!(e.help(), Some("define it in a [[blocker]] table"));
        let e = fail(&format!(
            "{TABLES}[[light]]\nname = \"key\"\ntextures = [\"dirt\", \"dirt\"]\n"
        ));
        check(
            &e,
            ErrorKind::DuplicateName,
            16,
            21,
            "[[light]] \"key\" → textures[1]",
            "texture \"dirt\" is listed twice",
        );
        let e = fail("[[light]]\nname = \"key\"\nshadows = [1]\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            12,
            "[[light]] \"key\" → shadows[0]",
            "expected a string",
        );
    }

    #[test]
    fn fog_switch_errors() {
        let e = fail("[[light]]\nname = \"k\"\nfog = false\nfog_scale = 2\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → fog_scale",
            "`fog_scale` cannot be used with `fog = false`",
        );
        let e = fail("[[light]]\nname = \"k\"\nfog = false\nsurfaces = false\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"k\" → surfaces",
            "neither surfaces nor fog",
        );
        assert_eq!(e.help(), Some("to mute a light, write `enabled = false`"));
        let e = fail("[[light]]\nname = \"k\"\nfog_scale = -1\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            13,
            "[[light]] \"k\" → fog_scale",
            "must be >= 0, got -1",
        );
        let e = fail("[[light]]\nname = \"k\"\nfog = \"yes\"\n");
        check(
            &e,
            ErrorKind::WrongType,
            3,
            7,
            "[[light]] \"k\" → fog",
            "expected true or false",
        );
    }
}
