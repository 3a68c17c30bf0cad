//! Keys of the light model's loose ends (issue 15): a material's response
//! to light ids, the lamp face's per-side edges, and keyed `transform`s.
//! Each is read from `.rig` text and checked against a hand computation;
//! each error names its file position and key.

use glam::{Mat4, Vec3};
use lightrig::*;
use lightrig_rig::{self as rig, Document, Error, ErrorKind, LightResponse};

fn at(text: &str, frame: f32) -> Document {
    rig::parse_str_frame(text, None, frame)
        .unwrap_or_else(|e| panic!("unexpected error at frame {frame}:\n{e}"))
}

fn parse(text: &str) -> Document {
    at(text, 1.0)
}

fn fail_at(text: &str, frame: f32) -> Error {
    match rig::parse_str_frame(text, None, frame) {
        Ok(doc) => panic!("expected an error at frame {frame}, got {doc:#?}"),
        Err(e) => e,
    }
}

fn fail(text: &str) -> Error {
    fail_at(text, 1.0)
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
}

mod light_response {
    use super::*;

    /// A material table; its keys start on line 3.
    fn material(keys: &str) -> String {
        format!("[[material]]\nname = \"m\"\n{keys}\n")
    }

    fn response(text: &str, frame: f32) -> LightResponse {
        at(text, frame).materials[0].light_response.clone()
    }

    #[test]
    fn the_default_responds_to_every_light_alike() {
        let r = response(&material(""), 1.0);
        assert_eq!(r, LightResponse::default());
        assert!(r.is_identity());
        for id in [-3, 0, 2, i64::MAX] {
            assert_eq!(r.factor(id), Vec3::ONE);
        }
    }

    #[test]
    fn gain_and_tint_multiply_the_share_of_their_id_only() {
        let r = response(
            &material("light_gain = { 2 = 0.5, -1 = 3 }\nlight_tint = { 2 = [1, 0.5, 0.25] }"),
            1.0,
        );
        assert!(!r.is_identity());
        assert_eq!(r.factor(2), Vec3::new(0.5, 0.25, 0.125));
        assert_eq!(r.factor(-1), Vec3::splat(3.0));
        assert_eq!(r.factor(0), Vec3::ONE);
        assert_eq!(r.factor(7), Vec3::ONE);
    }

    #[test]
    fn only_light_ids_leaves_the_others_out() {
        let r = response(
            &material("only_light_ids = [1, 3]\nlight_gain = { 3 = 2 }"),
            1.0,
        );
        assert_eq!(r.only, Some(vec![1, 3]));
        assert_eq!(r.factor(1), Vec3::ONE);
        assert_eq!(r.factor(3), Vec3::splat(2.0));
        assert_eq!(r.factor(0), Vec3::ZERO);
        assert_eq!(r.factor(2), Vec3::ZERO);
        // One id alone may be written without the array.
        let r = response(&material("only_light_ids = 4"), 1.0);
        assert_eq!(r.only, Some(vec![4]));
        assert_eq!(r.factor(4), Vec3::ONE);
        assert_eq!(r.factor(1), Vec3::ZERO);
    }

    #[test]
    fn a_sub_table_is_the_same_and_ids_are_numbers() {
        let inline = response(&material("light_gain = { 2 = 0.5, 10 = 0.25 }"), 1.0);
        let sub = response(
            "[[material]]\nname = \"m\"\n[material.light_gain]\n02 = 0.5\n\"10\" = 0.25\n",
            1.0,
        );
        assert_eq!(inline, sub);
        assert_eq!(sub.gain.keys().copied().collect::<Vec<_>>(), [2, 10]);
    }

