//! Animated parameters in the `.rig` reader: keys evaluated at the frame
//! read, the interpolation per curve, `[render] frames`, frame-numbered
//! file names, and the errors of keys.

use glam::{Vec2, Vec3};
use lightrig::*;
use lightrig_rig::anim::FrameRange;
use lightrig_rig::*;
use lightrig_rig::{self as rig, Error, ErrorKind, Sequence};
use std::path::PathBuf;

fn at(text: &str, frame: f32) -> Document {
    rig::parse_str_frame(text, None, frame)
        .unwrap_or_else(|e| panic!("unexpected error at frame {frame}:\n{e}"))
}

fn fail_at(text: &str, frame: f32) -> Error {
    match rig::parse_str_frame(text, None, frame) {
        Ok(doc) => panic!("expected an error at frame {frame}, got {doc:#?}"),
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
}

#[track_caller]
fn assert_close(a: f32, b: f32) {
    assert!((a - b).abs() <= 1e-5 * (1.0 + b.abs()), "{a} vs {b}");
}

fn intensity(doc: &Document) -> f32 {
    doc.lights[0].params.intensity
}

fn from(doc: &Document) -> Vec3 {
    match doc.lights[0].params.placement {
        Placement::LookAt { from, .. } => from,
        ref p => panic!("not look-at: {p:?}"),
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightrig-anim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const KEYED: &str = r#"
[[light]]
name = "key"
intensity = [[1, 0.0], [24, 1.5]]
from = [[1, [0, 5, 0]], [48, [2, 5, 0]]]
to = [0, 0, 0]
"#;

#[test]
fn keyed_intensity_and_from_at_several_frames() {
    // Linear (the default): 1.5 · (f − 1)/23 and x = 2 · (f − 1)/47,
    // holding before frame 1 and after the last key.
    let cases = [
        (1.0, 0.0, 0.0),
        (12.5, 0.75, 23.0 / 47.0),
        (24.0, 1.5, 46.0 / 47.0),
        (24.5, 1.5, 1.0),
        (48.0, 1.5, 2.0),
        (-10.0, 0.0, 0.0),
        (100.0, 1.5, 2.0),
    ];
    for (frame, k, x) in cases {
        let doc = at(KEYED, frame);
        assert_close(intensity(&doc), k);
        let p = from(&doc);
        assert_close(p.x, x);
        assert_eq!((p.y, p.z), (5.0, 0.0));
    }
    // Frame 12: 1.5 · 11/23.
    assert_close(intensity(&at(KEYED, 12.0)), 1.5 * 11.0 / 23.0);
}

#[test]
fn the_default_frame_is_1_or_the_first_of_render_frames() {
    let doc = rig::parse_str(KEYED, None).unwrap();
    assert_eq!(intensity(&doc), 0.0);
    assert_eq!(doc.render.frames, None);
    let text = format!("[render]\nframes = \"13-48:5\"\n{KEYED}");
    let doc = rig::parse_str(&text, None).unwrap();
    assert_close(intensity(&doc), 1.5 * 12.0 / 23.0);
    assert_eq!(doc.render.frames, Some(FrameRange::new(13, 48, 5).unwrap()));
    // A frame outside the range is still read.
    assert_eq!(intensity(&at(&text, 30.0)), 1.5);
    // One integer is one frame.
    let doc = rig::parse_str(&format!("[render]\nframes = 24\n{KEYED}"), None).unwrap();
    assert_eq!(doc.render.frames, Some(FrameRange::single(24).unwrap()));
    assert_eq!(intensity(&doc), 1.5);
}

#[test]
fn the_interpolation_is_chosen_per_curve() {
    let curve = |interpolation: &str| {
        format!(
            "[[light]]\nname = \"key\"\nintensity = {{ keys = [[0, 0], [10, 10], [20, 10]]{interpolation} }}\n\
             diffuse = [[0, 0], [10, 10]]\n"
        )
    };
    // By hand (tests/anim.rs): smooth 6.25 at 5 and 10 at 15; Catmull-Rom
    // 5.625 and 10.625; linear 5 and 10; step 0 and 10.
    let cases = [
        ("", 5.0, 10.0),
        (", interpolation = \"linear\"", 5.0, 10.0),
        (", interpolation = \"step\"", 0.0, 10.0),
        (", interpolation = \"smooth\"", 6.25, 10.0),
        (", interpolation = \"catmull-rom\"", 5.625, 10.625),
    ];
    for (interpolation, at5, at15) in cases {
        let text = curve(interpolation);
        let doc = at(&text, 5.0);
        assert_close(intensity(&doc), at5);
        // The other curve keeps its own (linear) interpolation.
        assert_close(doc.lights[0].params.diffuse, 5.0);
        assert_close(intensity(&at(&text, 15.0)), at15);
    }
}

#[test]
fn every_kind_of_table_takes_keys() {
    let text = r#"
[camera]
from = [[1, [0, 2, 10]], [11, [0, 2, 0]]]
to = [0, 0, -10]
fov = [[1, 30], [11, 50]]

[fog]
density = [[1, 0], [11, 1]]
color = [[1, [1, 1, 1]], [11, [0, 0.5, 1]]]

[[material]]
name = "m"
color = [[1, [1, 0, 0]], [11, [0, 0, 1]]]

[[object]]
name = "box"
primitive = "box"
size = [[1, 1], [11, [1, 2, 3]]]
translate = [[1, [0, 0, 0]], [11, [10, 0, 0]]]
rotate = [[1, [0, 0, 0]], [11, [0, 90, 0]]]
scale = [[1, 1], [11, 3]]
material = "m"

[[blocker]]
name = "door"
center = [[1, [0, 0, 0]], [11, [0, 4, 0]]]
normal = [0, 0, 1]
width = [[1, 0], [11, 2]]
height = 1
density = [[1, 1], [11, 0]]

[[shadow]]
name = "s"
from = [[1, [0, 5, 0]], [11, [4, 5, 0]]]
to = [0, 0, 0]
bias = [[1, 0.0], [11, 0.1]]

[[texture]]
name = "t"
kind = "noise"
offset = [[1, [0, 0]], [11, [1, 2]]]
scale = [[1, 1], [11, [2, 4]]]
frequency = [[1, 2], [11, 4]]

[[light]]
name = "key"
angle = [[1, 10], [11, 50]]
shear = [[1, [0, 0]], [11, [0.5, -0.5]]]
color = [[1, [1, 1, 1]], [11, [1, 0.5, 0]]]
intensity_at = [[1, [0, 0, 0]], [11, [0, 0, 2]]]
cutoff = [[1, 5], [11, 15]]
cuton = [[1, 1], [11, 3]]
blockers = ["door"]
shadows = ["s"]
textures = ["t"]
"#;
    let doc = at(text, 6.0); // halfway
    assert_eq!(doc.camera.from, Vec3::new(0.0, 2.0, 5.0));
    match doc.camera.projection {
        CameraProjection::Perspective { fov_y } => assert_close(fov_y, 40f32.to_radians()),
        p => panic!("{p:?}"),
    }
    let fog = doc.fog.as_ref().unwrap();
    assert_close(fog.density, 0.5);
    assert_eq!(fog.color, Vec3::new(0.5, 0.75, 1.0));
    assert_eq!(doc.materials[0].color, Vec3::new(0.5, 0.0, 0.5));
    let o = &doc.objects[0];
    assert_eq!(
        o.geometry,
        Geometry::Primitive(Primitive::Box {
            size: Vec3::new(1.0, 1.5, 2.0)
        })
    );
    assert_eq!(o.transform.translate, Vec3::new(5.0, 0.0, 0.0));
    assert_close(o.transform.rotate.y, 45f32.to_radians());
    assert_eq!(o.transform.scale, Vec3::splat(2.0));
    let b = &doc.blockers[0].params;
    assert_eq!(b.center, Vec3::new(0.0, 2.0, 0.0));
    assert_eq!((b.width, b.density), (1.0, 0.5));
    let s = &doc.shadows[0];
    match &s.camera.as_ref().unwrap().placement {
        Placement::LookAt { from, .. } => assert_eq!(*from, Vec3::new(2.0, 5.0, 0.0)),
        p => panic!("{p:?}"),
    }
    match s.method {
        ShadowMethod::Map { bias, .. } => assert_close(bias, 0.05),
        ref m => panic!("{m:?}"),
    }
    let t = &doc.textures[0];
    assert_eq!(t.scale, Vec2::new(1.5, 2.5));
    match t.kind {
        TextureKind::Noise {
            offset, frequency, ..
        } => {
            assert_eq!(offset, Vec2::new(0.5, 1.0));
            assert_eq!(frequency, 3.0);
        }
        ref k => panic!("{k:?}"),
    }
    let l = &doc.lights[0].params;
    let shape = l.shape.unwrap();
    assert_close(shape.width, 30f32.to_radians().tan());
    assert_eq!(shape.shear, Vec2::new(0.25, -0.25));
    assert_eq!(l.color, Vec3::new(1.0, 0.75, 0.5));
    assert_eq!(l.intensity_at, Some(Vec3::new(0.0, 0.0, 1.0)));
    assert_eq!((l.cut.cuton, l.cut.cutoff), (Some(2.0), Some(10.0)));
}

#[test]
fn a_sequence_reads_each_frame_independently() {
    let seq = Sequence::parse_str(KEYED, None).unwrap();
    assert_eq!(seq.frames(), None);
    assert_eq!(seq.default_frame(), 1.0);
    // Any order; each the same as a fresh read.
    for frame in [30.0, 1.0, 12.5, 1.0] {
        assert_eq!(seq.document(frame).unwrap(), at(KEYED, frame));
    }
    let e = seq.document(f32::NAN).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::OutOfRange);
    assert_eq!((e.line(), e.span(), e.key()), (None, None, "frame"));
    assert!(e.message().contains("finite"), "{e}");
}

#[test]
fn load_frame_reads_a_file_and_its_includes_at_that_frame() {
    let dir = scratch("include");
    std::fs::write(dir.join("base.rig"), KEYED).unwrap();
    std::fs::write(
        dir.join("shot.rig"),
        "include = \"base.rig\"\n[[light]]\nname = \"key\"\nintensity = [[1, 2], [11, 4]]\n",
    )
    .unwrap();
    let doc = rig::load_frame(&dir.join("shot.rig"), 6.0).unwrap();
    // The shot's curve overrides the base's; the base's `from` stays keyed.
    assert_eq!(intensity(&doc), 3.0);
    assert_close(from(&doc).x, 10.0 / 47.0);
    assert_eq!(
        rig::load(&dir.join("shot.rig")).unwrap(),
        rig::load_frame(&dir.join("shot.rig"), 1.0).unwrap()
    );
    // An out-of-range value in the included file names that file.
    std::fs::write(
        dir.join("base.rig"),
        "[[light]]\nname = \"key\"\nroundness = [[1, 0], [11, 2]]\n",
    )
    .unwrap();
    let e = rig::load_frame(&dir.join("shot.rig"), 8.0).unwrap_err();
    assert_eq!(e.file(), Some(dir.join("base.rig").as_path()));
    check(
        &e,
        ErrorKind::OutOfRange,
        3,
        1,
        "[[light]] \"key\" → roundness",
        "must be in [0, 1], got 1.4 at frame 8",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn file_names_take_the_frame_number() {
    let dir = scratch("shot#1");
    let text = r#"
[[texture]]
name = "rain"
kind = "cookie"
file = "rain/rain.####.png"

[[shadow]]
name = "a"
file = "maps/a.%03d.exr"

[[shadow]]
name = "b"
save = "maps/b.%d.exr"

[[texture]]
name = "still"
kind = "slide"
file = "still.png"
"#;
    let path = dir.join("shot.rig");
    std::fs::write(&path, text).unwrap();
    let file = |doc: &Document, i: usize| match &doc.textures[i].kind {
        TextureKind::Cookie { file, .. } | TextureKind::Slide { file } => file.clone(),
        k => panic!("{k:?}"),
    };
    let maps = |doc: &Document, i: usize| match &doc.shadows[i].method {
        ShadowMethod::Map { file, save, .. } => (file.clone(), save.clone()),
        m => panic!("{m:?}"),
    };
    // The folder's own `#` is not a pattern.
    let doc = rig::load_frame(&path, 7.0).unwrap();
    assert_eq!(file(&doc, 0), dir.join("rain/rain.0007.png"));
    assert_eq!(file(&doc, 1), dir.join("still.png"));
    assert_eq!(maps(&doc, 0).0, Some(dir.join("maps/a.007.exr")));
    assert_eq!(maps(&doc, 1).1, Some(dir.join("maps/b.7.exr")));
    // Fractional frames round down; the default frame is 1.
    assert_eq!(
        file(&rig::load_frame(&path, 12.75).unwrap(), 0),
        dir.join("rain/rain.0012.png")
    );
    assert_eq!(
        file(&rig::load(&path).unwrap(), 0),
        dir.join("rain/rain.0001.png")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

mod errors {
    use super::*;

    const HEAD: &str = "[[light]]\nname = \"key\"\n";

    fn light(line: &str) -> String {
        format!("{HEAD}{line}\n")
    }

    #[test]
    fn an_evaluated_value_out_of_range_names_the_key_the_line_and_the_frame() {
        let text = light("intensity = [[1, 1.0], [11, -1.0]]");
        // In range up to frame 6 (0 there), out of it after.
        assert_eq!(intensity(&at(&text, 6.0)), 0.0);
        let e = fail_at(&text, 8.0);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            1,
            "[[light]] \"key\" → intensity",
            "must be >= 0, got -0.4 at frame 8",
        );
        assert_eq!(&e.source_text()[e.span().unwrap()], "intensity");
        assert!(e.to_string().starts_with("<string>:3:1: "), "{e}");
        // A vector names its component.
        let e = fail_at(&light("color = [[1, [1, 1, 1]], [3, [1, -1, 1]]]"), 2.5);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            1,
            "[[light]] \"key\" → color[1]",
            "must be >= 0, got -0.5 at frame 2.5",
        );
    }

    #[test]
    fn catmull_rom_overshoot_is_caught_at_its_frame_and_smooth_avoids_it() {
        let text = |i: &str| {
            light(&format!(
                "roundness = {{ keys = [[0, 0], [10, 1], [20, 1]], interpolation = \"{i}\" }}"
            ))
        };
        let e = fail_at(&text("catmull-rom"), 15.0);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            1,
            "[[light]] \"key\" → roundness",
            "must be in [0, 1], got 1.0625 at frame 15",
        );
        assert!(e.help().unwrap().contains("\"smooth\" never does"), "{e}");
        let doc = at(&text("smooth"), 15.0);
        assert_eq!(doc.lights[0].params.shape.unwrap().roundness, 1.0);
    }

    #[test]
    fn unsorted_and_duplicate_frames() {
        let e = fail_at(&light("intensity = [[24, 1.5], [1, 0.0]]"), 1.0);
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            26,
            "[[light]] \"key\" → intensity[1][0]",
            "keys must be in increasing frame order: frame 1 comes after frame 24",
        );
        assert_eq!(e.help(), Some("sort the keys by frame"));
        let e = fail_at(&light("intensity = [[1, 0], [5, 1], [5, 2]]"), 1.0);
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            31,
            "[[light]] \"key\" → intensity[2][0]",
            "frame 5 is keyed twice",
        );
        // In a curve table, the path goes through `keys`.
        let e = fail_at(&light("width = { keys = [[2, 0], [1, 1]] }"), 1.0);
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            28,
            "[[light]] \"key\" → width.keys[1][0]",
            "increasing frame order",
        );
    }

    #[test]
    fn keys_of_the_wrong_shape() {
        let cases = [
            (
                "intensity = [[1, 0.5, 2]]",
                14,
                "intensity[0]",
                "expected a key [frame, value], got 3 elements",
            ),
            (
                "intensity = [1, 2]",
                14,
                "intensity[0]",
                "expected a key [frame, value], got an integer",
            ),
            (
                "intensity = []",
                13,
                "intensity",
                "expected keys [[frame, value], ...], got an empty array",
            ),
            (
                "intensity = [[\"one\", 2]]",
                15,
                "intensity[0][0]",
                "expected a number, got a string",
            ),
            (
                "intensity = [[1, [2, 3]]]",
                18,
                "intensity[0][1]",
                "expected a number, got an array",
            ),
            (
                "from = [[1, [0, 5]], [2, [0, 5, 0]]]",
                13,
                "from[0][1]",
                "expected an array of 3 numbers [x, y, z], got 2 elements",
            ),
            (
                "from = [[1, 2], [2, [0, 5, 0]]]",
                13,
                "from[0][1]",
                "expected an array of 3 numbers [x, y, z], got an integer",
            ),
            (
                "intensity = { keys = 3 }",
                22,
                "intensity.keys",
                "expected an array of keys [[frame, value], ...], got an integer",
            ),
        ];
        for (line, column, key, message) in cases {
            let e = fail_at(&light(line), 1.0);
            check(
                &e,
                ErrorKind::WrongType,
                3,
                column,
                &format!("[[light]] \"key\" → {key}"),
                message,
            );
        }
        let e = fail_at(&light("intensity = [[nan, 1]]"), 1.0);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            15,
            "[[light]] \"key\" → intensity[0][0]",
            "expected a finite number, got nan",
        );
        let e = fail_at(&light("from = [[1, [0, inf, 0]]]"), 1.0);
        check(
            &e,
            ErrorKind::OutOfRange,
            3,
            17,
            "[[light]] \"key\" → from[0][1][1]",
            "got inf",
        );
        let e = fail_at(&light("intensity = [1, 2]"), 1.0);
        assert!(e.help().unwrap().contains("[[1, 0.0], [24, 1.5]]"), "{e}");
    }

    #[test]
    fn curve_tables() {
        let e = fail_at(&light("intensity = { interpolation = \"smooth\" }"), 1.0);
        check(
            &e,
            ErrorKind::MissingKey,
            3,
            13,
            "[[light]] \"key\" → intensity",
            "a curve table needs `keys = [[frame, value], ...]`",
        );
        let e = fail_at(
            &light("intensity = { keys = [[1, 0]], interp = \"smooth\" }"),
            1.0,
        );
        check(
            &e,
            ErrorKind::UnknownKey,
            3,
            32,
            "[[light]] \"key\" → intensity.interp",
            "unknown key `interp` in a curve",
        );
        assert_eq!(e.help(), Some("did you mean `interpolation`?"));
        let e = fail_at(
            &light("intensity = { keys = [[1, 0]], interpolation = \"smoth\" }"),
            1.0,
        );
        check(
            &e,
            ErrorKind::InvalidValue,
            3,
            48,
            "[[light]] \"key\" → intensity.interpolation",
            "expected one of \"step\", \"linear\", \"smooth\", \"catmull-rom\", got \"smoth\"",
        );
        assert_eq!(e.help(), Some("did you mean \"smooth\"?"));
        // A sub-table is a curve table too.
        let doc = at(
            "[[light]]\nname = \"key\"\n[light.intensity]\nkeys = [[1, 0], [3, 1]]\ninterpolation = \"step\"\n",
            2.0,
        );
        assert_eq!(intensity(&doc), 0.0);
    }

    #[test]
    fn integers_cannot_be_animated() {
        let e = fail_at(&light("id = [[1, 1], [10, 2]]"), 1.0);
        check(
            &e,
            ErrorKind::WrongType,
            3,
            6,
            "[[light]] \"key\" → id",
            "an integer cannot be animated: expected a constant integer, got an array",
        );
        let e = fail_at(
            "[[shadow]]\nname = \"s\"\nsamples = { keys = [[1, 4], [9, 16]] }\n",
            1.0,
        );
        check(
            &e,
            ErrorKind::WrongType,
            3,
            11,
            "[[shadow]] \"s\" → samples",
            "an integer cannot be animated",
        );
        let e = fail_at(
            "[[texture]]\nname = \"n\"\nkind = \"noise\"\noctaves = [[1, 2], [9, 4]]\n",
            1.0,
        );
        check(
            &e,
            ErrorKind::WrongType,
            4,
            11,
            "[[texture]] \"n\" → octaves",
            "an integer cannot be animated",
        );
    }

    #[test]
    fn render_cannot_be_animated() {
        let e = fail_at("[render]\nspp = [[1, 4], [10, 16]]\n", 1.0);
        check(
            &e,
            ErrorKind::WrongType,
            2,
            7,
            "[render] → spp",
            "an integer cannot be animated",
        );
        assert!(e.help().unwrap().contains("same for every frame"), "{e}");
        let e = fail_at(
            "[render]\nbackground = [[1, [0, 0, 0]], [9, [1, 1, 1]]]\n",
            1.0,
        );
        check(
            &e,
            ErrorKind::WrongType,
            2,
            14,
            "[render] → background",
            "expected a constant, got keys",
        );
        assert!(e.help().unwrap().contains("same for every frame"), "{e}");
        let e = fail_at(
            "[render]\nfilter = \"gaussian\"\nfilter_radius = [[1, 1], [2, 2]]\n",
            1.0,
        );
        assert_eq!((e.kind(), e.line()), (ErrorKind::WrongType, Some(3)));
    }

    #[test]
    fn frames_must_be_a_range() {
        let e = fail_at("[render]\nframes = \"48-1\"\n", 1.0);
        check(
            &e,
            ErrorKind::InvalidValue,
            2,
            10,
            "[render] → frames",
            "the range ends (at 1) before it starts (at 48)",
        );
        let e = fail_at("[render]\nframes = \"1-48:0\"\n", 1.0);
        check(
            &e,
            ErrorKind::InvalidValue,
            2,
            10,
            "[render] → frames",
            "the step \"0\"",
        );
        let e = fail_at("[render]\nframes = [1, 48]\n", 1.0);
        check(
            &e,
            ErrorKind::WrongType,
            2,
            10,
            "[render] → frames",
            "expected a frame range, got an array",
        );
        assert!(e.help().unwrap().contains("\"1-48\""), "{e}");
    }

    #[test]
    fn words_cannot_be_animated() {
        // (A keyed `transform` is read: tests/light_model_keys.rs.)
        let e = fail_at(&light("shape = [[1, \"none\"]]"), 1.0);
        check(
            &e,
            ErrorKind::WrongType,
            3,
            9,
            "[[light]] \"key\" → shape",
            "expected a string, got an array",
        );
        assert_eq!(e.help(), Some("only numbers and vectors can be animated"));
    }

    #[test]
    fn a_placement_that_degenerates_at_a_frame_says_which() {
        // `from` passes through `to` at frame 2.
        let text = light("from = [[1, [0, 0, 0]], [3, [0, 2, 0]]]\nto = [0, 1, 0]");
        assert!(rig::parse_str_frame(&text, None, 1.5).is_ok());
        let e = fail_at(&text, 2.0);
        assert_eq!(e.kind(), ErrorKind::Degenerate);
        assert!(e.message().ends_with("at frame 2"), "{e}");
        // A normal that flips through zero.
        let e = fail_at(
            "[[blocker]]\nname = \"b\"\ncenter = [0, 0, 0]\nnormal = [[1, [0, 0, 1]], [3, [0, 0, -1]]]\nwidth = 1\nheight = 1\n",
            2.0,
        );
        check(
            &e,
            ErrorKind::Degenerate,
            4,
            1,
            "[[blocker]] \"b\" → normal",
            "the direction is zero at frame 2",
        );
        // cutoff keyed below a constant cuton.
        let e = fail_at(&light("cuton = 2\ncutoff = [[1, 5], [11, 0.5]]"), 9.0);
        assert_eq!(e.kind(), ErrorKind::OutOfRange);
        assert!(
            e.message()
                .contains("`cutoff` (1.4) must be greater than `cuton` (2) at frame 9"),
            "{e}"
        );
    }

    #[test]
    fn mangled_keys_never_panic() {
        // Every prefix of a keyed file, at a few frames: an error or a
        // document, never a panic.
        let text = "[[light]]\nname = \"k\"\nintensity = { keys = [[1, 0.5], [24, [1, 2]]], interpolation = \"smooth\" }\nfrom = [[1, [0, 5, 0]], [2, 3]]\n";
        for end in 0..=text.len() {
            if let Some(prefix) = text.get(..end) {
                for frame in [-1.0, 1.0, 12.0, 30.0] {
                    let _ = rig::parse_str_frame(prefix, None, frame);
                }
            }
        }
    }
}
