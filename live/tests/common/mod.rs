//! Helpers of the live crate's tests: a small copy of `examples/fig02.rig`
//! in a temporary folder, a server on it, and WebSocket pages.

#![allow(dead_code)]

use futures_util::{SinkExt, StreamExt};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::Duration;
use tokio_tungstenite::tungstenite::Message;

/// Every wait of the tests is bounded by this.
pub const TIMEOUT: Duration = Duration::from_secs(60);

/// The comment the fixture's key light carries, checked after saving.
pub const COMMENT: &str = "# The key: a comment that must survive saving.";

/// The image size the tests render at (base.rig's 4:3).
pub const SIZE: (u32, u32) = (160, 120);

/// `examples/fig02.rig` and the `base.rig` it includes, copied into a
/// temporary folder, with one sample per pixel and a comment on the key.
pub fn fixture() -> (tempfile::TempDir, PathBuf) {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(examples.join("base.rig")).unwrap();
    std::fs::write(
        dir.path().join("base.rig"),
        base.replace("spp = 4", "spp = 1"),
    )
    .unwrap();
    let fig02 = std::fs::read_to_string(examples.join("fig02.rig")).unwrap();
    let fig02 = fig02.replace(
        "[[light]]\nname = \"key\"",
        &format!("{COMMENT}\n[[light]]\nname = \"key\""),
    );
    assert!(fig02.contains(COMMENT), "the fixture has its comment");
    let path = dir.path().join("fig02.rig");
    std::fs::write(&path, fig02).unwrap();
    (dir, path)
}

/// A server on `scene` at [`SIZE`], on 127.0.0.1 and a free port.
pub fn serve(scene: &Path) -> lightrig_live::Server {
    let mut options = lightrig_live::Options::new(scene);
    options.size = Some(SIZE);
    lightrig_live::start(&options).expect("the server starts")
}

type Socket =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// One page's connection.
pub struct Page {
    pub socket: Socket,
}

/// A decoded image message.
pub struct Image {
    pub meta: Value,
    pub rgba: Vec<u8>,
}

pub enum Reply {
    Text(Value),
    Image(Image),
}

impl Page {
    pub async fn open(server: &lightrig_live::Server) -> Page {
        let url = format!("ws://{}/ws", server.local_addr());
        let (socket, _) = tokio::time::timeout(TIMEOUT, tokio_tungstenite::connect_async(url))
            .await
            .expect("connects in time")
            .expect("connects");
        Page { socket }
    }

    pub async fn send(&mut self, text: &str) {
        self.socket.send(Message::Text(text.into())).await.unwrap();
    }

    pub async fn send_json(&mut self, v: &Value) {
        self.send(&v.to_string()).await;
    }

    /// The next message, text or image.
    pub async fn next(&mut self) -> Reply {
        loop {
            let m = tokio::time::timeout(TIMEOUT, self.socket.next())
                .await
                .expect("a message in time")
                .expect("the connection stays open")
                .expect("a message");
            match m {
                Message::Text(t) => return Reply::Text(serde_json::from_str(&t).unwrap()),
                Message::Binary(b) => return Reply::Image(decode(&b)),
                _ => continue,
            }
        }
    }

    /// The next text message of this `type` (others are skipped).
    pub async fn text(&mut self, kind: &str) -> Value {
        loop {
            if let Reply::Text(v) = self.next().await {
                if v["type"] == kind {
                    return v;
                }
            }
        }
    }

    /// The next image that follows an update (not a coarse one, not one
    /// for a change of view).
    pub async fn updated_image(&mut self) -> Image {
        loop {
            if let Reply::Image(i) = self.next().await {
                if i.meta["updated"] == true {
                    return i;
                }
            }
        }
    }

    /// The next full image (not coarse).
    pub async fn image(&mut self) -> Image {
        loop {
            if let Reply::Image(i) = self.next().await {
                if i.meta["coarse"] == false {
                    return i;
                }
            }
        }
    }

    /// Reads until an `error` message or an updated image, whichever
    /// comes first.
    pub async fn error_or_update(&mut self) -> Result<Image, Value> {
        loop {
            match self.next().await {
                Reply::Text(v) if v["type"] == "error" => return Err(v),
                Reply::Image(i) if i.meta["updated"] == true => return Ok(i),
                _ => {}
            }
        }
    }
}

pub fn decode(b: &[u8]) -> Image {
    assert_eq!(&b[..4], b"LRF1");
    let n = u32::from_le_bytes(b[4..8].try_into().unwrap()) as usize;
    let meta: Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
    let rgba = b[8 + n..].to_vec();
    let (w, h) = (
        meta["width"].as_u64().unwrap(),
        meta["height"].as_u64().unwrap(),
    );
    assert_eq!(rgba.len() as u64, w * h * 4);
    Image { meta, rgba }
}

/// The edit message of one key of the light `light`.
pub fn edit(light: &str, key: &str, value: &str) -> Value {
    serde_json::json!({
        "type": "edit",
        "edits": [{"table": "light", "name": light, "key": key, "value": value}],
    })
}

/// The expected image: the document rendered by the library, encoded
/// as the page shows it (8-bit sRGB RGBA).
pub fn expected_rgba(doc: &rig::Document) -> Vec<u8> {
    let mut doc = doc.clone();
    doc.render.width = SIZE.0;
    doc.render.height = SIZE.1;
    let scene = render::Scene::from_document(&doc).unwrap();
    let frame = render::render(&scene, &render::RenderOptions::default()).unwrap();
    frame
        .beauty
        .iter()
        .flat_map(|p| {
            [
                render::output::to_srgb8(p[0]),
                render::output::to_srgb8(p[1]),
                render::output::to_srgb8(p[2]),
                255,
            ]
        })
        .collect()
}
