//! The render thread: the one owner of the edit session and the
//! relighting engine. Every page's messages arrive on one channel and are
//! applied in the order they arrived (so two tabs' edits apply in order);
//! results go to every page.
//!
//! Queued edits are coalesced before they are applied: of consecutive
//! edits from one page to the same key (or of one slider drag, its
//! `group`), only the last is applied, so a drag never leaves the engine
//! behind.

use crate::doc::{table_keys, EditSession, SaveError};
use crate::protocol::{toml_to_json, ClientMessage, Invalid};
use crate::view::{compose, View};
use crate::{meter, outline};
use axum::body::Bytes;
use render::{Change, Frame, RelightOptions, Relighter, RenderError};
use rig::Document;
use serde_json::{json, Map, Value};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant, SystemTime};
use tokio::sync::{mpsc, watch};

/// How often the files are checked for changes.
pub(crate) const POLL: Duration = Duration::from_millis(250);

/// The table kinds the panels show.
pub(crate) const PANEL_TABLES: [&str; 4] = ["light", "blocker", "shadow", "texture"];

/// Where a page's messages go.
pub(crate) struct Sink {
    /// JSON text messages (bounded: a page that does not read loses
    /// messages, not the server's memory).
    pub text: mpsc::Sender<String>,
    /// The latest image for the page (a page that is slow skips images).
    pub frame: watch::Sender<Option<Bytes>>,
}

/// What the connections ask of the render thread.
pub(crate) enum Command {
    /// A page connected.
    Connect { client: u64, sink: Sink },
    /// A page went away.
    Disconnect { client: u64 },
    /// A validated message from a page.
    Message { client: u64, message: ClientMessage },
    /// Stop the thread.
    Shutdown,
}

struct Client {
    sink: Sink,
    view: View,
    outline: Option<String>,
    probe: Option<(u32, u32)>,
}

/// The error message the page shows.
pub(crate) fn rig_error(e: &rig::Error, source: &str) -> Value {
    json!({
        "type": "error",
        "source": source,
        "kind": e.kind().describe(),
        "file": e.file().map(|p| p.display().to_string()),
        "line": e.line(),
        "column": e.column(),
        "key": e.key(),
        "message": e.message(),
        "help": e.help(),
    })
}

fn plain_error(source: &str, file: Option<&Path>, message: String) -> Value {
    json!({
        "type": "error",
        "source": source,
        "file": file.map(|p| p.display().to_string()),
        "line": Value::Null,
        "column": Value::Null,
        "key": Value::Null,
        "message": message,
    })
}

fn render_error(e: &RenderError, file: &Path) -> Value {
    plain_error("render", Some(file), e.to_string())
}

fn save_error(e: &SaveError) -> Value {
    rig_error(e, "save")
}

type Stamp = Option<(SystemTime, u64)>;

fn stamp(path: &Path) -> Stamp {
    let m = std::fs::metadata(path).ok()?;
    Some((m.modified().ok()?, m.len()))
}

/// What one update did, for the page's status line.
#[derive(Clone, Debug, Default)]
struct Timing {
    change: String,
    time: Duration,
    coarse: Option<Duration>,
}

fn describe(change: &Change) -> String {
    match change {
        Change::Nothing => "nothing".into(),
        Change::Recombine => "recombined".into(),
        Change::Lights { lights, maps } if maps.is_empty() => {
            format!("relit {}", lights.join(", "))
        }
        Change::Lights { lights, maps } => {
            format!("relit {} ({} shadow map(s))", lights.join(", "), maps.len())
        }
        Change::Rerender => "rendered".into(),
    }
}

/// The engine and the session, owned by the render thread.
pub(crate) struct Engine {
    session: EditSession,
    relighter: Relighter,
    root: PathBuf,
    size: Option<(u32, u32)>,
    clients: BTreeMap<u64, Client>,
    seq: u64,
    timing: Timing,
    /// The (page, group) of the last edit applied, while nothing else has
    /// changed the document since.
    group: Option<(u64, String)>,
    /// The session's document does not render: the error, shown until a
    /// document renders again. Saving is refused meanwhile.
    failing: Option<Value>,
    watched: Vec<(PathBuf, Stamp)>,
    last_poll: Instant,
    /// Outlines of the current frame, by light.
    outlines: HashMap<String, Option<Vec<u8>>>,
}

/// A change of the session's document, or of what pages see.
#[derive(Default)]
struct Effects {
    document: bool,
    frames: Vec<u64>,
    meters: Vec<u64>,
}