    #[test]
    fn gains_and_tints_can_be_keyed() {
        let text = material(
            "light_gain = { 2 = [[1, 0.0], [11, 1.0]] }\n\
             light_tint = { 2 = { keys = [[1, [1, 1, 1]], [11, [0, 0, 1]]], interpolation = \"step\" } }",
        );
        let r = response(&text, 6.0);
        assert_eq!(r.gain[&2], 0.5);
        assert_eq!(r.tint[&2], Vec3::ONE);
        let r = response(&text, 11.0);
        assert_eq!(r.factor(2), Vec3::new(0.0, 0.0, 1.0));
        // A keyed gain that goes negative is an error at its id, at the frame.
        let e = fail_at(&material("light_gain = { 2 = [[1, 1.0], [3, -1.0]] }"), 3.0);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            16,
            "[[material]] \"m\" → light_gain.2",
            "must be >= 0, got -1 at frame 3",
        );
    }

    #[test]
    fn errors_name_the_id_and_its_position() {
        let e = fail(&material("light_gain = { key = 0.5 }"));
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            16,
            "[[material]] \"m\" → light_gain.key",
            "`key` is not a light id",
        );
        assert!(
            e.help().unwrap().contains("`light_gain = { 2 = 0.5 }`"),
            "{e}"
        );
        // `2.5 = ...` is TOML's dotted key 2 → 5.
        let e = fail(&material("light_gain = { 2.5 = 0.5 }"));
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            16,
            "[[material]] \"m\" → light_gain.2",
            "`2.5` is not a light id",
        );
        let e = fail(&material("light_gain = { 2 = 0.5, 02 = 1 }"));
        check(
            &e,
            ErrorKind::DuplicateName,
            3,
            25,
            "[[material]] \"m\" → light_gain.02",
            "light id 2 is listed twice",
        );
        let e = fail(&material("light_gain = { 2 = -0.5 }"));
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            20,
            "[[material]] \"m\" → light_gain.2",
            "must be >= 0, got -0.5",
        );
        let e = fail(&material("light_gain = 0.5"));
        check(
            &e,
            ErrorKind::WrongType,
            3,
            14,
            "[[material]] \"m\" → light_gain",
            "expected a table of light ids, e.g. `light_gain = { 2 = 0.5 }`, got a float",
        );
        let e = fail(&material("light_tint = { 2 = [1, 0.5] }"));
        check(
            &e,
            ErrorKind::WrongType,
            3,
            20,
            "[[material]] \"m\" → light_tint.2",
            "expected an array of 3 numbers [r, g, b], got 2 elements",
        );
        let e = fail(&material("only_light_ids = [1, 2, 1]"));
        check(
            &e,
            ErrorKind::DuplicateName,
            3,
            25,
            "[[material]] \"m\" → only_light_ids[2]",
            "light id 1 is listed twice",
        );
        let e = fail(&material("only_light_ids = [1, 2.5]"));
        check(
            &e,
            ErrorKind::WrongType,
            3,
            22,
            "[[material]] \"m\" → only_light_ids[1]",
            "expected a light id (an integer), got a float",
        );
        let e = fail(&material("only_light_ids = [[1, 2]]"));
        assert_eq!(e.kind(), ErrorKind::WrongType, "{e}");
        assert_eq!(e.help(), Some("a list of integers cannot be animated"));
        let e = fail(&material(
            "only_light_ids = [1]\nlight_tint = { 2 = [1, 0, 0] }",
        ));
        check(
            &e,
            ErrorKind::Conflict,
            4,
            16,
            "[[material]] \"m\" → light_tint.2",
            "light id 2 has a `light_tint` but is not in `only_light_ids`",
        );
        let e = fail(&material("light_gian = { 2 = 0.5 }"));
        check(
            &e,
            ErrorKind::UnknownKey,
            3,
            1,
            "[[material]] \"m\" → light_gian",
            "unknown key `light_gian` in [[material]]",
        );
        assert_eq!(e.help(), Some("did you mean `light_gain`?"));
    }

    #[test]
    fn an_error_in_an_included_file_names_that_file() {
        let dir = tempfile::tempdir().unwrap();
        let lib = dir.path().join("materials.rig");
        std::fs::write(
            &lib,
            "[[material]]\nname = \"shirt\"\nlight_gain = { uv = 2 }\n",
        )
        .unwrap();
        let shot = dir.path().join("shot.rig");
        std::fs::write(&shot, "include = [\"materials.rig\"]\n").unwrap();
        let e = rig::load(&shot).unwrap_err();
        assert_eq!(e.file(), Some(lib.as_path()), "{e}");
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            16,
            "[[material]] \"shirt\" → light_gain.uv",
            "`uv` is not a light id",
        );
    }
}

