//! EXR files: bit-exact round trips, and errors (never panics) for missing,
//! corrupt, camera-less, wrong-channel and wrong-size files.

use crate::support::overhead;
use exr::prelude::{
    AttributeValue, Encoding, Image, Layer, LayerAttributes, SpecificChannels, Text, WritableImage,
};
use glam::{Mat4, Quat, Vec2, Vec3};
use projector::{Frame, Projection};
use shadowmap::{
    DepthMap, ErrorKind, ATTR_HALF_SIZE, ATTR_PROJECTION, ATTR_SHEAR, ATTR_WORLD_FROM_FRAME,
};
use std::path::Path;

fn awkward_frames() -> Vec<Frame> {
    let m = Mat4::from_scale_rotation_translation(
        Vec3::new(1.5, 0.75, 2.0),
        Quat::from_euler(glam::EulerRot::YXZ, 0.3, -1.1, 0.7),
        Vec3::new(-3.1, 7.3, 1e-7),
    );
    vec![
        overhead(Projection::Perspective, 0.37).with_shear(Vec2::new(0.1, -0.3)),
        Frame::from_matrix(m)
            .unwrap()
            .with_window(Projection::Parallel, Vec2::new(2.5, 1.0 / 3.0))
            .unwrap()
            .with_shear(Vec2::new(-0.7, 0.01)),
    ]
}

fn awkward_map(frame: Frame) -> DepthMap {
    DepthMap::from_fn(frame, 37, 23, |x, y| match (x * 7 + y * 3) % 5 {
        0 => f32::INFINITY,
        1 => -(x as f32) / 3.0,
        2 => f32::MIN_POSITIVE,
        _ => 1.0 / (1.0 + x as f32 + 13.0 * y as f32),
    })
    .unwrap()
}

#[test]
fn round_trips_are_bit_exact() {
    let dir = tempfile::tempdir().unwrap();
    for (i, frame) in awkward_frames().into_iter().enumerate() {
        let map = awkward_map(frame);
        let path = dir.path().join(format!("map{i}.exr"));
        map.write_exr(&path).unwrap();
        let back = DepthMap::read_exr(&path).unwrap();
        assert_eq!(back.frame(), map.frame());
        assert_eq!((back.width(), back.height()), (37, 23));
        let bits = |m: &DepthMap| m.depths().iter().map(|d| d.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&map));
        assert_eq!(back, map);
        // Rewriting over an existing file works, and leaves no temporary.
        map.write_exr(&path).unwrap();
    }
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn read_exr_sized_checks_the_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.exr");
    awkward_map(awkward_frames()[0]).write_exr(&path).unwrap();
    assert!(DepthMap::read_exr_sized(&path, 37, 23).is_ok());
    let e = DepthMap::read_exr_sized(&path, 64, 64).unwrap_err();
    assert!(
        matches!(
            e.kind(),
            ErrorKind::SizeMismatch {
                expected: (64, 64),
                found: (37, 23)
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string().contains("m.exr") && e.to_string().contains("37x23"),
        "{e}"
    );
}

/// The error for reading `path`, which must name it.
fn read_error(path: &Path) -> ErrorKind {
    let e = DepthMap::read_exr(path).unwrap_err();
    assert!(e.to_string().contains(&*path.to_string_lossy()), "{e}");
    assert_eq!(e.path(), Some(path));
    e.into_kind()
}

#[test]
fn missing_and_corrupt_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.exr");
    assert!(matches!(read_error(&missing), ErrorKind::Io(_)));
    assert!(matches!(
        read_error(dir.path()),
        ErrorKind::Io(_) | ErrorKind::Exr(_)
    ));

    let garbage = dir.path().join("garbage.exr");
    std::fs::write(&garbage, b"this is not an OpenEXR file at all").unwrap();
    assert!(matches!(read_error(&garbage), ErrorKind::Exr(_)));
    let empty = dir.path().join("empty.exr");
    std::fs::write(&empty, b"").unwrap();
    assert!(matches!(read_error(&empty), ErrorKind::Exr(_)));

    // A good file cut short at every few bytes, and one with bytes flipped
    // in its pixel data: errors, never panics.
    let good = dir.path().join("good.exr");
    awkward_map(awkward_frames()[1]).write_exr(&good).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let cut = dir.path().join("cut.exr");
    for len in (0..bytes.len()).step_by(37) {
        std::fs::write(&cut, &bytes[..len]).unwrap();
        let result = DepthMap::read_exr(&cut);
        assert!(result.is_err(), "cut at {len} of {}", bytes.len());
    }
    let flipped = dir.path().join("flipped.exr");
    for at in (bytes.len() / 2..bytes.len()).step_by(53) {
        let mut b = bytes.clone();
        b[at] ^= 0x5a;
        std::fs::write(&flipped, &b).unwrap();
        // Either an error, or (when the flip hits a depth) a valid map.
        if let Ok(map) = DepthMap::read_exr(&flipped) {
            assert_eq!((map.width(), map.height()), (37, 23));
        }
    }
}