impl Engine {
    /// Opens the scene and renders its first frame.
    pub(crate) fn new(
        root: &Path,
        size: Option<(u32, u32)>,
        options: RelightOptions,
    ) -> Result<Self, crate::error::StartError> {
        let session = EditSession::open(root).map_err(crate::error::StartError::Document)?;
        let doc = sized(session.document(), size);
        let start = Instant::now();
        let relighter = Relighter::new(doc, options).map_err(crate::error::StartError::Render)?;
        let timing = Timing {
            change: "rendered".into(),
            time: start.elapsed(),
            coarse: None,
        };
        let watched = session.files().into_iter().map(|p| {
            let s = stamp(&p);
            (p, s)
        });
        Ok(Self {
            watched: watched.collect(),
            session,
            relighter,
            root: root.to_path_buf(),
            size,
            clients: BTreeMap::new(),
            seq: 0,
            timing,
            group: None,
            failing: None,
            last_poll: Instant::now(),
            outlines: HashMap::new(),
        })
    }

    /// The image size the engine renders.
    pub(crate) fn frame_size(&self) -> (u32, u32) {
        let f = self.relighter.frame();
        (f.width, f.height)
    }

    /// Runs until [`Command::Shutdown`] or until every sender is gone.
    pub(crate) fn run(mut self, rx: &Receiver<Command>) {
        loop {
            let wait = POLL.saturating_sub(self.last_poll.elapsed());
            let mut batch = match rx.recv_timeout(wait) {
                Ok(c) => vec![c],
                Err(RecvTimeoutError::Timeout) => Vec::new(),
                Err(RecvTimeoutError::Disconnected) => return,
            };
            while let Ok(c) = rx.try_recv() {
                batch.push(c);
            }
            if batch.iter().any(|c| matches!(c, Command::Shutdown)) {
                return;
            }
            // A bug here must not take the server down: the pages hear of
            // it and the thread goes on with the next messages.
            let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                let mut fx = Effects::default();
                for command in coalesce(batch) {
                    self.command(command, &mut fx);
                }
                if self.last_poll.elapsed() >= POLL {
                    self.last_poll = Instant::now();
                    self.poll(&mut fx);
                }
                self.finish(fx);
            }));
            if let Err(panic) = run {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                let e = plain_error(
                    "internal",
                    None,
                    format!("internal error (please report it): {what}"),
                );
                self.broadcast(&e);
            }
        }
    }

    fn send(&self, client: u64, message: &Value) {
        if let Some(c) = self.clients.get(&client) {
            let _ = c.sink.text.try_send(message.to_string());
        }
    }

    fn broadcast(&self, message: &Value) {
        let text = message.to_string();
        for c in self.clients.values() {
            let _ = c.sink.text.try_send(text.clone());
        }
    }

    fn command(&mut self, command: Command, fx: &mut Effects) {
        match command {
            Command::Connect { client, sink } => {
                let (width, height) = self.frame_size();
                let hello = json!({
                    "type": "hello",
                    "file": self.root.display().to_string(),
                    "width": width,
                    "height": height,
                    "version": env!("CARGO_PKG_VERSION"),
                });
                self.clients.insert(
                    client,
                    Client {
                        sink,
                        view: View::default(),
                        outline: None,
                        probe: None,
                    },
                );
                self.send(client, &hello);
                self.send(client, &self.state());
                if let Some(e) = &self.failing {
                    self.send(client, e);
                }
                fx.frames.push(client);
            }
            Command::Disconnect { client } => {
                self.clients.remove(&client);
            }
            Command::Message { client, message } => self.message(client, message, fx),
            Command::Shutdown => {}
        }
    }

    fn message(&mut self, client: u64, message: ClientMessage, fx: &mut Effects) {
        match message {
            ClientMessage::Edit { edits, group } => {
                let key = group.map(|g| (client, g));
                let replace = key.is_some() && key == self.group;
                if replace {
                    // The next step of the same drag: it replaces the last.
                    self.session.undo();
                }
                match self.session.apply(&edits) {
                    Ok(_) => {
                        fx.document = true;
                        self.group = key;
                    }
                    Err(e) => {
                        if replace {
                            self.session.redo();
                        }
                        self.send(client, &rig_error(&e, "edit"));
                        // The page's controls go back to the document.
                        self.send(client, &self.state());
                    }
                }
            }
            ClientMessage::Undo | ClientMessage::Redo => {
                let undo = matches!(message, ClientMessage::Undo);
                let done = if undo {
                    self.session.undo().is_some()
                } else {
                    self.session.redo().is_some()
                };
                self.group = None;
                if done {
                    fx.document = true;
                } else {
                    let what = if undo { "undo" } else { "redo" };
                    self.send(
                        client,
                        &json!({"type": "info", "message": format!("nothing to {what}")}),
                    );
                }
            }
            ClientMessage::Save => self.save(client),
            ClientMessage::Probe(at) => {
                let (w, h) = self.frame_size();
                if let Some((x, y)) = at {
                    if x >= w || y >= h {
                        let e = Invalid {
                            message: format!("pixel ({x}, {y}) is outside the {w}×{h} image"),
                            key: None,
                        };
                        if let Some(c) = self.clients.get(&client) {
                            let _ = c.sink.text.try_send(e.to_json());
                        }
                        return;
                    }
                }
                if let Some(c) = self.clients.get_mut(&client) {
                    c.probe = at;
                }
                fx.meters.push(client);
            }
            ClientMessage::Outline(light) => {
                if let Some(c) = self.clients.get_mut(&client) {
                    c.outline = light;
                }
                fx.frames.push(client);
            }
            ClientMessage::View(view) => {
                if let Some(c) = self.clients.get_mut(&client) {
                    c.view = view;
                }
                fx.frames.push(client);
            }
        }
    }

    fn save(&mut self, client: u64) {
        self.group = None;
        if let Some(e) = &self.failing {
            let msg = format!(
                "not saved: the scene does not render ({}); undo or fix the edit first",
                e["message"].as_str().unwrap_or("")
            );
            self.send(client, &plain_error("save", Some(&self.root), msg));
            return;
        }
        match self.session.save() {
            Ok(files) => {
                self.restamp();
                let files: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
                self.broadcast(&json!({"type": "saved", "files": files}));
                self.broadcast(&self.state());
            }
            Err(e) => self.send(client, &save_error(&e)),
        }
    }

    fn restamp(&mut self) {
        self.watched = self
            .session
            .files()
            .into_iter()
            .map(|p| {
                let s = stamp(&p);
                (p, s)
            })
            .collect();
    }

    /// Reloads the document when a file it reads changed on disk.
    fn poll(&mut self, fx: &mut Effects) {
        let changed = self.watched.iter().any(|(p, s)| stamp(p) != *s);
        if !changed {
            return;
        }
        self.restamp();
        self.group = None;
        match self.session.reload() {
            Ok(_) => {
                fx.document = true;
                self.broadcast(
                    &json!({"type": "info", "message": "the file changed on disk: reloaded"}),
                );
            }
            Err(e) => {
                // Keep the last good image; show where the file breaks.
                self.broadcast(&rig_error(&e, "file"));
                self.restamp();
            }
        }
    }

    fn finish(&mut self, fx: Effects) {
        if fx.document {
            self.update();
            return;
        }
        let mut frames = fx.frames;
        frames.sort_unstable();
        frames.dedup();
        if !frames.is_empty() {
            self.send_frames(&frames, false);
        }
        for client in fx.meters {
            self.send_meter(client);
        }
    }

    /// Renders the session's document and sends every page the result.
    fn update(&mut self) {
        let doc = sized(self.session.document(), self.size);
        let background = doc.render.background;
        let clients = &self.clients;
        let seq = &mut self.seq;
        let result = self.relighter.update(doc, |coarse| {
            *seq += 1;
            let views: Vec<(&Client, Option<&[u8]>)> =
                clients.values().map(|c| (c, None)).collect();
            let meta = json!({"seq": *seq, "coarse": true, "change": "rendering"});
            send_composed(coarse, background, &views, &meta);
        });
        match result {
            Ok(u) => {
                self.failing = None;
                self.timing = Timing {
                    change: describe(&u.change),
                    time: u.time,
                    coarse: u.coarse_time,
                };
                self.outlines.clear();
                self.broadcast(&self.state());
                let all: Vec<u64> = self.clients.keys().copied().collect();
                self.send_frames(&all, true);
                let probing: Vec<u64> = self
                    .clients
                    .iter()
                    .filter(|(_, c)| c.probe.is_some())
                    .map(|(k, _)| *k)
                    .collect();
                for client in probing {
                    self.send_meter(client);
                }
            }
            Err(e) => {
                let e = render_error(&e, &self.root);
                self.broadcast(&e);
                self.failing = Some(e);
                self.broadcast(&self.state());
            }
        }
    }

    fn send_frames(&mut self, clients: &[u64], updated: bool) {
        // Each outline the pages ask for, once per frame.
        let wanted: Vec<String> = clients
            .iter()
            .filter_map(|c| self.clients.get(c)?.outline.clone())
            .collect();
        for name in wanted {
            if !self.outlines.contains_key(&name) {
                let o = outline::light_outline(
                    self.relighter.document(),
                    self.relighter.scene(),
                    self.relighter.frame(),
                    &name,
                );
                self.outlines.insert(name, o);
            }
        }
        self.seq += 1;
        let meta = json!({
            "seq": self.seq,
            "coarse": false,
            "updated": updated,
            "change": self.timing.change,
            "time_ms": self.timing.time.as_secs_f64() * 1e3,
            "coarse_ms": self.timing.coarse.map(|t| t.as_secs_f64() * 1e3),
        });
        let views: Vec<(&Client, Option<&[u8]>)> = clients
            .iter()
            .filter_map(|k| self.clients.get(k))
            .map(|c| {
                let o = c
                    .outline
                    .as_ref()
                    .and_then(|n| self.outlines.get(n)?.as_deref());
                (c, o)
            })
            .collect();
        let frame = self.relighter.frame();
        send_composed(
            frame,
            self.relighter.document().render.background,
            &views,
            &meta,
        );
    }

    fn send_meter(&self, client: u64) {
        let Some(c) = self.clients.get(&client) else {
            return;
        };
        let mut v = match c.probe {
            Some((x, y)) => meter::pixel_report(
                self.relighter.document(),
                self.relighter.scene(),
                self.relighter.frame(),
                x,
                y,
            ),
            None => json!({"pixel": Value::Null}),
        };
        v["type"] = json!("meter");
        self.send(client, &v);
    }

    /// The document's values for the panels: per table kind, per table,
    /// per key of [`table_keys`], the value's TOML text, as JSON, and the
    /// file it is written in; unset keys are left out (the page shows
    /// their defaults).
    fn state(&self) -> Value {
        let doc = self.session.document();
        let names: [(&str, Vec<&str>); 4] = [
            (
                "light",
                doc.lights.iter().map(|l| l.name.as_str()).collect(),
            ),
            (
                "blocker",
                doc.blockers.iter().map(|b| b.name.as_str()).collect(),
            ),
            (
                "shadow",
                doc.shadows.iter().map(|s| s.name.as_str()).collect(),
            ),
            (
                "texture",
                doc.textures.iter().map(|t| t.name.as_str()).collect(),
            ),
        ];
        // The session names files by their canonical paths: each value's
        // file is shown relative to the served file's folder.
        let canonical = self
            .root
            .canonicalize()
            .unwrap_or_else(|_| self.root.clone());
        let dir = canonical.parent().unwrap_or(Path::new(""));
        let mut tables = Map::new();
        for (kind, names) in names {
            let keys = table_keys(kind).unwrap_or(&[]);
            let list: Vec<Value> = names
                .iter()
                .map(|name| {
                    let mut values = Map::new();
                    for k in keys {
                        if let Some((file, text)) = self.session.value_of(kind, Some(name), k.name)
                        {
                            let file = file.strip_prefix(dir).unwrap_or(&file);
                            values.insert(
                                k.name.to_string(),
                                json!({
                                    "text": text,
                                    "value": toml_to_json(&text),
                                    "file": file.display().to_string(),
                                }),
                            );
                        }
                    }
                    json!({"name": name, "values": values})
                })
                .collect();
            tables.insert(kind.to_string(), Value::Array(list));
        }
        let lights: Vec<Value> = doc
            .lights
            .iter()
            .map(|l| json!({"name": l.name, "enabled": l.enabled}))
            .collect();
        let layers: Vec<&str> = self
            .relighter
            .frame()
            .lights
            .iter()
            .map(|l| l.name.as_str())
            .collect();
        json!({
            "type": "state",
            "file": self.root.display().to_string(),
            "dirty": self.session.is_dirty(),
            "failing": self.failing.is_some(),
            "lights": lights,
            "layers": layers,
            "tables": tables,
        })
    }
}