mod lamp_edges {
    use super::*;

    fn lamp_edges(keys: &str) -> SideEdges {
        let doc = parse(&format!("[[light]]\nname = \"key\"\n{keys}\n"));
        doc.lights[0].params.shape.unwrap().lamp_edges
    }

    #[test]
    fn per_side_keys_override_the_axis_keys() {
        assert_eq!(lamp_edges(""), SideEdges::default());
        assert_eq!(
            lamp_edges("lamp_width_edge = 0.2\nlamp_height_edge = 0.3"),
            SideEdges::symmetric(0.2, 0.3)
        );
        assert_eq!(
            lamp_edges(
                "lamp_width_edge = 0.2\nlamp_height_edge = 0.3\nlamp_left_edge = 0.5\nlamp_bottom_edge = 0"
            ),
            SideEdges {
                left: 0.5,
                right: 0.2,
                top: 0.3,
                bottom: 0.0,
            }
        );
        assert_eq!(
            lamp_edges(
                "lamp_left_edge = 1\nlamp_right_edge = 2\nlamp_top_edge = 3\nlamp_bottom_edge = 4"
            ),
            SideEdges {
                left: 1.0,
                right: 2.0,
                top: 3.0,
                bottom: 4.0,
            }
        );
        // The slope edges are separate.
        let doc = parse("[[light]]\nname = \"key\"\nlamp_left_edge = 0.5\nleft_edge = 0.25\n");
        let shape = doc.lights[0].params.shape.unwrap();
        assert_eq!(shape.edges.left, 0.25);
        assert_eq!(shape.lamp_edges.left, 0.5);
        assert_eq!(shape.lamp_edges.right, 0.0);
    }

    #[test]
    fn lamp_edges_can_be_keyed() {
        let text = "[[light]]\nname = \"key\"\nlamp_top_edge = [[1, 0.0], [5, 2.0]]\n";
        let shape = at(text, 3.0).lights[0].params.shape.unwrap();
        assert_eq!(shape.lamp_edges.top, 1.0);
        assert_eq!(shape.lamp_edges.bottom, 0.0);
    }

    #[test]
    fn errors() {
        let e = fail("[[light]]\nname = \"key\"\nlamp_right_edge = -0.1\n");
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            19,
            "[[light]] \"key\" → lamp_right_edge",
            "must be >= 0, got -0.1",
        );
        let e = fail("[[light]]\nname = \"key\"\nlamp_left_egde = 0.1\n");
        check(
            &e,
            ErrorKind::UnknownKey,
            3,
            1,
            "[[light]] \"key\" → lamp_left_egde",
            "unknown key",
        );
        assert_eq!(e.help(), Some("did you mean `lamp_left_edge`?"));
        let e = fail("[[light]]\nname = \"key\"\nshape = \"none\"\nlamp_top_edge = 0.1\n");
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"key\" → lamp_top_edge",
            "`lamp_top_edge` cannot be used with `shape = \"none\"`",
        );
        // On a blocker, a lamp face means nothing.
        let e = fail(
            "[[blocker]]\nname = \"b\"\ncenter = [0, 0, 0]\nnormal = [0, 0, 1]\nwidth = 1\nheight = 1\nlamp_left_edge = 0.1\n",
        );
        assert_eq!(e.kind(), ErrorKind::UnknownKey, "{e}");
        assert!(e.help().unwrap().contains("[[light]]"), "{e}");
    }
}

mod keyed_transform {
    use super::*;

    /// A light placed by `transform = {value}`, on line 3.
    fn light(value: &str) -> String {
        format!("[[light]]\nname = \"key\"\ntransform = {value}\n")
    }

    fn matrix(doc: &Document) -> Mat4 {
        match doc.lights[0].params.placement {
            Placement::Matrix(m) => m,
            ref p => panic!("not a matrix: {p:?}"),
        }
    }

