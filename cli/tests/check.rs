//! `lightrig check`: reads a scene as render does, without rendering.

mod common;
use common::lightrig;

#[test]
fn a_shipped_scene_checks_and_is_summarized() {
    let rig = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fig11.rig");
    let (ok, out, err) = lightrig(&["check", rig]);
    assert!(ok, "{err}");
    assert!(
        out.contains("3 light(s)") && out.contains("key") && out.contains("1 map(s)"),
        "{out}"
    );
    let (ok, out, _) = lightrig(&["check", rig, "--quiet"]);
    assert!(ok && out.is_empty());
}

#[test]
fn every_frame_is_checked_with_all_frames() {
    let dir = tempfile::tempdir().unwrap();
    let rig = dir.path().join("a.rig");
    // Frame 3's intensity is negative: only a check of every frame finds it.
    std::fs::write(
        &rig,
        "[render]\nframes = \"1-3\"\n[[light]]\nname = \"k\"\nshape = \"none\"\nintensity = [[1, 1.0], [2, 0.5], [3, -1.0]]\n",
    )
    .unwrap();
    let rig = rig.to_str().unwrap();
    let (ok, out, err) = lightrig(&["check", rig]);
    assert!(ok, "the first frame is fine: {err}");
    assert_eq!(out.lines().count(), 1);
    let (ok, _, err) = lightrig(&["check", rig, "--all-frames"]);
    assert!(!ok);
    assert!(
        err.contains("a.rig:6:") && err.contains("intensity") && err.contains("frame 3"),
        "{err}"
    );
}

#[test]
fn a_missing_texture_is_reported_with_its_file() {
    let dir = tempfile::tempdir().unwrap();
    let rig = dir.path().join("t.rig");
    std::fs::write(
        &rig,
        "[[light]]\nname = \"k\"\ntextures = [\"leaves\"]\n[[texture]]\nname = \"leaves\"\nkind = \"cookie\"\nfile = \"nowhere/leaves.png\"\n",
    )
    .unwrap();
    let (ok, _, err) = lightrig(&["check", rig.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("leaves.png") && err.contains("t.rig"), "{err}");
}
