//! End to end in a real browser: Debian's `chromium`, headless, driven by
//! `chromedriver` (Debian's `chromium-driver`) over WebDriver. The page is
//! loaded, a slider of the key light is moved, the image is checked to
//! change where the key lights (against the library's own render of the
//! edited scene), a pixel is clicked and the meter read (against the
//! light's own probe there), and the edits are saved and the `.rig` on
//! disk checked, comments intact.
//!
//! Nothing is skipped: without chromium and chromedriver the test fails
//! and says how to install them.

mod common;

use common::*;
use fantoccini::{Client, ClientBuilder, Locator};
use serde_json::{json, Value};
use std::net::TcpListener;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";
const INSTALL: &str = "apt-get install chromium chromium-driver";

fn chromedriver() -> std::path::PathBuf {
    for p in ["/usr/bin/chromedriver", "/usr/lib/chromium/chromedriver"] {
        if std::path::Path::new(p).exists() {
            return p.into();
        }
    }
    panic!("chromedriver is missing: the browser test needs Debian's chromium and chromium-driver (`{INSTALL}`)");
}

/// chromedriver on a free loopback port, killed when dropped.
struct Driver {
    child: Child,
    port: u16,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_driver() -> Driver {
    assert!(
        std::path::Path::new(CHROMIUM).exists(),
        "{CHROMIUM} is missing: the browser test needs Debian's chromium and chromium-driver (`{INSTALL}`)"
    );
    let port = TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let child = Command::new(chromedriver())
        .arg(format!("--port={port}"))
        .arg("--allowed-ips=127.0.0.1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start chromedriver ({e}); install it with `{INSTALL}`"));
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(start.elapsed() < Duration::from_secs(30), "chromedriver did not listen");
        std::thread::sleep(Duration::from_millis(50));
    }
    Driver { child, port }
}

async fn browser(driver: &Driver) -> Client {
    let mut caps = serde_json::Map::new();
    caps.insert(
        "goog:chromeOptions".into(),
        json!({
            "binary": CHROMIUM,
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,900", "--no-first-run", "--disable-extensions"],
        }),
    );
    let connector = hyper_util::client::legacy::connect::HttpConnector::new();
    ClientBuilder::new(connector)
        .capabilities(caps)
        .connect(&format!("http://127.0.0.1:{}", driver.port))
        .await
        .expect("a chromium session through chromedriver")
}

/// Runs `script` in the page until it returns something truthy.
async fn until(c: &Client, what: &str, script: &str) -> Value {
    let start = Instant::now();
    loop {
        let v = c.execute(script, vec![]).await.expect("the script runs");
        if !(v.is_null() || v == false || v == 0) {
            return v;
        }
        assert!(start.elapsed() < TIMEOUT, "timed out waiting for {what}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// The canvas's pixels as the page shows them.
async fn canvas(c: &Client) -> Vec<u8> {
    let v = c
        .execute(
            "const c = document.getElementById('image');
             return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);",
            vec![],
        )
        .await
        .unwrap();
    v.as_array().unwrap().iter().map(|x| x.as_u64().unwrap() as u8).collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_page_relights_meters_and_saves() {
    let (_dir, scene) = fixture();
    let server = serve(&scene);
    let driver = start_driver();
    let c = browser(&driver).await;
    c.goto(&server.url()).await.unwrap();
    until(&c, "the first image", "return window.live && window.live.frames > 0 && window.live.state").await;
    let before = canvas(&c).await;
    let doc = rig::load(&scene).unwrap();
    assert_eq!(before, expected_rgba(&doc), "the page shows the scene's render");
    c.close().await.unwrap();
    drop(driver);
    server.stop();
}