/// The document at the size the server renders (`--width`, `--height`).
fn sized(doc: &Document, size: Option<(u32, u32)>) -> Document {
    let mut doc = doc.clone();
    if let Some((w, h)) = size {
        doc.render.width = w;
        doc.render.height = h;
    }
    doc
}

/// The binary frame message: `LRF1`, the metadata's length (u32, little
/// endian), the metadata (JSON, padded with spaces to a multiple of 4
/// bytes), then the pixels, 8-bit sRGB RGBA, row-major from the top left.
#[must_use]
pub(crate) fn frame_message(meta: &Value, rgba: &[u8]) -> Vec<u8> {
    let mut json = meta.to_string().into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut out = Vec::with_capacity(8 + json.len() + rgba.len());
    out.extend_from_slice(b"LRF1");
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(rgba);
    out
}

/// Composes `frame` for each page as it views it (once per distinct view)
/// and hands each its image.
fn send_composed(
    frame: &Frame,
    background: glam::Vec3,
    pages: &[(&Client, Option<&[u8]>)],
    meta: &Value,
) {
    let mut done: Vec<(&View, Option<&[u8]>, Bytes)> = Vec::new();
    for (client, outline) in pages {
        let found = done.iter().find(|(v, o, _)| {
            *v == &client.view && o.map(<[u8]>::as_ptr) == outline.map(<[u8]>::as_ptr)
        });
        let bytes = match found {
            Some((_, _, b)) => b.clone(),
            None => {
                let start = Instant::now();
                let rgba = compose(frame, background, &client.view, *outline);
                let mut meta = meta.clone();
                meta["width"] = json!(frame.window.width());
                meta["height"] = json!(frame.window.height());
                meta["compose_ms"] = json!(start.elapsed().as_secs_f64() * 1e3);
                let b = Bytes::from(frame_message(&meta, &rgba));
                done.push((&client.view, *outline, b.clone()));
                b
            }
        };
        client.sink.frame.send_replace(Some(bytes));
    }
}

