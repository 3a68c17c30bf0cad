//! `lightrig render` over frames: `--frame`, `--frames`, `[render] frames`,
//! frame-numbered output names, and frames rendered independently.
//!
//! The scenes are small (32 × 24, 1 spp, no fog) and written to a tempdir.
//! EXRs are read back through `lightrig::ImageCache` (the `exr` crate
//! underneath), as linear 32-bit values of each stored channel.

mod common;

use lightrig::{ColorSpace, ImageCache};
use std::path::{Path, PathBuf};
use std::process::Command;

/// `lightrig ARGS`: success and stderr.
fn lightrig(args: &[&str]) -> (bool, String) {
    let (ok, _, err) = common::lightrig(args);
    (ok, err)
}

#[track_caller]
fn render_ok(args: &[&str]) -> String {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    let (ok, err) = lightrig(&all);
    assert!(ok, "lightrig {all:?} failed:\n{err}");
    err
}

#[track_caller]
fn render_err(args: &[&str]) -> String {
    let mut all = vec!["render"];
    all.extend_from_slice(args);
    let (ok, err) = lightrig(&all);
    assert!(!ok, "lightrig {all:?} should have failed");
    err
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    s(&p)
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

/// The values of one channel of an EXR, row-major over its data window,
/// with the window's size.
fn channel(path: &Path, name: &str) -> (usize, usize, Vec<f32>) {
    let img = ImageCache::new()
        .load(path, ColorSpace::Linear)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let c = img.channel_index(name).unwrap_or_else(|| {
        panic!(
            "{}: no channel {name} in {:?}",
            path.display(),
            img.channels()
        )
    });
    let (w, h) = (img.width(), img.height());
    let mut v = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            v.push(img.texel(0, x, y, c));
        }
    }
    (w, h, v)
}

/// The files of a folder, sorted, without the scenes.
fn outputs(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".rig"))
        .collect();
    v.sort();
    v
}

/// A floor under a shapeless light without falloff, seen from above at
/// an angle: what a pixel receives is the intensity times the diffuse
/// term, so the light's layer scales exactly with its intensity. Here the
/// intensity is keyed linearly 1 → 3 over frames 1–3 (it is the frame
/// number) and the color steps to red at frame 3.
const KEYED: &str = r#"
[render]
width = 32
height = 24
spp = 1
frames = "1-3"

[camera]
from = [0, 3, 4]
to = [0, 0, 0]

[[light]]
name = "key"
shape = "none"
from = [1, 5, 2]
to = [0, 0, 0]
intensity = [[1, 1.0], [3, 3.0]]
color = { keys = [[1, [1, 1, 1]], [3, [1, 0, 0]]], interpolation = "step" }

[[object]]
name = "floor"
primitive = "plane"
size = 40
"#;

#[test]
fn a_linear_intensity_key_scales_the_light_layer_by_the_curve() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "keyed.rig", KEYED);
    let out = s(&dir.path().join("keyed.####.exr"));
    // No flag: the file's [render] frames, 1-3.
    render_ok(&[&rig, "-o", &out, "--quiet"]);
    assert_eq!(
        outputs(dir.path()),
        ["keyed.0001.exr", "keyed.0002.exr", "keyed.0003.exr"]
    );
    let frame = |n: u32, ch: &str| channel(&dir.path().join(format!("keyed.000{n}.exr")), ch).2;

    let r1 = frame(1, "key.R");
    assert!(
        r1.iter().all(|&v| v > 0.05),
        "the floor fills the view, lit"
    );
    // The light layers are half floats: equal to 2^-10 relative.
    for (n, want) in [(2, 2.0f32), (3, 3.0)] {
        for (a, b) in r1.iter().zip(frame(n, "key.R")) {
            assert!(
                (b / a - want).abs() < 2e-3 * want,
                "frame {n}: {b} vs {want} x {a}"
            );
        }
    }
    // The beauty is 32-bit float and the sum of the one layer.
    let b1 = frame(1, "R");
    for (a, b) in b1.iter().zip(frame(2, "R")) {
        assert!(
            (b / a - 2.0).abs() < 1e-5,
            "beauty at frame 2: {b} vs 2 x {a}"
        );
    }
    // Step: white through frame 2, red from frame 3.
    assert_eq!(frame(2, "key.G"), frame(2, "key.R"));
    assert!(frame(3, "key.G").iter().all(|&v| v == 0.0));
    assert!(frame(3, "key.B").iter().all(|&v| v == 0.0));
}