    #[track_caller]
    fn assert_mat_close(a: Mat4, b: Mat4) {
        assert!(a.abs_diff_eq(b, 1e-5), "\n{a}\nvs\n{b}");
    }

    /// Row-major text of `translate · rotY(deg) · scale`, written out by
    /// hand for the angles used here.
    fn rows(translate: Vec3, rot_y_deg: f32, scale: Vec3) -> String {
        let (s, c) = rot_y_deg.to_radians().sin_cos();
        // R_y = [[c, 0, s], [0, 1, 0], [-s, 0, c]]; columns scaled by S.
        format!(
            "[[{}, 0, {}, {}], [0, {}, 0, {}], [{}, 0, {}, {}], [0, 0, 0, 1]]",
            c * scale.x,
            s * scale.z,
            translate.x,
            scale.y,
            translate.y,
            -s * scale.x,
            c * scale.z,
            translate.z
        )
    }

    fn composed(translate: Vec3, rot_y_deg: f32, scale: Vec3) -> Mat4 {
        Mat4::from_translation(translate)
            * Mat4::from_rotation_y(rot_y_deg.to_radians())
            * Mat4::from_scale(scale)
    }

    fn two_keys(interpolation: &str) -> String {
        let a = rows(Vec3::new(0.0, 5.0, 0.0), 0.0, Vec3::ONE);
        let b = rows(Vec3::new(2.0, 5.0, 4.0), 90.0, Vec3::new(2.0, 1.0, 1.0));
        light(&format!(
            "{{ keys = [[1, {a}], [11, {b}]], interpolation = \"{interpolation}\" }}"
        ))
    }

    #[test]
    fn a_mid_frame_is_the_composition_of_the_interpolated_parts() {
        let text = two_keys("linear");
        // Halfway: translate (1, 5, 2), 45 degrees about Y, scale (1.5, 1, 1).
        assert_mat_close(
            matrix(&at(&text, 6.0)),
            composed(Vec3::new(1.0, 5.0, 2.0), 45.0, Vec3::new(1.5, 1.0, 1.0)),
        );
        // A quarter of the way: 22.5 degrees (constant angular speed).
        assert_mat_close(
            matrix(&at(&text, 3.5)),
            composed(Vec3::new(0.5, 5.0, 1.0), 22.5, Vec3::new(1.25, 1.0, 1.0)),
        );
        // The keys themselves, and the ends held.
        let first = composed(Vec3::new(0.0, 5.0, 0.0), 0.0, Vec3::ONE);
        let last = composed(Vec3::new(2.0, 5.0, 4.0), 90.0, Vec3::new(2.0, 1.0, 1.0));
        for (frame, m) in [(-4.0, first), (1.0, first), (11.0, last), (30.0, last)] {
            assert_mat_close(matrix(&at(&text, frame)), m);
        }
        // The array form is linear too.
        let a = rows(Vec3::new(0.0, 5.0, 0.0), 0.0, Vec3::ONE);
        let b = rows(Vec3::new(2.0, 5.0, 4.0), 90.0, Vec3::new(2.0, 1.0, 1.0));
        let array = light(&format!("[[1, {a}], [11, {b}]]"));
        assert_eq!(matrix(&at(&array, 6.0)), matrix(&at(&text, 6.0)));
    }

    #[test]
    fn step_holds_the_earlier_key() {
        let text = two_keys("step");
        let first = composed(Vec3::new(0.0, 5.0, 0.0), 0.0, Vec3::ONE);
        assert_mat_close(matrix(&at(&text, 10.9)), first);
        assert_mat_close(
            matrix(&at(&text, 11.0)),
            composed(Vec3::new(2.0, 5.0, 4.0), 90.0, Vec3::new(2.0, 1.0, 1.0)),
        );
    }

