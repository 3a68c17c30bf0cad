//! Cost per light evaluation (section 3: a feature that is off costs
//! nothing): a plain cone, a light with every feature of the model on, the
//! light of issue 10's second target (shape, cutoff, two blockers, a cookie
//! and a shadow-map lookup), a light whose features are present but
//! disabled, and a fill light of the peer scene (shapeless, inverse-square
//! falloff).

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use glam::{Vec2, Vec3};
use lightrig::{
    BlockerDesc, BlockerParams, Channel, CutParams, ImageCache, Light, LightDesc, LightParams,
    NoOcclusion, PointLanes, Resources, ShapeParams, SideEdges, TextureKind, LANES,
};
use shadowmap::DepthMap;
use std::hint::black_box;
use std::sync::Arc;

fn points(n: usize) -> Vec<Vec3> {
    // Fixed-seed xorshift: the same points every run.
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| Vec3::new(next() * 6.0 - 3.0, next() * 0.2, next() * 6.0 - 3.0))
        .collect()
}

fn desc(params: LightParams, blockers: Vec<String>) -> LightDesc {
    let from = Vec3::new(1.0, 5.0, 1.0);
    LightDesc {
        blockers,
        ..common::key_light(from, Vec3::ZERO, Vec3::Y, params)
    }
}

fn cards() -> Vec<BlockerDesc> {
    (0..2)
        .map(|i| BlockerDesc {
            name: format!("card{i}"),
            params: BlockerParams {
                center: Vec3::new(0.5 - i as f32, 2.0, 0.0),
                normal: Vec3::Y,
                up: Vec3::Z,
                width: 0.3,
                height: 0.2,
                edges: SideEdges::symmetric(0.1, 0.1),
                roundness: 0.3,
                density: 0.8,
                ..BlockerParams::default()
            },
        })
        .collect()
}

/// Issue 10's second light: a shape, a cutoff, the two cards, a 64 × 64
/// cookie (a checkerboard of 8-texel squares, luminance) and a 256 × 256
/// shadow map read with one bilinear tap (an occluder over a quarter of
/// the window). The temporary directory holds the cookie's file.
fn issue10(blockers: &[BlockerDesc]) -> (Light, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("checker.png");
    image::GrayImage::from_fn(64, 64, |x, y| {
        image::Luma([if (x / 8 + y / 8) % 2 == 0 { 255 } else { 64 }])
    })
    .save(&file)
    .unwrap();
    let textures = [common::texture(
        "checker",
        TextureKind::Cookie {
            file,
            channel: Channel::Luminance,
            invert: false,
        },
    )];
    let shadows = [common::shadow("key", common::map(256), 1.0, Vec3::ZERO)];
    let mut d = desc(
        LightParams {
            shape: Some(ShapeParams {
                width: 0.6,
                height: 0.4,
                edges: SideEdges::symmetric(0.1, 0.1),
                ..ShapeParams::default()
            }),
            cut: CutParams {
                cutoff: Some(6.0),
                cutoff_edge: 1.0,
                ..CutParams::default()
            },
            ..LightParams::default()
        },
        vec!["card0".into(), "card1".into()],
    );
    d.textures = vec!["checker".into()];
    d.shadows = vec!["key".into()];
    let frame = lightrig::window_frame(&d).unwrap();
    let map = DepthMap::from_fn(frame, 256, 256, |x, y| {
        if x < 128 && y < 128 {
            3.0
        } else {
            f32::INFINITY
        }
    })
    .unwrap();
    let maps = [Some(Arc::new(map))];
    let cache = ImageCache::new();
    let light = Light::compile_with(
        &d,
        &Resources {
            blockers,
            textures: &textures,
            shadows: &shadows,
            maps: &maps,
            images: Some(&cache),
            shadow_origins: &[],
        },
    )
    .unwrap();
    (light, dir)
}