/// Of consecutive edits from one page, drops those the next one makes
/// moot: the same `group` (one drag), or a single edit of the same key.
fn coalesce(batch: Vec<Command>) -> Vec<Command> {
    fn moot(a: &Command, b: &Command) -> bool {
        let (
            Command::Message {
                client: ca,
                message:
                    ClientMessage::Edit {
                        edits: ea,
                        group: ga,
                    },
            },
            Command::Message {
                client: cb,
                message:
                    ClientMessage::Edit {
                        edits: eb,
                        group: gb,
                    },
            },
        ) = (a, b)
        else {
            return false;
        };
        if ca != cb {
            return false;
        }
        if ga.is_some() {
            return ga == gb;
        }
        gb.is_none()
            && ea.len() == 1
            && eb.len() == 1
            && (&ea[0].table, &ea[0].name, &ea[0].key) == (&eb[0].table, &eb[0].name, &eb[0].key)
    }
    let mut out: Vec<Command> = Vec::with_capacity(batch.len());
    for c in batch {
        if out.last().is_some_and(|last| moot(last, &c)) {
            out.pop();
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::Edit;

    fn edit(client: u64, key: &str, value: &str, group: Option<&str>) -> Command {
        Command::Message {
            client,
            message: ClientMessage::Edit {
                edits: vec![Edit {
                    table: "light".into(),
                    name: Some("key".into()),
                    key: key.into(),
                    value: Some(value.into()),
                }],
                group: group.map(str::to_string),
            },
        }
    }

    fn values(batch: &[Command]) -> Vec<(u64, String)> {
        batch
            .iter()
            .filter_map(|c| match c {
                Command::Message {
                    client,
                    message: ClientMessage::Edit { edits, .. },
                } => Some((*client, edits[0].value.clone().unwrap())),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn coalesces_only_what_the_next_edit_makes_moot() {
        let batch = vec![
            edit(1, "width", "0.1", None),
            edit(1, "width", "0.2", None),
            edit(2, "width", "0.3", None),
            edit(1, "width", "0.4", None),
            edit(1, "height", "0.5", None),
            edit(1, "roundness", "0.6", Some("g")),
            edit(1, "roundness", "0.7", Some("g")),
            edit(1, "roundness", "0.8", Some("h")),
        ];
        let out = coalesce(batch);
        let expect: Vec<(u64, String)> = [
            (1, "0.2"),
            (2, "0.3"),
            (1, "0.4"),
            (1, "0.5"),
            (1, "0.7"),
            (1, "0.8"),
        ]
        .iter()
        .map(|(c, v)| (*c, (*v).to_string()))
        .collect();
        assert_eq!(values(&out), expect);
    }

    #[test]
    fn frame_message_layout() {
        let m = frame_message(&json!({"seq": 1}), &[1, 2, 3, 4]);
        assert_eq!(&m[..4], b"LRF1");
        let n = u32::from_le_bytes(m[4..8].try_into().unwrap()) as usize;
        assert_eq!(n % 4, 0);
        let meta: Value = serde_json::from_slice(&m[8..8 + n]).unwrap();
        assert_eq!(meta["seq"], 1);
        assert_eq!(&m[8 + n..], &[1, 2, 3, 4]);
    }
}