/// A spot light whose `from` is keyed from x = −1 to x = 1 over frames 1–3
/// (linear: x = 0 at frame 2), its aim point from x = −1 to x = 1 too.
fn moving(from: &str, to: &str) -> String {
    format!(
        r#"
[render]
width = 32
height = 24
spp = 1

[camera]
from = [0, 3, 4]
to = [0, 0, 0]

[[light]]
name = "spot"
angle = 20
width_edge = 0.05
height_edge = 0.05
from = {from}
to = {to}
intensity = 2

[[object]]
name = "floor"
primitive = "plane"
size = 40

[[object]]
name = "ball"
primitive = "sphere"
radius = 0.4
translate = [0.5, 0.4, 0]
"#
    )
}

#[test]
fn a_keyed_position_at_a_frame_is_the_still_scene_with_the_curves_value() {
    let dir = tempfile::tempdir().unwrap();
    let animated = write(
        dir.path(),
        "moving.rig",
        &moving(
            "[[1, [-1, 4, 0]], [3, [1, 4, 0]]]",
            "[[1, [-1, 0, 0]], [3, [1, 0, 0]]]",
        ),
    );
    let still = write(dir.path(), "still.rig", &moving("[0, 4, 0]", "[0, 0, 0]"));
    let start = write(dir.path(), "start.rig", &moving("[-1, 4, 0]", "[-1, 0, 0]"));
    let a = s(&dir.path().join("a.####.exr"));
    render_ok(&[&animated, "-o", &a, "--frames", "1-3", "-q"]);
    render_ok(&[&still, "-o", &s(&dir.path().join("still.exr")), "-q"]);
    render_ok(&[&start, "-o", &s(&dir.path().join("start.exr")), "-q"]);
    let bytes = |n: &str| std::fs::read(dir.path().join(n)).unwrap();
    assert_eq!(
        bytes("a.0002.exr"),
        bytes("still.exr"),
        "frame 2 = the value at frame 2"
    );
    assert_eq!(
        bytes("a.0001.exr"),
        bytes("start.exr"),
        "frame 1 = the first key"
    );
    // And the light did move: frames 1 and 3 differ, pixel by pixel.
    let f1 = channel(&dir.path().join("a.0001.exr"), "spot.R").2;
    let f3 = channel(&dir.path().join("a.0003.exr"), "spot.R").2;
    let changed = f1.iter().zip(&f3).filter(|(a, b)| a != b).count();
    assert!(changed > f1.len() / 10, "only {changed} pixels changed");
}

/// Frames 1–4 rendered in one call, one call per frame in reverse order,
/// and as a farm would split them (1-2 and 3-4) give byte-identical files.
#[test]
fn one_call_or_one_frame_at_a_time_gives_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(
        dir.path(),
        "shot.rig",
        &moving("[[1, [-1, 4, 0]], [4, [1, 4, 1]]]", "{ keys = [[1, [0, 0, 0]], [2, [1, 0, 0]], [4, [0, 0, -1]]], interpolation = \"smooth\" }"),
    );
    let (all, single, split) = (
        dir.path().join("all"),
        dir.path().join("one"),
        dir.path().join("split"),
    );
    for d in [&all, &single, &split] {
        std::fs::create_dir(d).unwrap();
    }
    let exr = |d: &Path| s(&d.join("f.####.exr"));
    let png = |d: &Path| s(&d.join("f.%04d.png"));
    render_ok(&[
        &rig,
        "-o",
        &exr(&all),
        "--png",
        &png(&all),
        "--frames",
        "1-4",
        "-q",
    ]);
    for f in ["4", "3", "2", "1"] {
        render_ok(&[
            &rig,
            "-o",
            &exr(&single),
            "--png",
            &png(&single),
            "--frame",
            f,
            "-q",
        ]);
    }
    for r in ["3-4", "1-2"] {
        render_ok(&[
            &rig,
            "-o",
            &exr(&split),
            "--png",
            &png(&split),
            "--frames",
            r,
            "-q",
        ]);
    }
    let names = outputs(&all);
    assert_eq!(names.len(), 8, "{names:?}");
    assert_eq!(outputs(&single), names);
    assert_eq!(outputs(&split), names);
    for n in &names {
        let want = std::fs::read(all.join(n)).unwrap();
        assert_eq!(
            std::fs::read(single.join(n)).unwrap(),
            want,
            "{n} one at a time"
        );
        assert_eq!(std::fs::read(split.join(n)).unwrap(), want, "{n} split");
    }
    // The frames do differ from each other.
    assert_ne!(
        std::fs::read(all.join("f.0001.exr")).unwrap(),
        std::fs::read(all.join("f.0004.exr")).unwrap()
    );
}

