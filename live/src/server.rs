//! The HTTP side: the page's own files, the table of keys, and the
//! WebSocket each page talks over. Nothing else is served: any other path
//! is a 404.

use crate::engine::{Command, Sink};
use crate::protocol::{self, MAX_MESSAGE_BYTES};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use futures_util::{SinkExt, StreamExt};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use tokio::sync::watch;

/// The page's files, built into the binary: (path, content type, body).
pub(crate) const ASSETS: [(&str, &str, &str); 3] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_str!("../assets/index.html"),
    ),
    (
        "/app.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/app.js"),
    ),
    (
        "/style.css",
        "text/css; charset=utf-8",
        include_str!("../assets/style.css"),
    ),
];

/// Messages queued for one page before newer ones are dropped.
const TEXT_QUEUE: usize = 256;

#[derive(Clone)]
pub(crate) struct App {
    /// One ordered channel into the render thread.
    pub engine: mpsc::Sender<Command>,
    pub next_client: Arc<AtomicU64>,
    /// Becomes true when the server stops: every page's task ends.
    pub closing: watch::Receiver<bool>,
    /// The table of keys, as JSON.
    pub keys: Arc<String>,
}

impl App {
    fn command(&self, c: Command) {
        let _ = self.engine.send(c);
    }
}

/// The router: exactly the files of [`ASSETS`], `/api/keys` and `/ws`.
pub(crate) fn router(app: App) -> Router {
    let mut r = Router::new();
    for (path, kind, body) in ASSETS {
        r = r.route(
            path,
            get(move || async move {
                (
                    [
                        (header::CONTENT_TYPE, HeaderValue::from_static(kind)),
                        (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
                        (
                            header::X_CONTENT_TYPE_OPTIONS,
                            HeaderValue::from_static("nosniff"),
                        ),
                    ],
                    body,
                )
            }),
        );
    }
    r.route("/api/keys", get(keys))
        .route("/ws", get(ws))
        .fallback(|| async { (StatusCode::NOT_FOUND, "not found\n") })
        .with_state(app)
}

async fn keys(State(app): State<App>) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        app.keys.as_str().to_owned(),
    )
        .into_response()
}

/// Whether a WebSocket request comes from this server's own page: no
/// `Origin` (not a browser), or an `Origin` whose host is the `Host`
/// asked for. Another site's page cannot drive the server.
fn same_origin(headers: &HeaderMap) -> bool {
    let Some(origin) = headers.get(header::ORIGIN) else {
        return true;
    };
    let (Ok(origin), Some(Ok(host))) = (
        origin.to_str(),
        headers.get(header::HOST).map(|h| h.to_str()),
    ) else {
        return false;
    };
    origin
        .strip_prefix("http://")
        .is_some_and(|o| o.eq_ignore_ascii_case(host))
}

async fn ws(State(app): State<App>, headers: HeaderMap, upgrade: WebSocketUpgrade) -> Response {
    if !same_origin(&headers) {
        return (StatusCode::FORBIDDEN, "cross-origin WebSocket refused\n").into_response();
    }
    upgrade
        .max_message_size(MAX_MESSAGE_BYTES)
        .max_frame_size(MAX_MESSAGE_BYTES)
        .on_upgrade(move |socket| page(app, socket))
}

/// One page's connection: its messages go to the render thread in order;
/// the thread's replies and images come back.
async fn page(app: App, socket: WebSocket) {
    let client = app.next_client.fetch_add(1, Ordering::Relaxed);
    let (text_tx, mut text_rx) = tokio::sync::mpsc::channel::<String>(TEXT_QUEUE);
    let (frame_tx, mut frame_rx) = watch::channel(None);
    let errors = text_tx.clone();
    app.command(Command::Connect {
        client,
        sink: Sink {
            text: text_tx,
            frame: frame_tx,
        },
    });
    let mut closing = app.closing.clone();
    let (mut out, mut incoming) = socket.split();
    loop {
        tokio::select! {
            m = incoming.next() => match m {
                Some(Ok(Message::Text(t))) => match protocol::parse(t.as_str()) {
                    Ok(message) => app.command(Command::Message { client, message }),
                    Err(e) => { let _ = errors.try_send(e.to_json()); }
                },
                Some(Ok(Message::Binary(_))) => {
                    let e = protocol::Invalid { message: "the server reads JSON text messages only".into(), key: None };
                    let _ = errors.try_send(e.to_json());
                }
                Some(Ok(Message::Ping(_) | Message::Pong(_))) => {}
                Some(Ok(Message::Close(_)) | Err(_)) | None => break,
            },
            Some(t) = text_rx.recv() => {
                if out.send(Message::Text(t.into())).await.is_err() { break; }
            }
            Ok(()) = frame_rx.changed() => {
                let f = frame_rx.borrow_and_update().clone();
                if let Some(f) = f {
                    if out.send(Message::Binary(f)).await.is_err() { break; }
                }
            }
            _ = closing.changed() => break,
        }
    }
    let _ = out.send(Message::Close(None)).await;
    app.command(Command::Disconnect { client });
}
