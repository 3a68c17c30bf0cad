//! `lightrig live`: a `.rig` scene relit in the browser as its keys are
//! edited, the way a lighting artist works (Barzel 1997, section 1: "the
//! lighting designer ... adjusts the lights interactively").
//!
//! [`start`] opens the scene, renders its first frame with the relighting
//! engine ([`render::Relighter`]) and serves one page on 127.0.0.1 (any
//! other address only when asked). The page has a panel per light whose
//! controls follow the paper's groups — selection, shape, cuton/cutoff,
//! dropoff, direction, properties, shadows, textures, blockers — built
//! from the document crate's table of keys ([`doc::table_keys`], served
//! at `/api/keys`: one list, never a second one in the page), so every
//! key of `docs/rig-format.md` for lights, blockers, shadows and textures
//! has its slider or field with its range and default. Edits travel as
//! the document's own keys and TOML values, validated by the same reader
//! as the file (an edit the file would reject is rejected with the same
//! message, naming file, line and key); the image comes back after each
//! one with the time it took. A click on the image is the light meter
//! there ([`meter`], what `lightrig probe` reports); a light's outline
//! ([`outline`]) can be drawn over the image; a light can be muted,
//! soloed, or viewed alone ([`view`]). "Save" writes the edits back into
//! the `.rig` file with its comments, order and layout kept; undo and redo
//! step through the edits; the files are watched, so saving in an editor
//! updates the page.
//!
//! # Design
//! One render thread owns the edit session and the engine; every page's
//! messages ([`protocol`]) go into one ordered channel, so edits from two
//! tabs apply in the order they arrived, and the results go to every
//! page. Queued edits of one key (a slider drag) are coalesced, so the
//! engine never falls behind the mouse. Images travel as binary WebSocket
//! messages of raw 8-bit sRGB RGBA that the page puts into a canvas: on
//! the loopback this is faster than encoding PNG or JPEG. Measured at
//! 1920×1080 on 2 cores (release build, `benches/transport.rs` and
//! `examples/roundtrip.rs`): composing the 8.3 MB image takes 5.1 ms, a
//! fast PNG encoding of it 10.7 ms more and a JPEG (quality 90) 48 ms
//! more; from a change of view to the whole image received by a client on
//! the loopback takes 9.8 ms (median), and to the image on headless
//! chromium's canvas 31 ms. The HTTP side is axum over tokio; the page is
//! plain HTML, CSS and JavaScript built into the binary.
//!
//! # Example
//! ```
//! use std::io::{Read, Write};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let dir = tempfile::tempdir()?;
//! let scene = dir.path().join("shot.rig");
//! std::fs::write(&scene, r#"
//! [render]
//! width = 32
//! height = 18
//! spp = 1
//! [[light]]
//! name = "key"
//! from = [0, 4, 0]
//! [[object]]
//! name = "floor"
//! primitive = "plane"
//! size = 10
//! "#)?;
//! let server = lightrig_live::start(&lightrig_live::Options::new(&scene))?;
//! assert!(server.url().starts_with("http://127.0.0.1:"));
//!
//! // The page is served; nothing else is.
//! let get = |path: &str| -> std::io::Result<String> {
//!     let mut s = std::net::TcpStream::connect(server.local_addr())?;
//!     write!(s, "GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")?;
//!     let mut reply = String::new();
//!     s.read_to_string(&mut reply)?;
//!     Ok(reply)
//! };
//! assert!(get("/")?.starts_with("HTTP/1.1 200"));
//! assert!(get("/../Cargo.toml")?.starts_with("HTTP/1.1 404"));
//! server.stop();
//! # Ok(())
//! # }
//! ```

#![deny(missing_docs)]

pub mod doc;
mod engine;
mod error;
pub mod meter;
pub mod outline;
pub mod protocol;
mod server;
mod start;
pub mod view;

pub use error::StartError;
pub use start::{keys_json, start, Options, Server};
