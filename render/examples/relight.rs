//! Times the relighting engine on one scene and one kind of edit, for
//! profiling (`valgrind --tool=callgrind`) and quick checks; the numbers
//! quoted in docs/performance.md come from `cargo bench --bench relight`.
//!
//! ```text
//! cargo run --release -p lightrig-render --example relight -- SCENE.rig KIND [WIDTH HEIGHT SPP [N]]
//! ```
//!
//! KIND: `intensity`, `color`, `edge` (the key's edge width), `move` (the
//! key's position), `camera`. Prints the median of N updates (default 5).

use lightrig_render::{RelightOptions, Relighter};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: relight SCENE.rig intensity|color|edge|move|camera [WIDTH HEIGHT SPP [N]]";
    let (Some(path), Some(kind)) = (args.first(), args.get(1)) else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let num = |i: usize, d: u32| args.get(i).map_or(d, |s| s.parse().expect(usage));
    let mut doc = rig::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}"));
    doc.render.width = num(2, 1920);
    doc.render.height = num(3, 1080);
    doc.render.spp = num(4, 4);
    let n = num(5, 5);
    let start = Instant::now();
    let mut engine = Relighter::new(doc, RelightOptions::default()).expect("first frame");
    eprintln!("first frame: {:.3} s", start.elapsed().as_secs_f64());
    let mut times = Vec::new();
    for i in 0..n {
        let mut doc = engine.document().clone();
        let f = if i % 2 == 0 { 0.8 } else { 1.25 };
        let key = doc
            .lights
            .iter_mut()
            .find(|l| l.name == "key")
            .expect("a light named key");
        match kind.as_str() {
            "intensity" => key.params.intensity *= f,
            "color" => key.params.color.y *= f,
            "edge" => {
                let s = key.params.shape.as_mut().expect("a shaped key");
                s.edges.left *= f;
                s.edges.right *= f;
            }
            "move" => match &mut key.params.placement {
                lightrig::Placement::LookAt { from, .. } => from.x *= f,
                _ => panic!("the key is not placed by from/to"),
            },
            "camera" => doc.camera.from.x += if i % 2 == 0 { 0.2 } else { -0.2 },
            _ => panic!("{usage}"),
        }
        let t = Instant::now();
        let update = engine.update(doc, |_| {}).expect("update");
        times.push(t.elapsed().as_secs_f64());
        eprintln!(
            "{:?}: {:.1} ms (coarse {:?}; shadow pass {:.1} ms)",
            update.change,
            times.last().unwrap() * 1e3,
            update.coarse_time,
            engine.scene().stats().shadow_pass.as_secs_f64() * 1e3
        );
    }
    times.sort_by(f64::total_cmp);
    println!("median {:.1} ms", times[times.len() / 2] * 1e3);
}