/// Writes a one-channel EXR with the given channel name and the camera
/// attributes for which `keep` is true.
fn write_raw(path: &Path, channel: &str, keep: impl Fn(&str) -> bool) {
    let frame = awkward_frames()[0];
    let mut attributes = LayerAttributes::default();
    let values = [
        (
            ATTR_WORLD_FROM_FRAME,
            AttributeValue::Matrix4x4(Mat4::from(frame.world_from_frame()).to_cols_array()),
        ),
        (
            ATTR_PROJECTION,
            AttributeValue::Text(Text::from("perspective")),
        ),
        (
            ATTR_HALF_SIZE,
            AttributeValue::FloatVec2(exr::math::Vec2(0.5, 0.5)),
        ),
        (
            ATTR_SHEAR,
            AttributeValue::FloatVec2(exr::math::Vec2(0.0, 0.0)),
        ),
    ];
    for (name, value) in values {
        if keep(name) {
            attributes.other.insert(Text::from(name), value);
        }
    }
    let pixels = SpecificChannels::build()
        .with_channel(channel)
        .with_pixel_fn(|_: exr::math::Vec2<usize>| (2.0f32,));
    let layer = Layer::new((8, 4), attributes, Encoding::UNCOMPRESSED, pixels);
    Image::from_layer(layer).write().to_file(path).unwrap();
}

#[test]
fn files_without_the_camera_or_the_channel_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let ok = dir.path().join("ok.exr");
    write_raw(&ok, "Z", |_| true);
    let map = DepthMap::read_exr(&ok).unwrap();
    assert_eq!(map.depths(), &[2.0; 32]);

    for attribute in [
        ATTR_WORLD_FROM_FRAME,
        ATTR_PROJECTION,
        ATTR_HALF_SIZE,
        ATTR_SHEAR,
    ] {
        let path = dir.path().join("no-camera.exr");
        write_raw(&path, "Z", |name| name != attribute);
        match read_error(&path) {
            ErrorKind::Camera { attribute: a, .. } => assert_eq!(a, attribute),
            other => panic!("{attribute}: {other}"),
        }
    }

    let wrong = dir.path().join("wrong-channel.exr");
    write_raw(&wrong, "R", |_| true);
    let kind = read_error(&wrong);
    assert!(matches!(kind, ErrorKind::Channel(_)), "{kind}");
    assert!(kind.to_string().contains('R'), "{kind}");

    // A plain depth image, as other renderers write them: no camera.
    let plain = dir.path().join("plain.exr");
    write_raw(&plain, "Z", |_| false);
    assert!(matches!(read_error(&plain), ErrorKind::Camera { .. }));
}

#[test]
fn writing_into_a_missing_folder_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no/such/folder/m.exr");
    let e = awkward_map(awkward_frames()[0])
        .write_exr(&path)
        .unwrap_err();
    assert!(e.to_string().contains("m.exr"), "{e}");
}