#[test]
fn a_step_renders_exactly_its_frames() {
    let dir = tempfile::tempdir().unwrap();
    // Intensity = frame number over 1-9.
    let rig = write(
        dir.path(),
        "nine.rig",
        &KEYED
            .replace("[[1, 1.0], [3, 3.0]]", "[[1, 1.0], [9, 9.0]]")
            .replace("frames = \"1-3\"\n", ""),
    );
    let out = s(&dir.path().join("n.####.exr"));
    let log = render_ok(&[
        &rig,
        "-o",
        &out,
        "--png",
        &s(&dir.path().join("n.####.png")),
        "--frames",
        "1-9:4",
    ]);
    assert_eq!(
        outputs(dir.path()),
        [
            "n.0001.exr",
            "n.0001.png",
            "n.0005.exr",
            "n.0005.png",
            "n.0009.exr",
            "n.0009.png"
        ]
    );
    // One progress line per frame, naming it.
    let lines: Vec<&str> = log.lines().filter(|l| l.starts_with("frame ")).collect();
    assert_eq!(lines.len(), 3, "{log}");
    for (line, (f, file)) in
        lines
            .iter()
            .zip([(1, "n.0001.exr"), (5, "n.0005.exr"), (9, "n.0009.exr")])
    {
        assert!(
            line.starts_with(&format!("frame {f} (")) && line.ends_with(file),
            "{line}"
        );
    }
    // Frame 5 has intensity 5 (red: the color has stepped to red at 3).
    let r1 = channel(&dir.path().join("n.0001.exr"), "key.R").2;
    let r5 = channel(&dir.path().join("n.0005.exr"), "key.R").2;
    for (a, b) in r1.iter().zip(&r5) {
        assert!((b / a - 5.0).abs() < 1e-2, "{b} vs 5 x {a}");
    }
    // Quiet: nothing on stderr.
    let quiet = render_ok(&[&rig, "-o", &out, "--frames", "1-9:4", "--quiet"]);
    assert!(quiet.trim().is_empty(), "{quiet}");
}

#[test]
fn a_crop_applies_to_each_frame() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "keyed.rig", KEYED);
    render_ok(&[&rig, "-o", &s(&dir.path().join("full.####.exr")), "-q"]);
    render_ok(&[
        &rig,
        "-o",
        &s(&dir.path().join("crop.####.exr")),
        "--crop",
        "4,6,20,18",
        "-q",
    ]);
    for f in 1..=3 {
        let (fw, _, full) = channel(&dir.path().join(format!("full.000{f}.exr")), "key.R");
        let (w, h, crop) = channel(&dir.path().join(format!("crop.000{f}.exr")), "key.R");
        assert_eq!((w, h), (16, 12));
        for y in 0..h {
            for x in 0..w {
                assert_eq!(
                    crop[y * w + x],
                    full[(y + 6) * fw + x + 4],
                    "frame {f} ({x}, {y})"
                );
            }
        }
    }
}

