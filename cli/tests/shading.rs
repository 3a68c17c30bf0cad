//! `[render] shading` and `lightrig render --shading` from a scene file to
//! the summary line and the images: where the lights are evaluated.

mod common;
use common::lightrig;
use std::path::Path;

/// A floor filling the view under a soft spot, 32 × 24 at 16 spp; `extra`
/// goes into `[render]`.
fn scene(dir: &Path, extra: &str) -> String {
    let rig = format!(
        r#"
[render]
width = 32
height = 24
spp = 16
{extra}

[camera]
from = [0, 2, 0.01]
to = [0, 0, 0]

[[light]]
name = "spot"
from = [0, 3, 0]
to = [0, 0, 0]
angle = 30
width_edge = 0.3
height_edge = 0.3

[[object]]
name = "floor"
primitive = "plane"
size = 20
"#
    );
    let path = dir.join("shading.rig");
    std::fs::write(&path, rig).unwrap();
    path.to_string_lossy().into_owned()
}

/// Renders and returns the summary line's shading points per pixel.
#[track_caller]
fn points_per_pixel(rig: &str, out: &Path, flags: &[&str]) -> f64 {
    let out = out.to_string_lossy().into_owned();
    let mut args = vec!["render", rig, "-o", &out];
    args.extend_from_slice(flags);
    let (ok, _, err) = lightrig(&args);
    assert!(ok, "{err}");
    let before = err
        .split(" shading points per pixel")
        .next()
        .filter(|_| err.contains(" shading points per pixel"))
        .unwrap_or_else(|| panic!("no shading points on the summary line: {err}"));
    before
        .rsplit(' ')
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("cannot read {before:?}"))
}

#[test]
fn the_file_chooses_and_the_flag_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("out.exr");
    // Every pixel sees the floor: sample shading lights all 16 samples.
    let plain = scene(dir.path(), "");
    assert_eq!(points_per_pixel(&plain, &exr, &[]), 16.0);
    let pixel = points_per_pixel(&plain, &exr, &["--shading", "pixel"]);
    assert!(pixel < 6.0, "--shading pixel: {pixel} points per pixel");
    // The same from the file, and the flag winning over the file.
    let in_file = scene(dir.path(), "shading = \"pixel\"");
    assert_eq!(points_per_pixel(&in_file, &exr, &[]), pixel);
    assert_eq!(
        points_per_pixel(&in_file, &exr, &["--shading", "sample"]),
        16.0
    );
}

#[test]
fn a_misspelt_mode_names_the_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let rig = scene(dir.path(), "shading = \"pixle\"");
    let out = dir.path().join("out.exr");
    let (ok, _, err) = lightrig(&["render", &rig, "-o", &out.to_string_lossy()]);
    assert!(!ok);
    assert!(
        err.contains("shading.rig") && err.contains(":6:") && err.contains("shading"),
        "{err}"
    );
    assert!(err.contains("did you mean \"pixel\""), "{err}");
    assert!(!out.exists(), "no image from a broken scene");
    let (ok, _, err) = lightrig(&["render", &rig, "-o", "x.exr", "--shading", "fast"]);
    assert!(
        !ok && err.contains("sample") && err.contains("pixel"),
        "{err}"
    );
}
