//! Loading PNG, JPEG and EXR files: decoding to linear, channels, the
//! shared cache, and bad files (errors naming the file, never panics).

use super::*;
use lightrig_projector::{
    srgb_to_linear, Channel, ColorSpace, Cookie, ImageCache, TextureErrorKind,
};
use std::path::{Path, PathBuf};

fn write_gray8(dir: &Path, name: &str, w: u32, h: u32, v: u8) -> PathBuf {
    let path = dir.join(name);
    image::GrayImage::from_pixel(w, h, image::Luma([v]))
        .save(&path)
        .unwrap();
    path
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// The PNG at `path` with a chunk inserted after IHDR.
fn with_chunk(path: &Path, kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let png = std::fs::read(path).unwrap();
    // Signature (8) + IHDR (4 length + 4 type + 13 data + 4 CRC).
    let at = 8 + 25;
    let mut chunk = (data.len() as u32).to_be_bytes().to_vec();
    let mut body = kind.to_vec();
    body.extend_from_slice(data);
    chunk.extend_from_slice(&body);
    chunk.extend_from_slice(&crc32(&body).to_be_bytes());
    [&png[..at], &chunk[..], &png[at..]].concat()
}

fn write_exr(
    path: &Path,
    w: usize,
    h: usize,
    layer: Option<&str>,
    channels: Vec<(&str, Vec<f32>)>,
) {
    use exr::prelude::*;
    let list: Vec<AnyChannel<FlatSamples>> = channels
        .into_iter()
        .map(|(n, v)| AnyChannel::new(n, FlatSamples::F32(v)))
        .collect();
    let attributes = match layer {
        Some(n) => LayerAttributes::named(n),
        None => LayerAttributes::default(),
    };
    let layer = Layer::new(
        (w, h),
        attributes,
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(list.into()),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

#[test]
fn srgb_png_decodes_to_linear_unless_told_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_gray8(dir.path(), "mid.png", 3, 2, 128);
    let auto = MipImage::load(&path, ColorSpace::Auto).unwrap();
    assert_eq!(auto.channels(), ["Y"]);
    assert_eq!((auto.width(), auto.height()), (3, 2));
    let v = auto.texel(0, 1, 1, 0);
    assert!((v - 0.2158).abs() < 1e-4, "{v}");
    assert_eq!(v, srgb_to_linear(128.0 / 255.0));
    assert_eq!(
        MipImage::load(&path, ColorSpace::Srgb)
            .unwrap()
            .texel(0, 0, 0, 0),
        v
    );
    let linear = MipImage::load(&path, ColorSpace::Linear).unwrap();
    assert_eq!(linear.texel(0, 0, 0, 0), 128.0 / 255.0);
    assert_eq!(auto.path(), Some(path.as_path()));
}

#[test]
fn alpha_stays_linear_and_sixteen_bits_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let rgba = dir.path().join("rgba.png");
    image::RgbaImage::from_pixel(2, 2, image::Rgba([255, 128, 0, 128]))
        .save(&rgba)
        .unwrap();
    let img = MipImage::load(&rgba, ColorSpace::Auto).unwrap();
    assert_eq!(img.channels(), ["R", "G", "B", "A"]);
    assert_eq!(img.texel(0, 1, 0, 0), 1.0);
    assert!((img.texel(0, 1, 0, 1) - 0.2158).abs() < 1e-4);
    assert_eq!(img.texel(0, 1, 0, 2), 0.0);
    assert_eq!(img.texel(0, 1, 0, 3), 128.0 / 255.0);

    let deep = dir.path().join("sixteen.png");
    image::ImageBuffer::<image::LumaA<u16>, _>::from_pixel(2, 1, image::LumaA([32768u16, 16384]))
        .save(&deep)
        .unwrap();
    let img = MipImage::load(&deep, ColorSpace::Auto).unwrap();
    assert_eq!(img.channels(), ["Y", "A"]);
    assert_eq!(img.texel(0, 0, 0, 0), srgb_to_linear(32768.0 / 65535.0));
    assert_eq!(img.texel(0, 0, 0, 1), 16384.0 / 65535.0);
}

#[test]
fn png_gamma_and_srgb_chunks_are_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let plain = write_gray8(dir.path(), "plain.png", 1, 1, 128);
    let load = |bytes: Vec<u8>, name: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        MipImage::load(&p, ColorSpace::Auto)
            .unwrap()
            .texel(0, 0, 0, 0)
    };
    let linear = load(
        with_chunk(&plain, b"gAMA", &100_000u32.to_be_bytes()),
        "g10.png",
    );
    assert_eq!(linear, 128.0 / 255.0);
    let srgb = load(
        with_chunk(&plain, b"gAMA", &45_455u32.to_be_bytes()),
        "g22.png",
    );
    assert_eq!(srgb, srgb_to_linear(128.0 / 255.0));
    let square = load(
        with_chunk(&plain, b"gAMA", &50_000u32.to_be_bytes()),
        "g05.png",
    );
    assert!(
        (square - (128.0f32 / 255.0).powi(2)).abs() < 1e-6,
        "{square}"
    );
    let chunk = load(with_chunk(&plain, b"sRGB", &[0]), "srgb.png");
    assert_eq!(chunk, srgb_to_linear(128.0 / 255.0));
    // cICP: BT.709 primaries, linear transfer (8), full range.
    let cicp = load(with_chunk(&plain, b"cICP", &[1, 8, 0, 1]), "cicp.png");
    assert_eq!(cicp, 128.0 / 255.0);
    // The override wins over the chunk.
    let p = dir.path().join("g10b.png");
    std::fs::write(&p, with_chunk(&plain, b"gAMA", &100_000u32.to_be_bytes())).unwrap();
    assert_eq!(
        MipImage::load(&p, ColorSpace::Srgb)
            .unwrap()
            .texel(0, 0, 0, 0),
        srgb
    );
}

