//! Mesh files: the shipped OBJ and glTF assets of `examples/meshes/` (made by
//! `make_meshes.py`, whose header says what each holds) and small files
//! written here for the cases they do not cover (other materials, strips,
//! sparse accessors, mirrors, errors, garbage).

use glam::{Mat4, Vec3};
use lightrig::{Placement, Rays};
use lightrig_render::mesh::{self, MeshError, MeshFile, MeshPart};
use proptest::prelude::*;
use std::f32::consts::PI;
use std::path::{Path, PathBuf};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/meshes")
        .join(name)
}

fn load(path: &Path) -> MeshFile {
    match mesh::load(path) {
        Ok(file) => file,
        Err(e) => panic!("{} should load: {e}", path.display()),
    }
}

fn load_err(path: &Path) -> MeshError {
    match mesh::load(path) {
        Ok(file) => panic!(
            "{} should not load, but gave {} parts",
            path.display(),
            file.parts.len()
        ),
        Err(e) => e,
    }
}

fn part<'a>(file: &'a MeshFile, name: &str) -> &'a MeshPart {
    let names: Vec<&str> = file.parts.iter().map(|p| p.name.as_str()).collect();
    file.parts
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no part {name:?} among {names:?}"))
}

fn write(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[track_caller]
fn assert_close(a: Vec3, b: Vec3) {
    assert!(close(a, b), "{a} is not {b}");
}

fn triangle_area(part: &MeshPart, t: [u32; 3]) -> f32 {
    let [a, b, c] = t.map(|i| part.positions[i as usize]);
    (b - a).cross(c - a).length() / 2.0
}

/// The unnormalized geometric normal (counter-clockwise winding).
fn face_normal(part: &MeshPart, t: [u32; 3]) -> Vec3 {
    let [a, b, c] = t.map(|i| part.positions[i as usize]);
    (b - a).cross(c - a)
}

fn total_area(part: &MeshPart) -> f32 {
    part.triangles.iter().map(|&t| triangle_area(part, t)).sum()
}

mod obj {
    use super::*;

    #[test]
    fn stool_groups_are_rebuilt_by_name() {
        // Each group is written in two pieces; tobj gives four models.
        let file = load(&asset("stool.obj"));
        let names: Vec<&str> = file.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["seat", "legs"]);
        // The seat's 6 quads (5 in the first piece, the bottom in the
        // second), the legs' 4 × 6 quads, two triangles each.
        assert_eq!(part(&file, "seat").triangles.len(), 12);
        assert_eq!(part(&file, "legs").triangles.len(), 48);
        assert!(file.lights.is_empty());
    }

    #[test]
    fn stool_colors_come_from_the_mtl() {
        let file = load(&asset("stool.obj"));
        assert_eq!(part(&file, "seat").color, Some(Vec3::new(0.55, 0.35, 0.2)));
        assert_eq!(part(&file, "legs").color, Some(Vec3::new(0.15, 0.15, 0.17)));
    }

    #[test]
    fn quads_are_triangulated_covering_the_same_surface() {
        let file = load(&asset("stool.obj"));
        // Box surface areas: the seat is 0.8 × 0.08 × 0.8, each leg
        // 0.06 × 0.7 × 0.06.
        let seat = 2.0 * (0.8 * 0.8 + 2.0 * 0.8 * 0.08);
        let legs = 4.0 * (2.0 * 0.06 * 0.06 + 4.0 * 0.06 * 0.7);
        assert!((total_area(part(&file, "seat")) - seat).abs() < 1e-4);
        assert!((total_area(part(&file, "legs")) - legs).abs() < 1e-4);
    }

    #[test]
    fn normals_are_kept_when_every_vertex_has_one() {
        let file = load(&asset("stool.obj"));
        let seat = part(&file, "seat");
        let normals = seat.normals.as_ref().expect("the seat has vn");
        assert_eq!(normals.len(), seat.positions.len());
        // Flat faces: each corner's normal is its face's outward normal.
        for &t in &seat.triangles {
            let n = face_normal(seat, t).normalize();
            for i in t {
                assert_close(normals[i as usize], n);
            }
        }
        assert!(part(&file, "legs").normals.is_none());
    }

    #[test]
    fn negative_indices_resolve_to_the_vertices_just_written() {
        let file = load(&asset("stool.obj"));
        let legs = part(&file, "legs");
        let (lo, hi) = legs.positions.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        assert_close(lo, Vec3::new(-0.35, 0.0, -0.35));
        assert_close(hi, Vec3::new(0.35, 0.7, 0.35));
        // Outward winding survives relative indices: every face normal
        // points away from its leg's axis or along ±y.
        for &t in &legs.triangles {
            let n = face_normal(legs, t).normalize();
            let [a, b, c] = t.map(|i| legs.positions[i as usize]);
            let centre = (a + b + c) / 3.0;
            let axis = Vec3::new(0.32 * centre.x.signum(), centre.y, 0.32 * centre.z.signum());
            let outward = if n.y.abs() > 0.5 {
                Vec3::new(0.0, if centre.y > 0.35 { 1.0 } else { -1.0 }, 0.0)
            } else {
                (centre - axis).normalize()
            };
            assert!(n.dot(outward) > 0.5, "face {t:?} faces {n}");
        }
    }

    #[test]
    fn relative_and_absolute_indices_give_the_same_mesh() {
        let dir = tempfile::tempdir().unwrap();
        let vertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n";
        let absolute = write(
            dir.path(),
            "a.obj",
            format!("{vertices}f 1 2 3 4\nf 4 3 5\n"),
        );
        let relative = write(
            dir.path(),
            "r.obj",
            format!("{vertices}f -5 -4 -3 -2\nf -2 -3 -1\n"),
        );
        let (a, r) = (load(&absolute), load(&relative));
        assert_eq!(a.parts[0].positions, r.parts[0].positions);
        assert_eq!(a.parts[0].triangles, r.parts[0].triangles);
        assert_eq!(a.parts[0].triangles.len(), 3);
    }

    #[test]
    fn vertex_colors_on_some_vertices_are_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "c.obj",
            "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 x 1\nf 1 2 3\n",
        );
        let file = load(&path);
        assert_eq!(file.parts[0].positions, [Vec3::ZERO, Vec3::X, Vec3::Y]);
    }

    #[test]
    fn ngons_become_fans() {
        let dir = tempfile::tempdir().unwrap();
        // A regular hexagon of circumradius 1.
        let mut text = String::new();
        for k in 0..6 {
            let a = k as f32 * PI / 3.0;
            text += &format!("v {} {} 0\n", a.cos(), a.sin());
        }
        text += "f 1 2 3 4 5 6\n";
        let file = load(&write(dir.path(), "hex.obj", text));
        let hex = &file.parts[0];
        assert_eq!(hex.triangles.len(), 4);
        assert!((total_area(hex) - 1.5 * 3f32.sqrt()).abs() < 1e-5);
        assert!(hex.triangles.iter().all(|&t| face_normal(hex, t).z > 0.0));
    }

    #[test]
    fn a_group_with_several_materials_is_split_by_material() {
        let dir = tempfile::tempdir().unwrap();
        write(
            dir.path(),
            "m.mtl",
            "newmtl red\nKd 1 0 0\nnewmtl grey\nKd 0.5\nnewmtl plain\nNs 10\n",
        );
        let path = write(
            dir.path(),
            "m.obj",
            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
             g box\nf 1 2 3\nusemtl red\nf 1 2 3\nusemtl grey\nf 1 2 3\nusemtl red\nf 1 2 3\n\
             g lid\nusemtl grey\nf 1 2 3\n\
             g knob\nusemtl plain\nf 1 2 3\nusemtl nosuch\nf 1 2 3\n",
        );
        let file = load(&path);
        let names: Vec<&str> = file.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "box/default",
                "box/red",
                "box/grey",
                "lid",
                "knob/plain",
                "knob/default"
            ]
        );
        assert_eq!(part(&file, "box/default").color, None);
        assert_eq!(part(&file, "box/red").color, Some(Vec3::X));
        // Both red runs of `box` end up in one part.
        assert_eq!(part(&file, "box/red").triangles.len(), 2);
        // `Kd 0.5` is grey, as the MTL format says.
        assert_eq!(part(&file, "box/grey").color, Some(Vec3::splat(0.5)));
        assert_eq!(part(&file, "lid").color, Some(Vec3::splat(0.5)));
        // A material without Kd, and an unknown material: no color.
        assert_eq!(part(&file, "knob/plain").color, None);
        assert_eq!(part(&file, "knob/default").color, None);
    }

    #[test]
    fn a_missing_material_library_only_loses_the_colors() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "m.obj",
            "mtllib nowhere.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        );
        let file = load(&path);
        assert_eq!(file.parts.len(), 1);
        assert_eq!(file.parts[0].color, None);
    }

    #[test]
    fn several_libraries_on_one_mtllib_line() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "a.mtl", "newmtl red\nKd 1 0 0\n");
        write(dir.path(), "b.mtl", "newmtl blue\nKd 0 0 1\n");
        let path = write(
            dir.path(),
            "m.obj",
            "mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n\
             g one\nusemtl blue\nf 1 2 3\ng two\nusemtl red\nf 1 2 3\n",
        );
        let file = load(&path);
        assert_eq!(part(&file, "one").color, Some(Vec3::Z));
        assert_eq!(part(&file, "two").color, Some(Vec3::X));
    }

    #[test]
    fn a_corrupt_material_library_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        // Two numbers: tobj itself would panic on this line.
        write(dir.path(), "bad.mtl", "newmtl red\nKd 1 0\n");
        let path = write(
            dir.path(),
            "m.obj",
            "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        );
        match load_err(&path) {
            MeshError::Parse { path: p, message } => {
                assert_eq!(p, path);
                assert!(message.contains("bad.mtl"), "{message}");
                assert!(message.contains("line 2"), "{message}");
            }
            e => panic!("expected a parse error, got {e}"),
        }
    }

    #[test]
    fn a_missing_file_is_an_io_error_naming_it() {
        let path = Path::new("/nonexistent/dir/stool.obj");
        match load_err(path) {
            e @ MeshError::Io { .. } => {
                let MeshError::Io { path: p, .. } = &e else {
                    unreachable!()
                };
                assert_eq!(p, path);
                assert!(e.to_string().contains("/nonexistent/dir/stool.obj"), "{e}");
            }
            e => panic!("expected an I/O error, got {e}"),
        }
    }

    #[test]
    fn corrupt_files_are_parse_errors_with_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            ("v 0 0 0\nv 1 x 0\n", "line 2"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "line 4"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", "line 4"),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-9223372036854775807 2 3\n",
                "line 5",
            ),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", "line 4"),
            ("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "line 3"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl\n", "line 5"),
            ("v 0 0 0 1 2\n", "line 1"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf\ng a\nf 1 2 3\n", "line 4"),
        ];
        for (text, line) in cases {
            let path = write(dir.path(), "bad.obj", text);
            match load_err(&path) {
                MeshError::Parse { path: p, message } => {
                    assert_eq!(p, path);
                    assert!(message.contains(line), "{text:?}: {message}");
                }
                e => panic!("{text:?}: expected a parse error, got {e}"),
            }
        }
    }

    #[test]
    fn files_without_triangles_are_no_triangles_errors() {
        let dir = tempfile::tempdir().unwrap();
        for text in [
            "",
            "# only a comment\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
            "v 0 0 0\nv 1 0 0\nl 1 2\nf 1\n",
            "g empty\n",
        ] {
            let path = write(dir.path(), "empty.obj", text);
            match load_err(&path) {
                MeshError::NoTriangles { path: p } => assert_eq!(p, path),
                e => panic!("{text:?}: expected NoTriangles, got {e}"),
            }
        }
    }

    #[test]
    fn every_truncation_of_the_stool_loads_or_fails_cleanly() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = std::fs::read(asset("stool.obj")).unwrap();
        write(
            dir.path(),
            "stool.mtl",
            std::fs::read(asset("stool.mtl")).unwrap(),
        );
        let first_face = bytes.windows(2).position(|w| w == b"f ").unwrap();
        for len in 0..=bytes.len() {
            let path = write(dir.path(), "cut.obj", &bytes[..len]);
            let result = mesh::load(&path);
            // Cut at a line end, the file is whole lines, all valid: it
            // loads once it holds a face.
            let at_line_end = len == 0 || bytes[len - 1] == b'\n';
            match result {
                Ok(file) => assert!(!file.parts.is_empty()),
                Err(MeshError::NoTriangles { .. }) => {
                    assert!(len <= first_face + 12, "cut at {len}: no triangles")
                }
                Err(MeshError::Parse { message, .. }) => {
                    assert!(!at_line_end, "cut at {len} (a line end): {message}")
                }
                Err(e) => panic!("cut at {len}: {e}"),
            }
            if at_line_end && len > first_face {
                assert!(mesh::load(&path).is_ok(), "cut at {len}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Lines of OBJ keywords with random arguments never panic.
        #[test]
        fn random_obj_lines_never_panic(
            lines in prop::collection::vec(
                "(v|vt|vn|f|l|p|g|o|s|usemtl|mtllib|#)( -?[0-9]{0,20}(/-?[0-9]{0,3}){0,3}| [a-z.]{0,4}| nan| 1e39){0,6}",
                0..24,
            )
        ) {
            let dir = tempfile::tempdir().unwrap();
            let path = write(dir.path(), "random.obj", lines.join("\n"));
            let _ = mesh::load(&path);
        }

        /// Arbitrary bytes never panic.
        #[test]
        fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
            let dir = tempfile::tempdir().unwrap();
            let _ = mesh::load(&write(dir.path(), "random.obj", &bytes));
            let _ = mesh::load(&write(dir.path(), "random.gltf", &bytes));
            let _ = mesh::load(&write(dir.path(), "random.glb", &bytes));
        }
    }
}

