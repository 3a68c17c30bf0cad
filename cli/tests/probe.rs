//! `lightrig probe` end to end: the binary on small rigs written here.

mod common;
use common::lightrig;

use serde_json::Value;
use std::path::Path;

const RIG: &str = r#"
[[light]]
name = "key"
from = [0, 0, 0]
to = [0, 0, 1]
up = [0, 1, 0]
width = 0.5
height = 0.5
width_edge = 0.1
height_edge = 0.1
cutoff = 4
cutoff_edge = 1
falloff = 2
max_intensity = 4
blockers = ["card"]

[[blocker]]
name = "card"
center = [0, 0, 1]
normal = [0, 0, 1]
width = 0.2
height = 0.2
density = 0.5
color = [1, 0, 0]

[[light]]
name = "fill"
shape = "none"
from = [0, 5, 0]
to = [0, 0, 0]
intensity = 0.25
include = ["floor"]
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn close(v: &Value, x: f64) -> bool {
    (v.as_f64().unwrap() - x).abs() < 1e-4
}

#[test]
fn json_reports_every_factor() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "a.rig", RIG);
    // (1.1, 0, 2): window (0.55, 0) halfway through the edge; distance
    // sqrt(1.21 + 4); the card is crossed at (0.55, 0, 1): outside it.
    let (ok, out, err) = lightrig(&["probe", &rig, "--at", "1.1,0,2", "--light", "key", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["point"], serde_json::json!([1.1f32 as f64, 0.0, 2.0]));
    let l = &v["lights"][0];
    assert_eq!(l["name"], "key");
    let f = &l["factors"];
    assert!(close(&f["shape"], 0.5));
    assert!(close(&f["cuton"], 1.0) && close(&f["cutoff"], 1.0) && close(&f["beam"], 1.0));
    assert!(close(&f["falloff"], 1.0 / 5.21));
    assert_eq!(f["blockers"], serde_json::json!([1.0, 1.0, 1.0]));
    assert!(close(&l["color"][0], 0.5 / 5.21));
    let d = &l["direction"];
    let n = (1.21f64 + 4.0).sqrt();
    assert!(close(&d[0], -1.1 / n) && close(&d[2], -2.0 / n));
    assert_eq!(v["lights"].as_array().unwrap().len(), 1);
}

#[test]
fn several_points_give_json_lines_and_text_mode_works() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "a.rig", RIG);
    let pts = write(
        dir.path(),
        "p.txt",
        "# points\n0,0,2\n\n0, 0, 4.5\n0,0,6 # beyond\n",
    );
    let (ok, out, err) = lightrig(&[
        "probe", &rig, "--at", "0,0,0.5", "--points", &pts, "--json", "--object", "wall",
    ]);
    assert!(ok, "{err}");
    let lines: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    // Behind the translucent red card: blockers (1, .5, .5).
    assert_eq!(
        lines[1]["lights"][0]["factors"]["blockers"],
        serde_json::json!([1.0, 0.5, 0.5])
    );
    assert!(close(&lines[2]["lights"][0]["factors"]["cutoff"], 0.5));
    assert!(close(&lines[3]["lights"][0]["factors"]["cutoff"], 0.0));
    // The fill lights only the floor.
    assert_eq!(lines[0]["lights"][1]["selected"], false);
    assert_eq!(lines[0]["lights"][0]["selected"], true);
    let (ok, out, _) = lightrig(&["probe", &rig, "--at", "0,0,2"]);
    assert!(ok);
    assert!(
        out.contains("key") && out.contains("shape") && out.contains("fill"),
        "{out}"
    );
}

#[test]
fn bad_input_names_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(
        dir.path(),
        "bad.rig",
        "[[light]]\nname = \"k\"\nwidth = -1\n",
    );
    let (ok, _, err) = lightrig(&["probe", &rig, "--at", "0,0,0"]);
    assert!(!ok);
    assert!(err.contains("bad.rig:3:") && err.contains("width"), "{err}");
    let (ok, _, err) = lightrig(&["probe", &rig.replace("bad", "missing"), "--at", "0,0,0"]);
    assert!(!ok);
    assert!(err.contains("missing.rig"), "{err}");
    let good = write(dir.path(), "a.rig", RIG);
    let pts = write(dir.path(), "p.txt", "0,0,1\n1,2\n");
    let (ok, _, err) = lightrig(&["probe", &good, "--points", &pts]);
    assert!(!ok);
    assert!(err.contains("p.txt:2"), "{err}");
    let (ok, _, err) = lightrig(&["probe", &good, "--at", "0,0,0", "--light", "nope"]);
    assert!(!ok);
    assert!(err.contains("nope") && err.contains("key"), "{err}");
    let (ok, _, _) = lightrig(&["probe", &good]);
    assert!(!ok, "no points is an error");
}

#[test]
fn the_shipped_probe_example_works() {
    let rig = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/probe.rig");
    let (ok, out, err) = lightrig(&["probe", rig, "--at", "0,0,0", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    assert!(v["lights"].as_array().unwrap().len() >= 3);
}
