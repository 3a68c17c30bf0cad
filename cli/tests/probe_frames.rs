//! `lightrig probe --frame N`: animated values answered for that frame.

mod common;
use common::lightrig;

use serde_json::{json, Value};
use std::path::Path;

/// A shapeless light without falloff: what reaches a point is its
/// intensity times its color. The intensity is keyed linearly (0 at frame
/// 1, 2 at frame 11: 0.2 per frame), the color steps to red at frame 11.
const RIG: &str = r#"
[render]
frames = "6-11"

[[light]]
name = "fill"
shape = "none"
from = [0, 5, 0]
to = [0, 0, 0]
intensity = [[1, 0.0], [11, 2.0]]
color = { keys = [[1, [1, 1, 1]], [11, [1, 0, 0]]], interpolation = "step" }
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// The light's color at the origin, probed at `frame` (or the default).
fn color_at(rig: &str, frame: Option<&str>) -> Vec<f64> {
    let mut args = vec!["probe", rig, "--at", "0,0,0", "--json"];
    if let Some(f) = frame {
        args.extend(["--frame", f]);
    }
    let (ok, out, err) = lightrig(&args);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    v["lights"][0]["color"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[track_caller]
fn assert_close(got: &[f64], want: [f64; 3]) {
    let ok = got.len() == 3 && got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-5);
    assert!(ok, "{got:?} vs {want:?}");
}

#[test]
fn each_frame_answers_with_its_own_values() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "shot.rig", RIG);
    assert_close(&color_at(&rig, Some("1")), [0.0, 0.0, 0.0]);
    assert_close(&color_at(&rig, Some("3.5")), [0.5, 0.5, 0.5]);
    assert_close(&color_at(&rig, Some("10")), [1.8, 1.8, 1.8]);
    assert_close(&color_at(&rig, Some("11")), [2.0, 0.0, 0.0]);
    // Past the last key the values hold; before the first too.
    assert_close(&color_at(&rig, Some("40")), [2.0, 0.0, 0.0]);
    assert_close(&color_at(&rig, Some("-3")), [0.0, 0.0, 0.0]);
}

#[test]
fn the_default_frame_is_the_first_of_render_frames_or_1() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "shot.rig", RIG);
    assert_close(&color_at(&rig, None), [1.0, 1.0, 1.0]);
    let without = RIG.replace("frames = \"6-11\"", "");
    let rig = write(dir.path(), "plain.rig", &without);
    assert_close(&color_at(&rig, None), [0.0, 0.0, 0.0]);
}

#[test]
fn a_value_out_of_range_at_the_frame_is_reported_with_the_frame() {
    let dir = tempfile::tempdir().unwrap();
    let text = "[[light]]\nname = \"fill\"\nshape = \"none\"\nintensity = [[1, 1], [11, -1]]\n";
    let rig = write(dir.path(), "bad.rig", text);
    let (ok, out, _) = lightrig(&["probe", &rig, "--at", "0,0,0", "--frame", "4", "--json"]);
    assert!(ok);
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["lights"][0]["name"], json!("fill"));
    let (ok, _, err) = lightrig(&["probe", &rig, "--at", "0,0,0", "--frame", "8"]);
    assert!(!ok);
    assert!(
        err.contains("bad.rig:4:1") && err.contains("must be >= 0, got -0.4 at frame 8"),
        "{err}"
    );
}

#[test]
fn a_bad_frame_argument_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "shot.rig", RIG);
    for bad in ["abc", "nan", "inf", ""] {
        let (ok, _, err) = lightrig(&["probe", &rig, "--at", "0,0,0", "--frame", bad]);
        assert!(!ok, "--frame {bad:?} was accepted");
        assert!(err.contains("expected a frame number"), "{bad:?}: {err}");
    }
}
