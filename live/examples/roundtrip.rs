//! How long an image takes to reach a page over the loopback: the time
//! from a `view` message (a new exposure: the frame composed again, no
//! render) to the whole binary image received, and from an `edit` (the
//! engine's update, then the image), at a size.
//!
//! ```text
//! cargo run --release -p lightrig-live --example roundtrip -- examples/fig02.rig 1920 1080
//! ```

use futures_util::{SinkExt, StreamExt};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use tokio_tungstenite::tungstenite::Message;

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scene = PathBuf::from(args.first().expect("usage: roundtrip SCENE.rig [W H]"));
    let w: u32 = args.get(1).map_or(1920, |s| s.parse().unwrap());
    let h: u32 = args.get(2).map_or(1080, |s| s.parse().unwrap());
    let mut options = lightrig_live::Options::new(&scene);
    options.size = Some((w, h));
    let server = lightrig_live::start(&options).expect("the server starts");
    let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{}/ws", server.local_addr()))
        .await
        .unwrap();
    // Waits for the next image; returns its size and its metadata.
    async fn image(
        ws: &mut tokio_tungstenite::WebSocketStream<
            tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>,
        >,
    ) -> (usize, serde_json::Value) {
        loop {
            let m = tokio::time::timeout(Duration::from_secs(600), ws.next())
                .await
                .unwrap()
                .unwrap()
                .unwrap();
            if let Message::Binary(b) = m {
                let n = u32::from_le_bytes(b[4..8].try_into().unwrap()) as usize;
                let meta: serde_json::Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
                if meta["coarse"] == false {
                    return (b.len(), meta);
                }
            }
        }
    }
    image(&mut ws).await;
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[0], v[v.len() / 2])
    };
    let mut view = Vec::new();
    let mut compose = Vec::new();
    let mut bytes = 0;
    for i in 0..20 {
        let start = Instant::now();
        let msg = format!(
            r#"{{"type":"view","exposure":{}}}"#,
            if i % 2 == 0 { 0.5 } else { 0.0 }
        );
        ws.send(Message::Text(msg.into())).await.unwrap();
        let (n, meta) = image(&mut ws).await;
        view.push(start.elapsed().as_secs_f64() * 1e3);
        compose.push(meta["compose_ms"].as_f64().unwrap());
        bytes = n;
    }
    let (vmin, vmed) = median(view);
    let (cmin, cmed) = median(compose);
    println!("{w}x{h}: image message {:.1} MB", bytes as f64 / 1e6);
    println!("view change -> image received: min {vmin:.1} ms, median {vmed:.1} ms (composing it: min {cmin:.1}, median {cmed:.1} ms)");
    let mut edit = Vec::new();
    let mut engine = Vec::new();
    for i in 0..5 {
        let start = Instant::now();
        let msg = format!(
            r#"{{"type":"edit","edits":[{{"table":"light","name":"key","key":"intensity","value":"{}"}}]}}"#,
            10 + i
        );
        ws.send(Message::Text(msg.into())).await.unwrap();
        loop {
            let (_, meta) = image(&mut ws).await;
            if meta["updated"] == true {
                engine.push(meta["time_ms"].as_f64().unwrap());
                break;
            }
        }
        edit.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let (emin, emed) = median(edit);
    let (gmin, gmed) = median(engine);
    println!("edit -> image received: min {emin:.1} ms, median {emed:.1} ms (the engine's update: min {gmin:.1}, median {gmed:.1} ms)");
    server.stop();
}
