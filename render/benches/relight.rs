//! The relighting engine at 1920 × 1080, 4 spp (issue 17's targets), on
//! Fig. 2 (examples/fig02.rig: primitives, fog, three lights) and the
//! peers' scene (bench/peers.rig: the shared 20k-triangle mesh, a key with
//! a 1024² shadow map, two fills), every core:
//!
//! - `recombine`: the key's intensity changed (target ≤ 20 ms);
//! - `one light`: the key's edge width changed, the key lit again over the
//!   kept shading points (≤ 100 ms);
//! - `key moved`: the key's position changed, its map rendered again and
//!   the key lit again (≤ 250 ms; Fig. 2's key has no map, so Fig. 11 —
//!   Fig. 2 with the key's 1024² map — is measured too);
//! - `camera coarse`: the camera moved, the time to the coarse frame
//!   (≤ 150 ms); the full frame follows, and is measured as `camera full`.
//!
//! Each iteration flips the edit between two values, so every update does
//! its real work. The engine's update only: turning the frame into pixels
//! for a page is the live server's, measured there.
//!
//! ```text
//! cargo bench -p lightrig-render --bench relight
//! ```
//!
//! The peers' mesh is the shared `../shared/peers/scene.obj` (with the
//! `mtllib` line `bench/compare.sh` adds); the peers group is skipped with
//! a note when it is not there.

use criterion::{criterion_group, criterion_main, Criterion};
use lightrig_render::{RelightOptions, Relighter};
use rig::Document;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn hd(mut doc: Document) -> Document {
    doc.render.width = 1920;
    doc.render.height = 1080;
    doc.render.spp = 4;
    doc
}

/// bench/peers.rig, its mesh prepared as `bench/compare.sh` does.
fn peers() -> Option<Document> {
    let root = root();
    let obj = root.join("bench/peers_scene.obj");
    if !obj.exists() {
        let shared = std::env::var_os("PEERS")
            .map_or_else(|| root.join("../shared/peers"), PathBuf::from)
            .join("scene.obj");
        let text = std::fs::read_to_string(&shared).ok()?;
        let tmp = obj.with_extension("obj.tmp");
        std::fs::write(&tmp, format!("mtllib peers.mtl\n{text}")).ok()?;
        std::fs::rename(&tmp, &obj).ok()?;
    }
    Some(hd(rig::load(&root.join("bench/peers.rig")).ok()?))
}

thread_local! {
    static FLIP: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn key(doc: &mut Document) -> &mut lightrig::LightDesc {
    doc.lights
        .iter_mut()
        .find(|l| l.name == "key")
        .expect("a key light")
}

/// Times `iters` updates, each applying `edit(doc, flip)` to the engine's
/// document with `flip` alternating; `coarse` times the coarse frame
/// instead of the whole update.
fn time_updates(
    engine: &mut Relighter,
    iters: u64,
    coarse: bool,
    edit: &dyn Fn(&mut Document, bool),
) -> Duration {
    let mut total = Duration::ZERO;
    for _ in 0..iters {
        let mut doc = engine.document().clone();
        // Flip from whatever the last update left, so that every update
        // changes something.
        let flip = FLIP.with(|f| {
            let v = !f.get();
            f.set(v);
            v
        });
        edit(&mut doc, flip);
        let start = Instant::now();
        let mut first = None;
        engine
            .update(doc, |_| first = Some(start.elapsed()))
            .expect("update");
        let full = start.elapsed();
        total += if coarse { first.unwrap_or(full) } else { full };
    }
    total
}

fn bench_scene(c: &mut Criterion, name: &str, doc: Document) {
    let mut engine = Relighter::new(doc, RelightOptions::default()).expect("first frame");
    let mut group = c.benchmark_group(format!("relight {name} 1920x1080 4spp"));
    group.sample_size(10);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(3));
    let base = engine.document().clone();
    let intensity = key(&mut base.clone()).params.intensity;
    group.bench_function("recombine (key intensity)", |b| {
        b.iter_custom(|n| {
            time_updates(&mut engine, n, false, &|d, flip| {
                key(d).params.intensity = if flip { intensity * 0.8 } else { intensity };
            })
        })
    });
    let edge = key(&mut base.clone())
        .params
        .shape
        .expect("a shaped key")
        .edges;
    group.bench_function("one light (key width_edge)", |b| {
        b.iter_custom(|n| {
            time_updates(&mut engine, n, false, &|d, flip| {
                let shape = key(d).params.shape.as_mut().expect("shape");
                shape.edges.left = if flip { edge.left * 0.5 } else { edge.left };
                shape.edges.right = if flip { edge.right * 0.5 } else { edge.right };
            })
        })
    });
    let placement = key(&mut base.clone()).params.placement.clone();
    group.bench_function("key moved (its map too)", |b| {
        b.iter_custom(|n| {
            time_updates(&mut engine, n, false, &|d, flip| {
                let mut p = placement.clone();
                if let (true, lightrig::Placement::LookAt { from, .. }) = (flip, &mut p) {
                    from.x -= 0.3;
                }
                key(d).params.placement = p;
            })
        })
    });
    let camera = base.camera.clone();
    let moved = |d: &mut Document, flip: bool| {
        d.camera = camera.clone();
        if flip {
            d.camera.from.x += 0.2;
        }
    };
    group.sample_size(10);
    group.bench_function("camera moved: coarse frame", |b| {
        b.iter_custom(|n| time_updates(&mut engine, n, true, &moved))
    });
    group.bench_function("camera moved: full frame", |b| {
        b.iter_custom(|n| time_updates(&mut engine, n, false, &moved))
    });
    group.finish();
}

fn relight(c: &mut Criterion) {
    let fig02 = hd(rig::load(&root().join("examples/fig02.rig")).expect("fig02"));
    bench_scene(c, "fig02", fig02);
    // Fig. 11: Fig. 2 with the key's 1024² shadow map.
    let fig11 = hd(rig::load(&root().join("examples/fig11.rig")).expect("fig11"));
    bench_scene(c, "fig11", fig11);
    match peers() {
        Some(doc) => bench_scene(c, "peers", doc),
        None => eprintln!("peers scene: ../shared/peers/scene.obj not found (set PEERS); skipped"),
    }
}

criterion_group!(benches, relight);
criterion_main!(benches);