    #[test]
    fn smooth_follows_fritsch_carlson_in_translation_and_turned_angle() {
        // Keys at frames 1, 11, 21: x = 0, 9, 12 and 0, 90, 120 degrees
        // about Y. Fritsch–Carlson by hand: secants 0.9 and 0.3 per frame,
        // tangents 0.9, 0.6, 0.3 (within the monotone circle); at frame 6
        // (t = 1/2, h = 10) the Hermite basis is 1/2, 1/8, 1/2, -1/8, so
        // x = 10·0.9/8 + 9/2 − 10·0.6/8 = 4.875, and the angle likewise
        // 48.75 degrees.
        let k = |x: f32, deg: f32| rows(Vec3::new(x, 1.0, 0.0), deg, Vec3::ONE);
        let text = light(&format!(
            "{{ keys = [[1, {}], [11, {}], [21, {}]], interpolation = \"smooth\" }}",
            k(0.0, 0.0),
            k(9.0, 90.0),
            k(12.0, 120.0)
        ));
        assert_mat_close(
            matrix(&at(&text, 6.0)),
            composed(Vec3::new(4.875, 1.0, 0.0), 48.75, Vec3::ONE),
        );
        // Linear turns 45 degrees there.
        let linear = text.replace("smooth", "linear");
        assert_mat_close(
            matrix(&at(&linear, 6.0)),
            composed(Vec3::new(4.5, 1.0, 0.0), 45.0, Vec3::ONE),
        );
    }

    #[test]
    fn each_pair_of_keys_turns_the_short_way() {
        // 0 and 270 degrees about Y: the short way is −90 degrees.
        let text = light(&format!(
            "[[1, {}], [3, {}]]",
            rows(Vec3::ZERO, 0.0, Vec3::ONE),
            rows(Vec3::ZERO, 270.0, Vec3::ONE)
        ));
        assert_mat_close(
            matrix(&at(&text, 2.0)),
            composed(Vec3::ZERO, -45.0, Vec3::ONE),
        );
    }

    #[test]
    fn a_mirrored_key_pair_interpolates_its_scale() {
        // Both keys mirror x; the scale goes from -1 to -3.
        let text = light(&format!(
            "[[1, {}], [3, {}]]",
            rows(Vec3::ZERO, 0.0, Vec3::new(-1.0, 1.0, 1.0)),
            rows(Vec3::ZERO, 0.0, Vec3::new(-3.0, 1.0, 1.0))
        ));
        assert_mat_close(
            matrix(&at(&text, 2.0)),
            composed(Vec3::ZERO, 0.0, Vec3::new(-2.0, 1.0, 1.0)),
        );
    }

    #[test]
    fn shadow_cameras_and_texture_frames_take_keys_too() {
        let a = rows(Vec3::new(0.0, 5.0, 0.0), 0.0, Vec3::ONE);
        let b = rows(Vec3::new(2.0, 5.0, 0.0), 0.0, Vec3::ONE);
        let doc = at(
            &format!(
                "[[shadow]]\nname = \"s\"\ntransform = [[1, {a}], [3, {b}]]\n\
                 [[texture]]\nname = \"t\"\nkind = \"noise\"\ntransform = [[1, {a}], [3, {b}]]\n"
            ),
            2.0,
        );
        let expected = Placement::Matrix(composed(Vec3::new(1.0, 5.0, 0.0), 0.0, Vec3::ONE));
        assert_eq!(doc.shadows[0].camera.as_ref().unwrap().placement, expected);
        assert_eq!(doc.textures[0].frame.as_ref().unwrap().placement, expected);
    }

    #[test]
    fn a_constant_transform_may_still_have_shear() {
        let m = matrix(&parse(&light(
            "[[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
        )));
        assert_eq!(m.y_axis.x, 0.5);
    }