mod gltf {
    use super::*;
    use lightrig::LightDesc;

    fn matrix(light: &LightDesc) -> Mat4 {
        match light.params.placement {
            Placement::Matrix(m) => m,
            ref other => panic!("expected a matrix placement, got {other:?}"),
        }
    }

    fn light<'a>(file: &'a MeshFile, name: &str) -> &'a LightDesc {
        file.lights
            .iter()
            .find(|l| l.name == name)
            .unwrap_or_else(|| panic!("no light {name:?}"))
    }

    #[test]
    fn gem_hierarchy_transforms_are_composed_parent_first() {
        let file = load(&asset("gem.glb"));
        assert_eq!(file.parts.len(), 1);
        let gem = &file.parts[0];
        assert_eq!(gem.name, "gem");
        assert_eq!((gem.positions.len(), gem.triangles.len()), (16, 6));
        // Base corner (1, 0, 1): the child's scale (0.5, 1, 0.5) and
        // translation (0, 0.25, 0) give (0.5, 0.25, 0.5); the parent's 90°
        // turn about +Y maps (x, y, z) to (z, y, −x): (0.5, 0.25, −0.5);
        // its translation (1, 0.5, −1) gives (1.5, 0.75, −1.5).
        assert_close(gem.positions[1], Vec3::new(1.5, 0.75, -1.5));
        // The apex (0, 1, 0): (0, 1.25, 0), unturned, then (1, 1.75, −1).
        assert_close(gem.positions[2], Vec3::new(1.0, 1.75, -1.0));
    }

    #[test]
    fn gem_normals_go_through_the_inverse_transpose() {
        let file = load(&asset("gem.glb"));
        let gem = &file.parts[0];
        let normals = gem.normals.as_ref().expect("the gem has normals");
        // The +z side's normal (0, 1, 1)/√2 under scale (0.5, 1, 0.5):
        // inverse transpose diag(2, 1, 2) gives (0, 1, 2), turned 90° about
        // +Y: (2, 1, 0)/√5.
        assert_close(normals[0], Vec3::new(2.0, 1.0, 0.0) / 5f32.sqrt());
        // Independently: every (flat) face's normals match the transformed
        // triangle's own normal; the winding is still counter-clockwise.
        for &t in &gem.triangles {
            let n = face_normal(gem, t).normalize();
            for i in t {
                assert_close(normals[i as usize], n);
            }
        }
    }

    #[test]
    fn gem_base_color_is_the_part_color() {
        let file = load(&asset("gem.glb"));
        assert_eq!(file.parts[0].color, Some(Vec3::new(0.8, 0.1, 0.15)));
    }

    #[test]
    fn gem_spot_light_is_placed_and_shaped_like_the_file_says() {
        let file = load(&asset("gem.glb"));
        assert_eq!(file.lights.len(), 1);
        let key = light(&file, "gem_key");
        let m = matrix(key);
        let s = 0.5f32.sqrt();
        // Node "lights" (0, 1, 0) · node "key_spot" (0, 2, 3), turned −45°
        // about +X: the apex at (0, 3, 3), looking at the origin.
        assert_close(m.transform_point3(Vec3::ZERO), Vec3::new(0.0, 3.0, 3.0));
        assert_close(m.transform_vector3(Vec3::Z), Vec3::new(0.0, -s, -s));
        assert_close(m.transform_vector3(Vec3::Y), Vec3::new(0.0, s, -s));
        // x = y × z: seen from the light, looking down world −z, its +x
        // (its left) is world −x.
        assert_close(m.transform_vector3(Vec3::X), Vec3::NEG_X);
        assert_close(
            m.transform_point3(Vec3::new(0.0, 0.0, 18f32.sqrt())),
            Vec3::ZERO,
        );

        let p = &key.params;
        let shape = p.shape.expect("a spot has a shape");
        let (inner, outer) = (20f32.to_radians().tan(), 30f32.to_radians().tan());
        assert!((shape.width - inner).abs() < 1e-6 && (shape.height - inner).abs() < 1e-6);
        for edge in [
            shape.edges.left,
            shape.edges.right,
            shape.edges.top,
            shape.edges.bottom,
        ] {
            assert!((edge - (outer - inner)).abs() < 1e-6, "edge {edge}");
        }
        assert_eq!(shape.roundness, 1.0);
        assert_eq!((p.falloff, p.falloff_distance), (2.0, 1.0));
        // 40 cd in RenderMan's convention: K = I / π.
        assert!((p.intensity - 40.0 / PI).abs() < 1e-5);
        assert_eq!(p.color, Vec3::new(1.0, 0.9, 0.8));
        assert_eq!(p.rays, Rays::Radial);
        // range 10: full to 5, zero at 10.
        assert_eq!((p.cut.cutoff, p.cut.cutoff_edge), (Some(5.0), 5.0));
        assert!(key.enabled && key.include == ["*"] && key.exclude.is_empty());
    }

    #[test]
    fn point_directional_and_unnamed_lights() {
        let file = load(&asset("lights.gltf"));
        let names: Vec<&str> = file.lights.iter().map(|l| l.name.as_str()).collect();
        // One unnamed light used by two nodes: named by index, then made unique.
        assert_eq!(names, ["sun", "bulb", "gltf_light_2", "gltf_light_2_2"]);

        let sun = light(&file, "sun");
        assert_eq!(sun.params.shape, None);
        assert_eq!(sun.params.rays, Rays::Parallel);
        assert_eq!(sun.params.falloff, 0.0);
        assert!((sun.params.intensity - 3.0 / PI).abs() < 1e-6);
        // Turned −90° about +X: the light travels straight down.
        assert_close(matrix(sun).transform_vector3(Vec3::Z), Vec3::NEG_Y);

        let bulb = light(&file, "bulb");
        assert_eq!(bulb.params.shape, None);
        assert_eq!(bulb.params.rays, Rays::Radial);
        assert_eq!(
            (bulb.params.falloff, bulb.params.falloff_distance),
            (2.0, 1.0)
        );
        assert!((bulb.params.intensity - 15.0 / PI).abs() < 1e-6);
        assert_close(
            matrix(bulb).transform_point3(Vec3::ZERO),
            Vec3::new(0.0, 2.0, 0.0),
        );

        // glTF's default cone: inner 0, outer 45°: all edge, tan 45° = 1.
        for (name, apex) in [("gltf_light_2", 2.0), ("gltf_light_2_2", -2.0)] {
            let spot = light(&file, name);
            let shape = spot.params.shape.expect("a spot has a shape");
            assert_eq!(shape.width, 0.0);
            assert!((shape.edges.left - 1.0).abs() < 1e-6);
            assert_eq!(spot.params.cut.cutoff, None);
            assert_close(
                matrix(spot).transform_point3(Vec3::ZERO),
                Vec3::new(apex, 1.0, 0.0),
            );
            // An unturned glTF light looks down −Z.
            assert_close(matrix(spot).transform_vector3(Vec3::Z), Vec3::NEG_Z);
        }

        // The triangle: no indices, no material, no normals; the buffer was
        // a data: URI and there is no default scene (the first one is used).
        let tri = &file.parts[0];
        assert_eq!(tri.name, "floor_tri");
        assert_eq!(tri.triangles, [[0, 1, 2]]);
        assert_eq!(tri.color, None);
        assert!(tri.normals.is_none());
    }

    /// Little-endian bytes of floats and u16s, for hand-made buffers.
    fn f32s(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    fn u16s(values: &[u16]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    /// A glTF with an external `data.bin` holding `bin`; `body` is the
    /// rest of the JSON (accessors, views, nodes, ...), without braces.
    fn gltf_file(dir: &Path, bin: &[u8], body: &str) -> PathBuf {
        write(dir, "data.bin", bin);
        write(
            dir,
            "test.gltf",
            format!(
                r#"{{"asset": {{"version": "2.0"}},
                   "buffers": [{{"uri": "data.bin", "byteLength": {}}}],
                   {body}}}"#,
                bin.len()
            ),
        )
    }

    /// A right triangle in the z = 0 plane, counter-clockwise seen from +z,
    /// at accessor 0 (view 0), positions only.
    const TRIANGLE: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

    fn triangle_body(nodes: &str, scenes: &str, primitive_extra: &str) -> String {
        format!(
            r#""bufferViews": [{{"buffer": 0, "byteLength": 36}}],
               "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}}],
               "meshes": [{{"name": "tri", "primitives": [{{"attributes": {{"POSITION": 0}}
                            {primitive_extra}}}]}}],
               "nodes": {nodes} {scenes}"#
        )
    }

    #[test]
    fn a_file_without_scenes_uses_its_root_nodes_and_names_parts_by_mesh() {
        let dir = tempfile::tempdir().unwrap();
        let body = triangle_body(
            r#"[{"children": [1]}, {"mesh": 0, "translation": [0, 0, 5]}]"#,
            "",
            "",
        );
        let file = load(&gltf_file(dir.path(), &f32s(&TRIANGLE), &body));
        assert_eq!(file.parts.len(), 1);
        assert_eq!(file.parts[0].name, "tri");
        assert_close(file.parts[0].positions[1], Vec3::new(1.0, 0.0, 5.0));
    }

    #[test]
    fn a_mirroring_transform_keeps_front_faces_counter_clockwise() {
        let dir = tempfile::tempdir().unwrap();
        let mut bin = f32s(&TRIANGLE);
        bin.extend(f32s(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]));
        let body = r#""bufferViews": [{"buffer": 0, "byteLength": 36},
                                      {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                             {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}],
               "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
               "nodes": [{"name": "mirror", "mesh": 0, "scale": [-1, 1, 1]}],
               "scenes": [{"nodes": [0]}], "scene": 0"#;
        let file = load(&gltf_file(dir.path(), &bin, body));
        let part = &file.parts[0];
        assert_eq!(part.name, "mirror");
        assert_close(part.positions[1], Vec3::NEG_X);
        let normal = part.normals.as_ref().unwrap()[0];
        assert_close(normal, Vec3::Z);
        // The mirrored triangle is clockwise as stored; reversed, it faces
        // its normal again.
        assert!(face_normal(part, part.triangles[0]).dot(normal) > 0.0);
    }

    #[test]
    fn strips_and_fans_follow_the_spec_order() {
        let dir = tempfile::tempdir().unwrap();
        // Five vertices of a zig-zag; strip (mode 5) and fan (mode 6).
        let positions = [
            0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 2.0, 0.0, 0.0,
        ];
        for (mode, expected) in [
            (5, vec![[0, 1, 2], [1, 3, 2], [2, 3, 4]]),
            (6, vec![[1, 2, 0], [2, 3, 0], [3, 4, 0]]),
        ] {
            let body = format!(
                r#""bufferViews": [{{"buffer": 0, "byteLength": 60}}],
                   "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 5,
                                  "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0]}}],
                   "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "mode": {mode}}}]}}],
                   "nodes": [{{"mesh": 0}}], "scenes": [{{"nodes": [0]}}]"#
            );
            let file = load(&gltf_file(dir.path(), &f32s(&positions), &body));
            assert_eq!(file.parts[0].triangles, expected, "mode {mode}");
            assert_eq!(file.parts[0].name, "node_0");
        }
    }

    #[test]
    fn sparse_accessors_replace_their_elements() {
        let dir = tempfile::tempdir().unwrap();
        let mut bin = f32s(&TRIANGLE); // view 0: 36 bytes
        bin.extend(u16s(&[2, 0])); // view 1: sparse indices, 4 bytes
        bin.extend(f32s(&[0.0, 3.0, 0.0])); // view 2: one value, 12 bytes
        let body = r#""bufferViews": [{"buffer": 0, "byteLength": 36},
                                      {"buffer": 0, "byteOffset": 36, "byteLength": 2},
                                      {"buffer": 0, "byteOffset": 40, "byteLength": 12}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 3, 0],
                              "sparse": {"count": 1,
                                         "indices": {"bufferView": 1, "componentType": 5123},
                                         "values": {"bufferView": 2}}}],
               "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
               "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]"#;
        let file = load(&gltf_file(dir.path(), &bin, body));
        assert_eq!(
            file.parts[0].positions,
            [Vec3::ZERO, Vec3::X, Vec3::new(0.0, 3.0, 0.0)]
        );
    }

    #[test]
    fn primitives_of_one_mesh_are_numbered() {
        let dir = tempfile::tempdir().unwrap();
        let body = r#""bufferViews": [{"buffer": 0, "byteLength": 36}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
               "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0, 1, 0, 1]}}],
               "meshes": [{"name": "m", "primitives": [
                   {"attributes": {"POSITION": 0}, "mode": 0},
                   {"attributes": {"POSITION": 0}, "material": 0},
                   {"attributes": {"POSITION": 0}}]}],
               "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]"#;
        let file = load(&gltf_file(dir.path(), &f32s(&TRIANGLE), body));
        // The points primitive (mode 0) is skipped.
        let names: Vec<&str> = file.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["m/1", "m/2"]);
        assert_eq!(file.parts[0].color, Some(Vec3::Y));
        assert_eq!(file.parts[1].color, None);
    }

    #[test]
    fn light_names_are_usable_as_exr_layer_names() {
        let dir = tempfile::tempdir().unwrap();
        let lights = r#", "extensionsUsed": ["KHR_lights_punctual"],
            "extensions": {"KHR_lights_punctual": {"lights": [
                {"type": "point", "name": "Spot.001"},
                {"type": "point", "name": "Z"},
                {"type": "point", "name": ""}]}}"#;
        let nodes = r#"[{"mesh": 0},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"extensions": {"KHR_lights_punctual": {"light": 2}}}]"#;
        let body = triangle_body(
            nodes,
            &format!(r#", "scenes": [{{"nodes": [0, 1, 2, 3]}}] {lights}"#),
            "",
        );
        let file = load(&gltf_file(dir.path(), &f32s(&TRIANGLE), &body));
        let names: Vec<&str> = file.lights.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["Spot_001", "gltf_Z", "gltf_light_2"]);
    }

    #[track_caller]
    fn assert_parse_error(path: &Path, needle: &str) {
        match load_err(path) {
            MeshError::Parse { path: p, message } => {
                assert_eq!(p, path);
                assert!(message.contains(needle), "{message:?} lacks {needle:?}");
            }
            e => panic!("expected a parse error containing {needle:?}, got {e}"),
        }
    }

    #[test]
    fn bad_structure_is_a_parse_error() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let bin = f32s(&TRIANGLE);
        let scene = r#", "scenes": [{"nodes": [0]}]"#;
        // An index past the vertices.
        let mut with_indices = bin.clone();
        with_indices.extend(u16s(&[0, 1, 7, 0]));
        let body = r#""bufferViews": [{"buffer": 0, "byteLength": 36},
                                      {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
                              "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                             {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
               "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
               "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]"#;
        assert_parse_error(
            &gltf_file(d, &with_indices, body),
            "index 7 is out of range",
        );
        // An accessor running past its view.
        let body =
            triangle_body(r#"[{"mesh": 0}]"#, scene, "").replace("\"count\": 3", "\"count\": 4");
        assert_parse_error(&gltf_file(d, &bin, &body), "needs 48 bytes");
        // A view running past its buffer.
        let body = triangle_body(r#"[{"mesh": 0}]"#, scene, "").replace(
            "\"byteLength\": 36",
            "\"byteLength\": 36, \"byteOffset\": 4",
        );
        assert_parse_error(&gltf_file(d, &bin, &body), "lies outside buffer 0");
        // A POSITION accessor that does not exist (the gltf crate's own
        // validation would index out of bounds on it).
        let body = triangle_body(r#"[{"mesh": 0}]"#, scene, "")
            .replace("\"POSITION\": 0", "\"POSITION\": 99");
        assert_parse_error(&gltf_file(d, &bin, &body), "accessor 99 does not exist");
        // A node cycle.
        let body = triangle_body(
            r#"[{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            scene,
            "",
        );
        assert_parse_error(&gltf_file(d, &bin, &body), "reached twice");
        // A zero quaternion.
        let body = triangle_body(r#"[{"mesh": 0, "rotation": [0, 0, 0, 0]}]"#, scene, "");
        assert_parse_error(&gltf_file(d, &bin, &body), "quaternion");
        // A buffer shorter than its byteLength.
        let body = triangle_body(r#"[{"mesh": 0}]"#, scene, "");
        let path = gltf_file(d, &bin, &body);
        write(d, "data.bin", &bin[..30]);
        assert_parse_error(&path, "byteLength is 36");
        // Not glTF at all, and failed validation.
        assert_parse_error(&write(d, "junk.gltf", "{ not json"), "not a glTF file");
        assert_parse_error(&write(d, "empty.gltf", "{}"), "asset");
        assert_parse_error(&write(d, "junk.glb", "PK\u{3}\u{4} zip"), "glTF magic");
    }

    #[test]
    fn a_missing_external_buffer_is_an_io_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let body = triangle_body(r#"[{"mesh": 0}]"#, r#", "scenes": [{"nodes": [0]}]"#, "");
        let path = gltf_file(dir.path(), &f32s(&TRIANGLE), &body);
        std::fs::remove_file(dir.path().join("data.bin")).unwrap();
        match load_err(&path) {
            MeshError::Io { path: p, .. } => assert_eq!(p, dir.path().join("data.bin")),
            e => panic!("expected an I/O error, got {e}"),
        }
        match load_err(&dir.path().join("absent.glb")) {
            MeshError::Io { path: p, .. } => assert_eq!(p, dir.path().join("absent.glb")),
            e => panic!("expected an I/O error, got {e}"),
        }
    }

    #[test]
    fn files_without_triangles_are_no_triangles_errors() {
        let dir = tempfile::tempdir().unwrap();
        let bin = f32s(&TRIANGLE);
        let lights = r#", "extensionsUsed": ["KHR_lights_punctual"],
            "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}"#;
        for (nodes, extra) in [
            // Points only.
            (r#"[{"mesh": 0}]"#, r#", "mode": 0"#),
            // The mesh is not in the scene; a light is.
            (
                r#"[{"extensions": {"KHR_lights_punctual": {"light": 0}}}, {"mesh": 0}]"#,
                "",
            ),
        ] {
            let body = triangle_body(
                nodes,
                &format!(r#", "scenes": [{{"nodes": [0]}}] {lights}"#),
                extra,
            );
            let path = gltf_file(dir.path(), &bin, &body);
            match load_err(&path) {
                MeshError::NoTriangles { path: p } => assert_eq!(p, path),
                e => panic!("expected NoTriangles, got {e}"),
            }
        }
    }

    #[test]
    fn every_truncation_of_the_glb_fails_cleanly() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = std::fs::read(asset("gem.glb")).unwrap();
        for len in 0..bytes.len() {
            let path = write(dir.path(), "cut.glb", &bytes[..len]);
            match mesh::load(&path) {
                Err(MeshError::Parse { .. }) => {}
                Err(e) => panic!("cut at {len}: expected a parse error, got {e}"),
                Ok(_) => panic!("cut at {len}: a truncated GLB loaded"),
            }
        }
    }

    #[test]
    fn every_corrupted_byte_of_the_glb_loads_or_fails_cleanly() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = std::fs::read(asset("gem.glb")).unwrap();
        for at in 0..bytes.len() {
            for flip in [0xFFu8, 0x80, 0x01] {
                let mut bad = bytes.clone();
                bad[at] ^= flip;
                let _ = mesh::load(&write(dir.path(), "bad.glb", &bad));
            }
        }
    }
}

#[test]
fn load_dispatches_on_the_extension() {
    let dir = tempfile::tempdir().unwrap();
    let upper = write(
        dir.path(),
        "STOOL.OBJ",
        std::fs::read(asset("stool.obj")).unwrap(),
    );
    assert_eq!(load(&upper).parts.len(), 2);
    let glb = write(
        dir.path(),
        "gem.GLB",
        std::fs::read(asset("gem.glb")).unwrap(),
    );
    assert_eq!(load(&glb).lights.len(), 1);
    let other = write(dir.path(), "stool.ply", "ply\n");
    assert!(matches!(load_err(&other), MeshError::Parse { .. }));
}

#[test]
fn the_mesh_example_scene_places_both_files() {
    let rig = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/mesh.rig");
    let doc = rig::load(&rig).unwrap_or_else(|e| panic!("{e}"));
    let scene = lightrig_render::Scene::from_document(&doc).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = scene.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["floor", "stool", "gem"]);
    // The file's two lights plus the .glb's spot.
    assert_eq!(scene.lights().len(), 3);
    // Straight down near the seat's centre: the pyramid's side, 0.1 below
    // its apex at (0, 1.38, 0) (slope 0.6 / 0.3).
    let down = Vec3::NEG_Y;
    let hit = scene
        .geometry()
        .intersect(Vec3::new(0.05, 5.0, 0.05), down, 0.0, f32::INFINITY)
        .expect("the ray hits the pyramid");
    assert_eq!(scene.geometry().object_of(hit.triangle), 2);
    assert!((hit.t - (5.0 - 1.28)).abs() < 1e-3, "t = {}", hit.t);
    // Beside the pyramid, still on the seat: the stool's top at y = 0.78.
    let hit = scene
        .geometry()
        .intersect(Vec3::new(0.0, 5.0, 0.37), down, 0.0, f32::INFINITY)
        .expect("the ray hits the seat");
    assert_eq!(scene.geometry().object_of(hit.triangle), 1);
    assert!((hit.t - (5.0 - 0.78)).abs() < 1e-3, "t = {}", hit.t);
}