#[test]
fn several_frames_need_a_pattern_in_every_output_name() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "keyed.rig", KEYED);
    let plain = s(&dir.path().join("out.exr"));
    // [render] frames is 1-3: a plain name is an error, and says what to do.
    let e = render_err(&[&rig, "-o", &plain]);
    assert!(
        e.contains("3 frames") && e.contains("out.exr") && e.contains("####"),
        "{e}"
    );
    let e = render_err(&[&rig, "-o", &plain, "--frames", "2-3"]);
    assert!(e.contains("2 frames") && e.contains("out.####.exr"), "{e}");
    // The PNG's name too.
    let e = render_err(&[
        &rig,
        "-o",
        &s(&dir.path().join("out.####.exr")),
        "--png",
        &s(&dir.path().join("out.png")),
        "--frames",
        "1-2",
    ]);
    assert!(
        e.contains("--png") && e.contains("out.png") && e.contains("####"),
        "{e}"
    );
    assert!(
        outputs(dir.path()).is_empty(),
        "nothing is written: {:?}",
        outputs(dir.path())
    );

    // One frame may go to a plain name; a pattern there gets the frame.
    render_ok(&[&rig, "-o", &plain, "--frame", "2", "-q"]);
    render_ok(&[
        &rig,
        "-o",
        &s(&dir.path().join("one.%d.exr")),
        "--frame",
        "3",
        "-q",
    ]);
    assert_eq!(outputs(dir.path()), ["one.3.exr", "out.exr"]);
    let (_, _, r) = channel(&dir.path().join("out.exr"), "key.R");
    let (_, _, g) = channel(&dir.path().join("out.exr"), "key.G");
    assert_eq!(r, g, "frame 2 is still white");

    // --frame and --frames together, and bad ranges, are refused.
    let e = render_err(&[&rig, "-o", &plain, "--frame", "2", "--frames", "1-3"]);
    assert!(e.contains("--frame") && e.contains("--frames"), "{e}");
    let e = render_err(&[&rig, "-o", &plain, "--frames", "9-1"]);
    assert!(e.contains("9-1"), "{e}");
    let e = render_err(&[&rig, "-o", &plain, "--frames", "1-9:0"]);
    assert!(e.contains("1-9:0"), "{e}");
}

#[test]
fn a_still_renders_frame_1_and_negative_frames_work() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(
        dir.path(),
        "still.rig",
        &KEYED
            .replace("frames = \"1-3\"\n", "")
            .replace("[[1, 1.0], [3, 3.0]]", "[[-2, 1.0], [1, 4.0]]"),
    );
    let log = render_ok(&[&rig, "-o", &s(&dir.path().join("s.####.exr"))]);
    assert!(
        !log.starts_with("frame"),
        "a still has the plain summary: {log}"
    );
    render_ok(&[
        &rig,
        "-o",
        &s(&dir.path().join("n.####.exr")),
        "--frames",
        "-2--1",
        "-q",
    ]);
    let mut want: Vec<PathBuf> = ["n.-002.exr", "n.-001.exr", "s.0001.exr"]
        .iter()
        .map(|n| dir.path().join(n))
        .collect();
    want.sort();
    let mut got: Vec<PathBuf> = outputs(dir.path())
        .iter()
        .map(|n| dir.path().join(n))
        .collect();
    got.sort();
    assert_eq!(got, want);
    // Intensity 1 at frame -2, 4 at frame 1.
    let a = channel(&dir.path().join("n.-002.exr"), "key.R").2;
    let b = channel(&dir.path().join("s.0001.exr"), "key.R").2;
    for (a, b) in a.iter().zip(&b) {
        assert!((b / a - 4.0).abs() < 1e-2, "{b} vs 4 x {a}");
    }
}

#[test]
fn help_explains_frames_with_examples() {
    let out = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .args(["render", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for s in [
        "--frame <N>",
        "--frames <START-END[:STEP]>",
        "out.####.exr",
        "--frames 1-48:4",
        "[render] frames",
    ] {
        assert!(help.contains(s), "help lacks {s}:\n{help}");
    }
}

/// `--exr-compression` writes the same pixels with every codec, explains
/// itself in --help, and a wrong codec is an error naming the choices.
#[test]
fn exr_compression_changes_the_file_not_the_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(
        dir.path(),
        "still.rig",
        &KEYED.replace("frames = \"1-3\"\n", ""),
    );
    let mut sizes = Vec::new();
    let mut pixels = Vec::new();
    for codec in ["zip", "rle", "piz", "none"] {
        let out = dir.path().join(format!("{codec}.exr"));
        render_ok(&[&rig, "-o", &s(&out), "--exr-compression", codec, "-q"]);
        sizes.push(std::fs::metadata(&out).unwrap().len());
        pixels.push((channel(&out, "R").2, channel(&out, "key.G").2));
    }
    assert!(pixels.iter().all(|p| *p == pixels[0]));
    assert!(sizes[0] < sizes[3] && sizes[1] < sizes[3], "{sizes:?}");
    let err = render_err(&[
        &rig,
        "-o",
        &s(&dir.path().join("x.exr")),
        "--exr-compression",
        "lzw",
    ]);
    assert!(err.contains("lzw") && err.contains("rle"), "{err}");
    let help = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .args(["render", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("--exr-compression <CODEC>"), "{help}");
}
