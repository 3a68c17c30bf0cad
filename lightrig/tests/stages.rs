//! Texture and shadow stages of the light (sections 2.3 and 2.4): cookies,
//! slides and noise projected through the light's frame or a cheated one,
//! shadow maps, ray-traced shadows through an `Occluder`.

mod common;

use glam::{Vec2, Vec3};
use lightrig::{
    Channel, FrameDesc, Light, LightDesc, LightParams, NoiseMode, Occluder, Placement, Projection,
    Resources, ShadowDesc, ShadowMethod, ShadowTarget, ShapeParams, SideEdges, TextureDesc,
    TextureKind,
};
use projector::ImageCache;
use shadowmap::DepthMap;
use std::cell::Cell;
use std::path::PathBuf;
use std::sync::Arc;

/// Light at the origin looking down +Z, up +Y: light space = world space;
/// a square window of half-size 0.5 (no edges, d = 0).
fn key(textures: &[&str], shadows: &[&str]) -> LightDesc {
    LightDesc {
        name: "key".into(),
        params: LightParams {
            placement: Placement::LookAt {
                from: Vec3::ZERO,
                to: Vec3::Z,
                up: Vec3::Y,
            },
            shape: Some(ShapeParams {
                width: 0.5,
                height: 0.5,
                edges: SideEdges::default(),
                roundness: 0.0,
                ..ShapeParams::default()
            }),
            ..LightParams::default()
        },
        textures: textures.iter().map(|s| s.to_string()).collect(),
        shadows: shadows.iter().map(|s| s.to_string()).collect(),
        ..LightDesc::default()
    }
}

/// A 4×4 image: left half (s < 0.5, the light's left = +x) black, right
/// half white; written as an 8-bit PNG.
fn half_png(dir: &std::path::Path, rgb_right: [u8; 3]) -> PathBuf {
    let mut img = image::RgbImage::new(4, 4);
    for (x, _, px) in img.enumerate_pixels_mut() {
        *px = if x < 2 {
            image::Rgb([0, 0, 0])
        } else {
            image::Rgb(rgb_right)
        };
    }
    let p = dir.join(format!(
        "half_{}_{}_{}.png",
        rgb_right[0], rgb_right[1], rgb_right[2]
    ));
    img.save(&p).unwrap();
    p
}

fn compile(
    desc: &LightDesc,
    textures: &[TextureDesc],
    shadows: &[ShadowDesc],
    maps: &[Option<Arc<DepthMap>>],
    cache: &ImageCache,
) -> Light {
    Light::compile_with(
        desc,
        &Resources {
            blockers: &[],
            textures,
            shadows,
            maps,
            images: Some(cache),
            shadow_origins: &[],
        },
    )
    .unwrap()
}

fn red(l: &Light, p: Vec3) -> f32 {
    l.illuminate(p).map_or(0.0, |i| i.color.x)
}