    #[test]
    fn errors_name_the_key_and_its_position() {
        let id = rows(Vec3::ZERO, 0.0, Vec3::ONE);
        let sheared = "[[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
        // A key with shear: at that key's matrix.
        let e = fail(&light(&format!("[[1, {id}], [9, {sheared}]]")));
        let column = "transform = [[1, ".len() + id.len() + "], [9, ".len() + 1;
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            column,
            "[[light]] \"key\" → transform[1][1]",
            "the transform is not translate · rotate · scale (it has shear)",
        );
        assert!(e.help().unwrap().contains("constant `transform`"), "{e}");
        // A singular key.
        let flat = "[[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
        let e = fail(&light(&format!("[[1, {flat}], [9, {id}]]")));
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            "transform = [[1, ".len() + 1,
            "[[light]] \"key\" → transform[0][1]",
            "singular",
        );
        // A key whose last row is not 0 0 0 1.
        let bad = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]";
        let e = fail(&light(&format!("[[1, {id}], [9, {bad}]]")));
        assert_eq!(e.kind(), ErrorKind::InvalidValue, "{e}");
        assert_eq!(e.key(), "[[light]] \"key\" → transform[1][1][3]");
        // Frames out of order.
        let e = fail(&light(&format!("[[9, {id}], [1, {id}]]")));
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            "transform = [[9, ".len() + id.len() + "], [".len() + 1,
            "[[light]] \"key\" → transform[1][0]",
            "keys must be in increasing frame order",
        );
        // A key that is not [frame, matrix].
        let e = fail(&light(&format!("[[1, {id}], [9, {id}, 3]]")));
        check(
            &e,
            ErrorKind::WrongType,
            3,
            "transform = [[1, ".len() + id.len() + "], ".len() + 1,
            "[[light]] \"key\" → transform[1]",
            "expected a key [frame, value], got 3 elements",
        );
        // A bad interpolation word.
        let e = fail(&light(&format!(
            "{{ keys = [[1, {id}]], interpolation = \"slerp\" }}"
        )));
        assert_eq!(e.kind(), ErrorKind::InvalidValue, "{e}");
        assert_eq!(e.key(), "[[light]] \"key\" → transform.interpolation");
        // Keys and from: a conflict, as a constant transform is.
        let e = fail(&format!(
            "[[light]]\nname = \"key\"\nfrom = [0, 1, 0]\ntransform = [[1, {id}]]\n"
        ));
        check(
            &e,
            ErrorKind::Conflict,
            4,
            1,
            "[[light]] \"key\" → transform",
            "`transform` cannot be used with `from`",
        );
    }

    #[test]
    fn a_scale_through_zero_is_singular_at_that_frame() {
        // x scale from 1 to -1: zero at frame 2.
        let text = light(&format!(
            "[[1, {}], [3, {}]]",
            rows(Vec3::ZERO, 0.0, Vec3::ONE),
            rows(Vec3::ZERO, 0.0, Vec3::new(-1.0, 1.0, 1.0))
        ));
        assert!(rig::parse_str_frame(&text, None, 1.5).is_ok());
        let e = fail_at(&text, 2.0);
        check(
            &e,
            ErrorKind::Degenerate,
            3,
            1,
            "[[light]] \"key\" → transform",
            "the transform is singular (not invertible) at frame 2",
        );
    }

    #[test]
    fn mangled_keyed_transforms_and_id_tables_never_panic() {
        // Every prefix of the text, at a few frames: an error or a
        // document, never a panic.
        let texts = [
            "[[light]]\nname = \"k\"\ntransform = { keys = [[1, [[1, 0, 0, 0], [0, 0, -1, 4], \
             [0, 1, 0, 0], [0, 0, 0, 1]]], [9, [[0, 0, 2, 1], [0, 1e30, 0, 0], [-1, 0, 0, 0], \
             [0, 0, 0, 1]]]], interpolation = \"catmull-rom\" }\n",
            "[[material]]\nname = \"m\"\nlight_gain = { 2 = [[1, 0.5], [3, 2]], -9 = 1e39 }\n\
             light_tint = { 99999999999999999999 = [1, 0, 0] }\nonly_light_ids = [2, -9]\n",
        ];
        for text in texts {
            for end in 0..=text.len() {
                if let Some(prefix) = text.get(..end) {
                    for frame in [-1.0, 1.0, 5.0, 30.0] {
                        let _ = rig::parse_str_frame(prefix, None, frame);
                    }
                }
            }
        }
    }
}