#[test]
fn jpeg_is_srgb() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flat.jpg");
    image::RgbImage::from_pixel(16, 16, image::Rgb([128, 128, 128]))
        .save(&path)
        .unwrap();
    let img = MipImage::load(&path, ColorSpace::Auto).unwrap();
    assert_eq!(img.channels(), ["R", "G", "B"]);
    // A flat block survives JPEG to within a level or two.
    let v = img.texel(0, 8, 8, 1);
    assert!(
        v > srgb_to_linear(126.0 / 255.0) && v < srgb_to_linear(130.0 / 255.0),
        "{v}"
    );
    let lin = MipImage::load(&path, ColorSpace::Linear)
        .unwrap()
        .texel(0, 8, 8, 1);
    assert!((lin - 128.0 / 255.0).abs() < 2.5 / 255.0, "{lin}");
}

#[test]
fn exr_keeps_its_channels_and_values() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("matte.exr");
    // 3 × 2, row 0 at the top.
    write_exr(
        &path,
        3,
        2,
        None,
        vec![
            ("Y", vec![0.0, 0.5, 1.0, 2.0, 4.0, 8.0]),
            ("leaf.mask", vec![1.0, 0.0, 1.0, 0.0, 1.0, 0.0]),
        ],
    );
    let img = MipImage::load(&path, ColorSpace::Auto).unwrap();
    let mut names = img.channels().to_vec();
    names.sort();
    assert_eq!(names, ["Y", "leaf.mask"]);
    let y = img.channel_index("Y").unwrap();
    let m = img.channel_index("leaf.mask").unwrap();
    assert_eq!(img.texel(0, 2, 0, y), 1.0);
    assert_eq!(img.texel(0, 0, 1, y), 2.0);
    assert_eq!(img.texel(0, 1, 1, m), 1.0);
    // EXR is linear: Auto leaves it; an sRGB override decodes it.
    let srgb = MipImage::load(&path, ColorSpace::Srgb).unwrap();
    assert_eq!(srgb.texel(0, 1, 0, y), srgb_to_linear(0.5));
    // Channels by name for cookies; a missing one names the file.
    let img = Arc::new(img);
    let mask = Cookie::new(img.clone(), Channel::Named("leaf.mask".into())).unwrap();
    assert_eq!(mask.value(Vec2::new(0.5, 0.25), 0.0), 1.0);
    let e = Cookie::new(img, Channel::A).unwrap_err();
    assert!(e.to_string().contains("matte.exr"), "{e}");
    assert!(e.to_string().contains("no channel `A`"), "{e}");

    // A named part prefixes its channels; RGBA files read as such.
    let rgba = dir.path().join("rgba.exr");
    write_exr(
        &rgba,
        1,
        1,
        Some("key"),
        vec![
            ("R", vec![0.25]),
            ("G", vec![0.5]),
            ("B", vec![2.0]),
            ("A", vec![1.0]),
        ],
    );
    let img = MipImage::load(&rgba, ColorSpace::Auto).unwrap();
    assert!(img.channel_index("key.B").is_some(), "{:?}", img.channels());
    let plain = dir.path().join("plain.exr");
    exr::prelude::write_rgba_file(&plain, 2, 1, |x, _| (x as f32, 0.5, 0.25, 1.0)).unwrap();
    let img = MipImage::load(&plain, ColorSpace::Auto).unwrap();
    assert_eq!(
        img.sample(Vec2::new(0.75, 0.5), 0.0, Wrap::Clamp),
        glam::Vec4::new(1.0, 0.5, 0.25, 1.0)
    );
}

