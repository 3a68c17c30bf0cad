//! `lightrig render --half`: the channel types of the EXR it writes, read
//! from the file's header by hand (the OpenEXR `channels` attribute, a
//! `chlist`), so the check does not go through the `exr` crate that wrote
//! the file.

use std::path::Path;
use std::process::Command;

/// A small scene with two lights and fog, so every kind of channel exists.
const SCENE: &str = r#"[render]
width = 16
height = 12
spp = 1

[camera]
from = [0, 3, 3]
to = [0, 0, 0]

[fog]
density = 0.05
step_length = 0.5

[[light]]
name = "key"
from = [0, 4, 0]
to = [0, 0, 0]
shape = "none"
intensity = 1e6

[[light]]
name = "fill"
from = [2, 3, 2]
to = [0, 0, 0]
shape = "none"

[[object]]
name = "floor"
primitive = "plane"
size = 20
"#;

/// An EXR pixel type, as the `chlist` attribute stores it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PixelType {
    Uint,
    Half,
    Float,
}

/// Every channel of the EXR at `path` with its pixel type, in header order.
fn channels(path: &Path) -> Vec<(String, PixelType)> {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01], "not an EXR");
    let mut at = 8; // magic and version
    let cstr = |at: &mut usize| {
        let end = *at + bytes[*at..].iter().position(|&b| b == 0).unwrap();
        let s = String::from_utf8(bytes[*at..end].to_vec()).unwrap();
        *at = end + 1;
        s
    };
    let i32_at = |at: usize| i32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    loop {
        let name = cstr(&mut at);
        assert!(!name.is_empty(), "the header has no channels attribute");
        let kind = cstr(&mut at);
        let size = i32_at(at) as usize;
        at += 4;
        if name != "channels" {
            at += size;
            continue;
        }
        assert_eq!(kind, "chlist");
        let mut list = Vec::new();
        loop {
            let channel = cstr(&mut at);
            if channel.is_empty() {
                return list;
            }
            let pixel_type = match i32_at(at) {
                0 => PixelType::Uint,
                1 => PixelType::Half,
                2 => PixelType::Float,
                other => panic!("{channel}: pixel type {other}"),
            };
            // pixel type, pLinear and 3 reserved bytes, x and y sampling.
            at += 4 + 4 + 8;
            list.push((channel, pixel_type));
        }
    }
}

fn render(dir: &Path, name: &str, extra: &[&str]) -> Vec<(String, PixelType)> {
    let scene = dir.join("scene.rig");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.join(name);
    let status = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .arg("--quiet")
        .args(extra)
        .status()
        .unwrap();
    assert!(status.success());
    channels(&out)
}

#[test]
fn every_channel_is_32_bit_by_default_and_half_makes_layers_and_aovs_half() {
    let dir = tempfile::tempdir().unwrap();
    let full = render(dir.path(), "full.exr", &[]);
    let half = render(dir.path(), "half.exr", &["--half"]);
    let mut names: Vec<&str> = full.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    let mut expected = vec![
        "A",
        "B",
        "G",
        "R",
        "N.X",
        "N.Y",
        "N.Z",
        "Z",
        "fill.B",
        "fill.G",
        "fill.R",
        "fog.B",
        "fog.G",
        "fog.R",
        "id",
        "key.B",
        "key.G",
        "key.R",
        "ultraviolet",
    ];
    expected.sort_unstable();
    assert_eq!(names, expected);
    for (name, t) in &full {
        assert_eq!(*t, PixelType::Float, "{name} without --half");
    }
    assert_eq!(half.len(), full.len());
    for (name, t) in &half {
        let beauty_or_id = ["R", "G", "B", "A", "id"].contains(&name.as_str());
        let expected = if beauty_or_id {
            PixelType::Float
        } else {
            PixelType::Half
        };
        assert_eq!(*t, expected, "{name} with --half");
    }
    assert!(!half.iter().any(|(_, t)| *t == PixelType::Uint));
}

#[test]
fn the_help_says_what_half_costs() {
    let out = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .args(["render", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("--half"), "{help}");
    assert!(help.contains("65504"), "{help}");
    assert!(help.contains("32-bit"), "{help}");
}