/// One iteration: every point through `light`. Out of line, so that a
/// profiler (`valgrind --tool=callgrind`) can count its instructions per
/// call and so per point.
#[inline(never)]
fn run(light: &Light, pts: &[Vec3]) -> f32 {
    let mut sum = 0.0f32;
    for p in pts {
        if let Some(i) = light.illuminate(black_box(*p)) {
            sum += i.color.x;
        }
    }
    sum
}

/// [`run`] through [`Light::illuminate_lanes`], 8 points per call, from
/// the same points laid out in lanes (as a renderer hands them over).
#[inline(never)]
fn run_lanes(light: &Light, pts: &[PointLanes]) -> f32 {
    let mut sum = 0.0f32;
    for p in pts {
        let lit = light.illuminate_lanes(black_box(p), &NoOcclusion);
        for i in 0..LANES {
            if lit.lit >> i & 1 == 1 {
                sum += lit.color[0][i];
            }
        }
    }
    sum
}

fn bench(c: &mut Criterion) {
    let pts = points(4096);
    let blockers = cards();
    let plain = Light::compile(&desc(LightParams::default(), vec![]), &[]).unwrap();
    let full = Light::compile(
        &desc(
            LightParams {
                shape: Some(ShapeParams {
                    width: 0.6,
                    height: 0.4,
                    edges: SideEdges {
                        left: 0.2,
                        right: 0.1,
                        top: 0.15,
                        bottom: 0.05,
                    },
                    roundness: 0.4,
                    shear: Vec2::new(0.1, -0.05),
                    lamp_width: 0.2,
                    lamp_height: 0.1,
                    ..ShapeParams::default()
                }),
                cut: CutParams {
                    cuton: Some(1.0),
                    cuton_edge: 0.5,
                    cutoff: Some(6.0),
                    cutoff_edge: 1.0,
                    ..CutParams::default()
                },
                falloff: 2.0,
                falloff_distance: 4.0,
                max_intensity: Some(3.0),
                beam_distribution: 2.0,
                ..LightParams::default()
            },
            vec!["card0".into(), "card1".into()],
        ),
        &blockers,
    )
    .unwrap();
    // The plain cone again, with features present but switched off in the
    // ways a file can say so: no cuton/cutoff, falloff 0, beam 0, no
    // blockers. It must compile to the same stages as `plain`.
    let off = Light::compile(
        &desc(
            LightParams {
                falloff: 0.0,
                beam_distribution: 0.0,
                max_intensity: Some(5.0),
                cut: CutParams::default(),
                ..LightParams::default()
            },
            vec![],
        ),
        &blockers,
    )
    .unwrap();
    assert_eq!(off.stage_count(), plain.stage_count());
    // A fill light of the peer scene (bench/peers.rig): shapeless, inverse
    // square falloff from 1 unit with M = 1000.
    let fill = Light::compile(
        &desc(
            LightParams {
                shape: None,
                intensity: 1.5915,
                falloff: 2.0,
                falloff_distance: 1.0,
                max_intensity: Some(1000.0),
                ..LightParams::default()
            },
            vec![],
        ),
        &[],
    )
    .unwrap();
    let (issue10, _dir) = issue10(&blockers);
    assert_eq!(issue10.stage_count(), 6);

    let lanes: Vec<PointLanes> = pts.chunks(LANES).map(PointLanes::from_points).collect();
    let mut g = c.benchmark_group("illuminate");
    g.throughput(criterion::Throughput::Elements(pts.len() as u64));
    for (name, light) in [
        ("plain_cone", &plain),
        ("every_feature", &full),
        ("issue10_features", &issue10),
        ("features_off", &off),
        ("peers_fill", &fill),
    ] {
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || (),
                |_| black_box(run(light, &pts)),
                BatchSize::SmallInput,
            )
        });
        g.bench_function(format!("{name}_lanes"), |b| {
            b.iter(|| black_box(run_lanes(light, &lanes)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