#[test]
fn cookie_pattern_lands_where_the_frame_says() {
    let dir = tempfile::tempdir().unwrap();
    let file = half_png(dir.path(), [255, 255, 255]);
    let cache = ImageCache::new();
    let cookie = common::texture(
        "half",
        TextureKind::Cookie {
            file,
            channel: Channel::Luminance,
            invert: false,
        },
    );
    let l = compile(
        &key(&["half"], &[]),
        std::slice::from_ref(&cookie),
        &[],
        &[],
        &cache,
    );
    // s runs toward the light's right (−x): +x (left) is s < 0.5, black.
    // (Texel centres at s = 1/8, 3/8, 5/8, 7/8: probe between same-valued
    // texels, x = ±0.2 → s = 0.3 and 0.7.)
    assert_eq!(red(&l, Vec3::new(0.2, 0.0, 1.0)), 0.0);
    assert!((red(&l, Vec3::new(-0.2, 0.0, 1.0)) - 1.0).abs() < 1e-4);
    // The edge is at x = 0: halfway.
    assert!((red(&l, Vec3::new(0.0, 0.0, 1.0)) - 0.5).abs() < 1e-3);
    let f = l.probe(Vec3::new(0.2, 0.0, 1.0)).factors;
    assert_eq!(f.cookies, 0.0);
    // Inverted, the pattern swaps.
    let inv = common::texture(
        "half",
        TextureKind::Cookie {
            file: match &cookie.kind {
                TextureKind::Cookie { file, .. } => file.clone(),
                _ => unreachable!(),
            },
            channel: Channel::R,
            invert: true,
        },
    );
    let l = compile(&key(&["half"], &[]), &[inv], &[], &[], &cache);
    assert!((red(&l, Vec3::new(0.2, 0.0, 1.0)) - 1.0).abs() < 1e-4);
    assert_eq!(red(&l, Vec3::new(-0.2, 0.0, 1.0)), 0.0);
    // A cheated frame moves it: the same cookie projected from a frame
    // shifted 1 unit toward −x puts the edge at x = −1.
    let cheated = TextureDesc {
        frame: Some(FrameDesc {
            placement: Placement::LookAt {
                from: Vec3::new(-1.0, 0.0, 0.0),
                to: Vec3::new(-1.0, 0.0, 1.0),
                up: Vec3::Y,
            },
            projection: Projection::Parallel,
            half_size: Some(Vec2::splat(2.0)),
            shear: Vec2::ZERO,
        }),
        ..cookie
    };
    let l = compile(&key(&["half"], &[]), &[cheated], &[], &[], &cache);
    // x = −0.2 was white; in the moved frame it is s = 0.3: black.
    assert_eq!(
        red(&l, Vec3::new(-0.2, 0.0, 1.0)),
        0.0,
        "now left of the moved edge"
    );
    // Frame x = −1 (world x = −2, at z = 5 inside the light): s = 0.75.
    assert!((red(&l, Vec3::new(-2.0, 0.0, 5.0)) - 1.0).abs() < 1e-4);
    assert_eq!(cache.len(), 1, "the image is loaded once and shared");
}

#[test]
fn slide_filters_color_and_intensity_mixes_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = half_png(dir.path(), [255, 0, 0]);
    let cache = ImageCache::new();
    let slide = TextureDesc {
        intensity: 0.5,
        ..common::texture("slide", TextureKind::Slide { file })
    };
    let l = compile(&key(&["slide"], &[]), &[slide], &[], &[], &cache);
    let c = l.illuminate(Vec3::new(-0.2, 0.0, 1.0)).unwrap().color;
    assert!((c - Vec3::new(1.0, 0.5, 0.5)).length() < 1e-3, "{c}");
    let f = l.probe(Vec3::new(0.2, 0.0, 1.0)).factors;
    assert!(
        (f.slides - Vec3::splat(0.5)).length() < 1e-3,
        "{:?}",
        f.slides
    );
}

#[test]
fn noise_dirties_the_light_and_zero_amplitude_is_clean() {
    let cache = ImageCache::new();
    let noise = |amplitude| {
        common::texture(
            "dirt",
            TextureKind::Noise {
                amplitude,
                frequency: 4.0,
                offset: Vec2::ZERO,
                octaves: 3,
                seed: 7,
                mode: NoiseMode::Intensity,
            },
        )
    };
    let l = compile(&key(&["dirt"], &[]), &[noise(0.8)], &[], &[], &cache);
    let vals: Vec<f32> = (0..50)
        .map(|i| red(&l, Vec3::new(-0.45 + i as f32 * 0.018, 0.1, 1.0)))
        .collect();
    let (lo, hi) = vals
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(hi - lo > 0.1, "noise varies: {lo}..{hi}");
    let l = compile(&key(&["dirt"], &[]), &[noise(0.0)], &[], &[], &cache);
    assert_eq!(red(&l, Vec3::new(0.1, 0.1, 1.0)), 1.0);
}