#[test]
fn the_cache_loads_each_file_once() {
    let dir = tempfile::tempdir().unwrap();
    let png = write_gray8(dir.path(), "a.png", 2, 2, 200);
    let exr_path = dir.path().join("b.exr");
    write_exr(&exr_path, 1, 1, None, vec![("Y", vec![0.5])]);
    let cache = ImageCache::new();
    assert!(cache.is_empty());
    let a1 = cache.load(&png, ColorSpace::Auto).unwrap();
    // Another spelling of the same path is the same file.
    let other = dir.path().join(".").join("a.png");
    let a2 = cache.load(&other, ColorSpace::Auto).unwrap();
    assert!(Arc::ptr_eq(&a1, &a2));
    let b1 = cache.load(&exr_path, ColorSpace::Auto).unwrap();
    let b2 = cache.load(&exr_path, ColorSpace::Auto).unwrap();
    assert!(Arc::ptr_eq(&b1, &b2));
    assert!(!Arc::ptr_eq(&a1, &b1));
    // Decoded differently, a different image.
    let a3 = cache.load(&png, ColorSpace::Linear).unwrap();
    assert!(!Arc::ptr_eq(&a1, &a3));
    assert_eq!(cache.len(), 3);
    // A failure is not remembered.
    let late = dir.path().join("late.png");
    assert!(matches!(
        cache.load(&late, ColorSpace::Auto).unwrap_err().kind(),
        TextureErrorKind::NotFound
    ));
    write_gray8(dir.path(), "late.png", 1, 1, 0);
    assert!(cache.load(&late, ColorSpace::Auto).is_ok());
    // Shared between threads.
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                assert!(Arc::ptr_eq(
                    &cache.load(&png, ColorSpace::Auto).unwrap(),
                    &a1
                ))
            });
        }
    });
}

#[test]
fn bad_files_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere.png");
    let e = MipImage::load(&missing, ColorSpace::Auto).unwrap_err();
    assert!(matches!(e.kind(), TextureErrorKind::NotFound));
    assert_eq!(e.path(), Some(missing.as_path()));
    assert!(e.to_string().contains("nowhere.png: no such file"), "{e}");
    let e = ImageCache::new()
        .load(&missing, ColorSpace::Auto)
        .unwrap_err();
    assert!(e.to_string().contains("nowhere.png"), "{e}");

    let text = dir.path().join("notes.png");
    std::fs::write(&text, "not an image at all").unwrap();
    let e = MipImage::load(&text, ColorSpace::Auto).unwrap_err();
    assert!(matches!(e.kind(), TextureErrorKind::Unsupported(_)), "{e}");
    assert!(e.to_string().starts_with(&text.display().to_string()));

    let empty = dir.path().join("empty.exr");
    std::fs::write(&empty, b"").unwrap();
    assert!(matches!(
        MipImage::load(&empty, ColorSpace::Auto).unwrap_err().kind(),
        TextureErrorKind::Corrupt(_)
    ));

    // A PNG that says it is 0 pixels wide.
    let one = write_gray8(dir.path(), "one.png", 1, 1, 7);
    let mut bytes = std::fs::read(&one).unwrap();
    bytes[16..20].copy_from_slice(&0u32.to_be_bytes());
    let zero = dir.path().join("zero.png");
    std::fs::write(&zero, bytes).unwrap();
    let e = MipImage::load(&zero, ColorSpace::Auto).unwrap_err();
    assert!(matches!(e.kind(), TextureErrorKind::Empty), "{e}");
    assert!(
        e.to_string()
            .contains("zero.png: the image has zero width or height"),
        "{e}"
    );
}

#[test]
fn truncated_files_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    let png = dir.path().join("t.png");
    image::RgbaImage::from_fn(9, 7, |x, y| {
        image::Rgba([x as u8 * 20, y as u8 * 30, 7, 255])
    })
    .save(&png)
    .unwrap();
    files.push(png);
    let jpg = dir.path().join("t.jpg");
    image::RgbImage::from_fn(9, 7, |x, y| image::Rgb([x as u8 * 20, y as u8 * 30, 7]))
        .save(&jpg)
        .unwrap();
    files.push(jpg);
    let exr_path = dir.path().join("t.exr");
    write_exr(
        &exr_path,
        9,
        7,
        None,
        vec![
            ("Y", (0..63).map(|i| i as f32).collect()),
            ("A", vec![1.0; 63]),
        ],
    );
    files.push(exr_path);
    for file in files {
        let bytes = std::fs::read(&file).unwrap();
        assert!(MipImage::decode(&bytes, ColorSpace::Auto).is_ok());
        let cut = dir.path().join("cut");
        for len in 0..bytes.len() {
            std::fs::write(&cut, &bytes[..len]).unwrap();
            if let Err(e) = MipImage::load(&cut, ColorSpace::Auto) {
                assert_eq!(e.path(), Some(cut.as_path()));
            }
            // Damaged, not only short: flip a byte.
            let mut flipped = bytes.clone();
            flipped[len] ^= 0x5A;
            let _ = MipImage::decode(&flipped, ColorSpace::Auto);
        }
        // Cut anywhere inside the pixel data, every format says so.
        std::fs::write(&cut, &bytes[..bytes.len() * 3 / 4]).unwrap();
        assert!(
            MipImage::load(&cut, ColorSpace::Auto).is_err(),
            "{}",
            file.display()
        );
    }
}
