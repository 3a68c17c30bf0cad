//! Starting and stopping the server: the render thread, the HTTP
//! runtime and their shutdown.

use crate::error::StartError;
use crate::{doc, engine, server};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;

/// What to serve, and where.
#[derive(Clone, Debug)]
pub struct Options {
    /// The `.rig` scene.
    pub scene: PathBuf,
    /// The address to listen on. Default 127.0.0.1 (this machine only).
    pub bind: IpAddr,
    /// The port; 0 (the default) takes a free one ([`Server::local_addr`]
    /// says which).
    pub port: u16,
    /// Render at this width and height (pixels) instead of the scene's
    /// `[render]` size.
    pub size: Option<(u32, u32)>,
    /// Render threads (0, the default: one per core).
    pub threads: usize,
    /// Stop on Ctrl-C (SIGINT). Default false.
    pub ctrl_c: bool,
}

impl Options {
    /// The defaults for `scene`: 127.0.0.1, a free port, the scene's own
    /// size, one thread per core.
    #[must_use]
    pub fn new(scene: &Path) -> Self {
        Self {
            scene: scene.to_path_buf(),
            bind: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: 0,
            size: None,
            threads: 0,
            ctrl_c: false,
        }
    }
}

/// A running server. [`Server::stop`] (or dropping it) stops it;
/// [`Server::wait`] waits until it stops by itself (Ctrl-C with
/// [`Options::ctrl_c`]).
#[derive(Debug)]
pub struct Server {
    addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl Server {
    /// The address it listens on (with the actual port).
    #[must_use]
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL, `http://ADDR:PORT/`.
    #[must_use]
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Waits until the server stops by itself (Ctrl-C).
    pub fn wait(mut self) {
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }

    /// Stops the server: closes every page's connection, ends the render
    /// thread and waits for both.
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// The table of keys of every panel's table kind, as the page reads it at
/// `/api/keys`: `{"light": [KeyInfo...], "blocker": [...], ...}`.
#[must_use]
pub fn keys_json() -> String {
    let mut map = serde_json::Map::new();
    for kind in engine::PANEL_TABLES {
        let keys = doc::table_keys(kind).unwrap_or(&[]);
        map.insert(kind.into(), serde_json::to_value(keys).unwrap_or_default());
    }
    serde_json::Value::Object(map).to_string()
}

/// Opens the scene, renders its first frame and starts serving. Returns
/// once the server listens.
///
/// # Errors
/// [`StartError`]: the scene does not read or render, or the address
/// cannot be bound.
pub fn start(options: &Options) -> Result<Server, StartError> {
    let engine = engine::Engine::new(
        &options.scene,
        options.size,
        render::RelightOptions {
            threads: options.threads,
            ..render::RelightOptions::default()
        },
    )?;
    let listener =
        std::net::TcpListener::bind((options.bind, options.port)).map_err(StartError::Io)?;
    listener.set_nonblocking(true).map_err(StartError::Io)?;
    let addr = listener.local_addr().map_err(StartError::Io)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("lightrig-live-http")
        .enable_all()
        .build()
        .map_err(StartError::Io)?;
    let (tx, rx) = std::sync::mpsc::channel();
    let engine_thread = std::thread::Builder::new()
        .name("lightrig-live-engine".into())
        .spawn(move || engine.run(&rx))
        .map_err(StartError::Io)?;
    let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
    let (closing_tx, closing_rx) = tokio::sync::watch::channel(false);
    let ctrl_c = options.ctrl_c;
    let app = server::App {
        engine: tx.clone(),
        next_client: std::sync::Arc::default(),
        closing: closing_rx,
        keys: std::sync::Arc::new(keys_json()),
    };
    let thread = std::thread::Builder::new()
        .name("lightrig-live".into())
        .spawn(move || {
            runtime.block_on(async move {
                let Ok(listener) = tokio::net::TcpListener::from_std(listener) else {
                    return;
                };
                let stop = async move {
                    if ctrl_c {
                        tokio::select! {
                            _ = stop_rx => {}
                            _ = tokio::signal::ctrl_c() => {}
                        }
                    } else {
                        let _ = stop_rx.await;
                    }
                    let _ = closing_tx.send(true);
                };
                let _ = axum::serve(listener, server::router(app))
                    .with_graceful_shutdown(stop)
                    .await;
            });
            runtime.shutdown_timeout(std::time::Duration::from_secs(2));
            let _ = tx.send(engine::Command::Shutdown);
            let _ = engine_thread.join();
        })
        .map_err(StartError::Io)?;
    Ok(Server {
        addr,
        stop: Some(stop_tx),
        thread: Some(thread),
    })
}