#[test]
fn missing_texture_file_names_it() {
    let cache = ImageCache::new();
    let t = common::texture(
        "gone",
        TextureKind::Slide {
            file: PathBuf::from("/nonexistent/leaves.png"),
        },
    );
    let err = Light::compile_with(
        &key(&["gone"], &[]),
        &Resources {
            blockers: &[],
            textures: &[t],
            shadows: &[],
            maps: &[],
            images: Some(&cache),
            shadow_origins: &[],
        },
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("leaves.png") && err.contains("gone"), "{err}");
}

/// A 64 × 64 map from `light`'s window: an occluder at depth 1 over the
/// light's left half (+x, s < 0.5, texel columns below 32).
fn half_map(light: &LightDesc) -> Vec<Option<Arc<DepthMap>>> {
    let frame = lightrig::window_frame(light).unwrap();
    let map = DepthMap::from_fn(
        frame,
        64,
        64,
        |x, _| if x < 32 { 1.0 } else { f32::INFINITY },
    )
    .unwrap();
    vec![Some(Arc::new(map))]
}

#[test]
fn shadow_map_translucent_and_colored() {
    let light = key(&[], &["s"]);
    let maps = half_map(&light);
    let cache = ImageCache::new();
    let sd = common::shadow("s", common::map(64), 1.0, Vec3::ZERO);
    let l = compile(&light, &[], &[sd], &maps, &cache);
    assert!(
        l.illuminate(Vec3::new(0.4, 0.0, 2.0)).is_none(),
        "behind the occluder"
    );
    assert_eq!(red(&l, Vec3::new(0.2, 0.0, 0.5)), 1.0, "in front of it");
    assert_eq!(red(&l, Vec3::new(-0.4, 0.0, 2.0)), 1.0, "beside it");
    let sd = common::shadow("s", common::map(64), 0.5, Vec3::new(0.0, 0.0, 1.0));
    let l = compile(&light, &[], &[sd], &maps, &cache);
    let c = l.illuminate(Vec3::new(0.4, 0.0, 2.0)).unwrap().color;
    assert!((c - Vec3::new(0.5, 0.5, 1.0)).length() < 1e-5, "{c}");
    assert!(
        (l.probe(Vec3::new(0.4, 0.0, 2.0)).factors.shadow - Vec3::new(0.5, 0.5, 1.0)).length()
            < 1e-5
    );
    // A map shadow without a map is an error, not a silent pass.
    let sd = common::shadow("s", common::map(64), 1.0, Vec3::ZERO);
    assert!(Light::compile_with(
        &light,
        &Resources {
            blockers: &[],
            textures: &[],
            shadows: &[sd],
            maps: &[],
            images: None,
            shadow_origins: &[],
        }
    )
    .is_err());
}

struct HalfSpace {
    calls: Cell<usize>,
    last: Cell<Option<ShadowTarget>>,
}

impl Occluder for HalfSpace {
    fn visibility(&self, shadow: usize, p: Vec3, target: ShadowTarget) -> f32 {
        assert_eq!(shadow, 1, "the index of the shadow in the document");
        self.calls.set(self.calls.get() + 1);
        self.last.set(Some(target));
        if p.x > 0.0 {
            0.0
        } else {
            1.0
        }
    }
}

#[test]
fn raytraced_shadows_ask_the_occluder_toward_the_right_origin() {
    let light = key(&[], &["ray"]);
    let rt = ShadowMethod::Raytraced {
        soft_radius: 0.0,
        samples: 1,
        bias: 1e-3,
    };
    let shadows = vec![
        common::shadow("other", common::map(64), 1.0, Vec3::ZERO),
        common::shadow("ray", rt.clone(), 1.0, Vec3::ZERO),
    ];
    let cache = ImageCache::new();
    let l = compile(&light, &[], &shadows, &[], &cache);
    let occ = HalfSpace {
        calls: Cell::new(0),
        last: Cell::new(None),
    };
    assert!(l.illuminate_with(Vec3::new(0.2, 0.0, 1.0), &occ).is_none());
    assert_eq!(occ.last.get(), Some(ShadowTarget::Point(Vec3::ZERO)));
    assert_eq!(red(&l, Vec3::new(-0.2, 0.0, 1.0)), 1.0);
    // Outside the light the occluder is never asked (early exit).
    let before = occ.calls.get();
    assert!(l.illuminate_with(Vec3::new(5.0, 0.0, 1.0), &occ).is_none());
    assert_eq!(occ.calls.get(), before);
    // A cheated camera: rays go toward its origin instead.
    let mut cheated = shadows.clone();
    cheated[1].camera = Some(FrameDesc {
        placement: Placement::LookAt {
            from: Vec3::new(3.0, 1.0, 0.0),
            to: Vec3::Z,
            up: Vec3::Y,
        },
        projection: Projection::Perspective,
        half_size: None,
        shear: Vec2::ZERO,
    });
    let l = compile(&light, &[], &cheated, &[], &cache);
    let _ = l.illuminate_with(Vec3::new(-0.2, 0.0, 1.0), &occ);
    assert_eq!(
        occ.last.get(),
        Some(ShadowTarget::Point(Vec3::new(3.0, 1.0, 0.0)))
    );
}

#[test]
fn fog_reads_shadow_maps_with_one_tap() {
    let light = key(&[], &["s"]);
    let maps = half_map(&light);
    let cache = ImageCache::new();
    let blurred = ShadowMethod::Map {
        resolution: 64,
        blur: 0.2,
        samples: 64,
        bias: 0.01,
        slope_bias: 0.0,
        file: None,
        save: None,
    };
    let l = compile(
        &light,
        &[],
        &[common::shadow("s", blurred, 1.0, Vec3::ZERO)],
        &maps,
        &cache,
    );
    let occ = lightrig::NoOcclusion;
    // Light space is world space and nothing but the shadow dims the light
    // (a full-intensity white window, black shadow of density 1), so what
    // arrives is the map's visibility. At (x, 0, z) the continuous texel
    // column is u = (0.5 − 0.5 · (x / z) / 0.5) · 64 − 0.5; columns below
    // 32 hold the occluder at depth 1, which shadows z = 2. One bilinear
    // tap between columns 31 and 32 sees u − 31 of the light; the
    // surface's 64 taps over a footprint 0.2 · 64 = 12.8 columns wide
    // average that ramp, clamp(t − 31, 0, 1) for t across [u − 6.4, u +
    // 6.4], to (u + 6.4 − 32 + 0.5) / 12.8 (within the 1/64 of the taps'
    // stratification).
    for x in [-0.01f32, 0.0, 0.005, 0.012] {
        let p = Vec3::new(x, 0.0, 2.0);
        let u = (0.5 - 0.5 * (x / 2.0) / 0.5) * 64.0 - 0.5;
        let fog = l.illuminate_fog(p, &occ).map_or(0.0, |i| i.color.x);
        let surface = l.illuminate_with(p, &occ).map_or(0.0, |i| i.color.x);
        assert!(
            (fog - (u - 31.0)).abs() < 1e-4,
            "fog {fog} at x = {x}, u = {u}"
        );
        let blended = (u + 6.4 - 32.0 + 0.5) / 12.8;
        assert!(
            (surface - blended).abs() < 1.0 / 64.0 + 1e-4,
            "surface {surface}, want {blended} at x = {x}"
        );
    }
    // Far from the edge both agree.
    for p in [
        Vec3::new(0.4, 0.0, 2.0),
        Vec3::new(-0.4, 0.0, 2.0),
        Vec3::new(0.4, 0.0, 0.5),
    ] {
        let a = l.illuminate_with(p, &occ).map(|i| i.color);
        let b = l.illuminate_fog(p, &occ).map(|i| i.color);
        assert_eq!(a, b, "at {p}");
    }
}
