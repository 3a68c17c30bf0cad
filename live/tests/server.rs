//! The server without a browser: its files, hostile messages, edits from
//! two pages, files changed on disk, saving.

mod common;

use common::*;
use futures_util::SinkExt;
use serde_json::json;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_page_gets_hello_state_and_the_image() {
    let (_dir, scene) = fixture();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let hello = page.text("hello").await;
    assert_eq!(hello["width"], SIZE.0);
    let state = page.text("state").await;
    let key = state["tables"]["light"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "key")
        .unwrap();
    assert_eq!(key["values"]["width_edge"]["text"], "0.1413880");
    assert_eq!(key["values"]["width_edge"]["file"], "fig02.rig");
    let image = page.image().await;
    let doc = rig::load(&scene).unwrap();
    assert_eq!(image.rgba, expected_rgba(&doc));
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_outline_marks_the_keys_shape_on_the_surfaces() {
    let (_dir, scene) = fixture();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let plain = page.image().await;
    page.send_json(&json!({"type": "outline", "light": "key"}))
        .await;
    let outlined = page.image().await;
    // Independently: the key's shape factor at each pixel's surface point.
    let doc = rig::load(&scene).unwrap();
    let mut sized = doc.clone();
    sized.render.width = SIZE.0;
    sized.render.height = SIZE.1;
    let s = render::Scene::from_document(&sized).unwrap();
    let frame = render::render(&s, &render::RenderOptions::default()).unwrap();
    let camera = render::Camera::new(s.camera(), SIZE.0, SIZE.1).unwrap();
    let key = doc.lights.iter().find(|l| l.name == "key").unwrap();
    let light = lightrig::Light::compile(key, &[]).unwrap();
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let factor: Vec<Option<f32>> = (0..w * h)
        .map(|i| {
            let d = frame.depth[i];
            d.is_finite().then(|| {
                let r = camera.ray((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
                light.probe(r.origin + r.direction * d).factors.shape
            })
        })
        .collect();
    let (mut outer, mut inner) = (0, 0);
    for i in 0..w * h {
        let px = &outlined.rgba[4 * i..4 * i + 3];
        let is_outer = px == lightrig_live::view::OUTER_COLOR;
        let is_inner = px == lightrig_live::view::INNER_COLOR;
        if !(is_outer || is_inner) {
            assert_eq!(
                &plain.rgba[4 * i..4 * i + 4],
                &outlined.rgba[4 * i..4 * i + 4]
            );
            continue;
        }
        let f = factor[i].expect("outlines are on surfaces");
        let (x, y) = (i % w, i / w);
        let n: Vec<f32> = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ]
        .iter()
        .filter(|(a, b)| *a < w && *b < h)
        .filter_map(|(a, b)| factor[b * w + a])
        .collect();
        if is_outer {
            outer += 1;
            assert!(f > 0.0 && n.contains(&0.0), "outer at {x},{y}: {f} {n:?}");
        } else {
            inner += 1;
            assert!(
                f >= 1.0 - 1e-6 && n.iter().any(|&g| g < 1.0 - 1e-6),
                "inner at {x},{y}: {f} {n:?}"
            );
        }
    }
    assert!(
        outer > 50 && inner > 50,
        "the key's two curves cross the floor and wall ({outer}, {inner})"
    );
    server.stop();
}

/// A raw HTTP GET of `path` exactly as written (no client normalizes it).
fn get(server: &lightrig_live::Server, path: &str) -> String {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(server.local_addr()).unwrap();
    s.set_read_timeout(Some(TIMEOUT)).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut reply = String::new();
    let _ = s.read_to_string(&mut reply);
    reply
}

#[test]
fn the_static_handler_serves_only_its_own_files() {
    let (dir, scene) = fixture();
    std::fs::write(dir.path().join("secret.txt"), "secret").unwrap();
    let server = serve(&scene);
    for (path, kind, needle) in [
        ("/", "text/html", "<canvas id=\"image\""),
        ("/app.js", "text/javascript", "/api/keys"),
        ("/style.css", "text/css", "#panels"),
        ("/api/keys", "application/json", "\"width_edge\""),
    ] {
        let r = get(&server, path);
        assert!(r.starts_with("HTTP/1.1 200"), "{path}: {r}");
        assert!(
            r.to_ascii_lowercase()
                .contains(&format!("content-type: {kind}")),
            "{path}: {r}"
        );
        assert!(r.contains(needle), "{path}");
    }
    for path in [
        "/../Cargo.toml",
        "/..%2f..%2fCargo.toml",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/app.js/../../Cargo.toml",
        "/fig02.rig",
        "/secret.txt",
        "/base.rig",
        "//etc/passwd",
        "/assets/app.js",
        "/index.html",
        "/api/keys/../../fig02.rig",
        "/app.js%00.rig",
    ] {
        let r = get(&server, path);
        assert!(
            r.starts_with("HTTP/1.1 404") || r.starts_with("HTTP/1.1 400"),
            "{path}: {r}"
        );
        assert!(
            !r.contains("secret") && !r.contains("[[light]]") && !r.contains("root:"),
            "{path}: {r}"
        );
    }
    // The keys come from the document crate's table: every key of a light
    // with its group, kind and default.
    let keys: serde_json::Value = {
        let r = get(&server, "/api/keys");
        serde_json::from_str(r.split("\r\n\r\n").nth(1).unwrap()).unwrap()
    };
    let light = keys["light"].as_array().unwrap();
    let names: Vec<&str> = light.iter().map(|k| k["name"].as_str().unwrap()).collect();
    let table = lightrig_live::doc::table_keys("light").unwrap();
    assert_eq!(names, table.iter().map(|k| k.name).collect::<Vec<_>>());
    for t in ["blocker", "shadow", "texture"] {
        assert_eq!(
            keys[t].as_array().unwrap().len(),
            lightrig_live::doc::table_keys(t).unwrap().len()
        );
    }
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn another_sites_page_cannot_open_the_socket() {
    let (_dir, scene) = fixture();
    let server = serve(&scene);
    use tokio_tungstenite::tungstenite::client::IntoClientRequest;
    let mut req = format!("ws://{}/ws", server.local_addr())
        .into_client_request()
        .unwrap();
    req.headers_mut()
        .insert("Origin", "http://evil.example".parse().unwrap());
    let r = tokio_tungstenite::connect_async(req).await;
    assert!(r.is_err(), "a cross-origin WebSocket is refused");
    let mut req = format!("ws://{}/ws", server.local_addr())
        .into_client_request()
        .unwrap();
    req.headers_mut().insert(
        "Origin",
        format!("http://{}", server.local_addr()).parse().unwrap(),
    );
    assert!(
        tokio_tungstenite::connect_async(req).await.is_ok(),
        "the page's own origin is accepted"
    );
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn hostile_messages_are_answered_with_errors_and_change_nothing() {
    let (_dir, scene) = fixture();
    let original = std::fs::read_to_string(&scene).unwrap();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let first = page.image().await;
    let hostile = [
        "",
        "not json",
        "{\"type\":",
        "null",
        "[]",
        "{\"type\":\"rm -rf\"}",
        "{\"type\":\"edit\",\"edits\":{}}",
        "{\"type\":\"edit\",\"edits\":[{\"table\":\"light\",\"name\":\"key\",\"key\":\"width_edge\",\"value\":\"0.3\",\"extra\":1}]}",
        "{\"type\":\"edit\",\"edits\":[{\"table\":\"light\",\"name\":\"key\",\"key\":\"width_edge\",\"value\":\"0.3\n[[light]]\nname = 'evil'\"}]}",
        "{\"type\":\"edit\",\"edits\":[{\"table\":\"render\",\"key\":\"width\",\"value\":\"16384\"}]}",
        "{\"type\":\"probe\",\"x\":100000,\"y\":3}",
        "{\"type\":\"probe\",\"x\":\"1\",\"y\":3}",
        "{\"type\":\"view\",\"exposure\":\"bright\"}",
    ];
    for text in hostile {
        page.send(text).await;
        let e = page.text("error").await;
        assert_eq!(e["source"], "message", "{text}: {e}");
        assert!(!e["message"].as_str().unwrap().is_empty());
    }
    let deep = "[".repeat(200_000);
    page.send(&deep).await;
    assert!(page.text("error").await["message"]
        .as_str()
        .unwrap()
        .starts_with("not JSON"));
    page.socket
        .send(tokio_tungstenite::tungstenite::Message::Binary(
            vec![0u8; 64].into(),
        ))
        .await
        .unwrap();
    assert!(page.text("error").await["message"]
        .as_str()
        .unwrap()
        .contains("JSON text"));

    // An out-of-range value: the reader's error, with file, line and key;
    // the file untouched.
    page.send_json(&edit("key", "width_edge", "-0.5")).await;
    let e = page.text("error").await;
    assert_eq!(e["source"], "edit");
    assert_eq!(e["kind"], "out of range");
    assert_eq!(e["file"], scene.display().to_string());
    let line = original
        .lines()
        .position(|l| l.starts_with("width_edge"))
        .unwrap()
        + 1;
    assert_eq!(e["line"], line);
    assert!(e["key"].as_str().unwrap().contains("width_edge"), "{e}");
    // A key the format does not know, and a word out of its list.
    page.send_json(&edit("key", "widht", "0.3")).await;
    let e = page.text("error").await;
    assert_eq!(e["kind"], "unknown key");
    assert_eq!(e["help"], "did you mean `width`?");
    page.send_json(&edit("key", "edge_curve", "\"bicubic\""))
        .await;
    assert_eq!(page.text("error").await["kind"], "invalid value");
    // A message larger than the limit closes nothing but is refused.
    let huge = format!(
        "{{\"type\":\"undo\",\"pad\":\"{}\"}}",
        "x".repeat(lightrig_live::protocol::MAX_MESSAGE_BYTES)
    );
    let _ = page
        .socket
        .send(tokio_tungstenite::tungstenite::Message::Text(huge.into()))
        .await;

    // Nothing changed on disk, and the server still serves: a new page
    // gets the same image, and a valid edit still applies.
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original);
    let mut second = Page::open(&server).await;
    assert_eq!(second.image().await.rgba, first.rgba);
    second.send_json(&edit("key", "intensity", "6")).await;
    let img = second
        .error_or_update()
        .await
        .expect("a valid edit applies");
    assert_ne!(img.rgba, first.rgba);
    assert_eq!(
        std::fs::read_to_string(&scene).unwrap(),
        original,
        "edits are not saved until Save"
    );
    server.stop();
}

/// The key light's value of `key` in a state message.
fn key_value(state: &serde_json::Value, key: &str) -> Option<String> {
    state["tables"]["light"]
        .as_array()?
        .iter()
        .find(|l| l["name"] == "key")?["values"][key]["text"]
        .as_str()
        .map(str::to_string)
}

/// The key's intensity in each state a page receives before its next
/// meter.
async fn states_until_meter(p: &mut Page) -> Vec<String> {
    let mut seen = Vec::new();
    loop {
        if let Reply::Text(m) = p.next().await {
            match m["type"].as_str() {
                Some("meter") => return seen,
                Some("state") => seen.extend(key_value(&m, "intensity")),
                _ => {}
            }
        }
    }
}

/// Reads states until the key's intensity is `want` (unless the last one
/// seen already was).
async fn settle(p: &mut Page, last_seen: Option<&String>, want: &str) {
    if last_seen.map(String::as_str) == Some(want) {
        return;
    }
    while key_value(&p.text("state").await, "intensity").as_deref() != Some(want) {}
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn edits_from_two_pages_apply_in_the_order_they_arrive() {
    let (_dir, scene) = fixture();
    let server = serve(&scene);
    let mut a = Page::open(&server).await;
    let mut b = Page::open(&server).await;
    a.image().await;
    b.image().await;
    // Interleaved edits of one key from two pages; each page's own edits
    // go in its own order.
    let n = 12;
    for i in 1..=n {
        a.send_json(&edit("key", "intensity", &format!("1.{i:02}")))
            .await;
        b.send_json(&edit("key", "intensity", &format!("2.{i:02}")))
            .await;
    }
    // Each page's probe follows its edits through the one channel: once
    // both meters are back, every edit has been applied.
    for p in [&mut a, &mut b] {
        p.send_json(&json!({"type": "probe", "x": 1, "y": 1})).await;
    }
    let seen_a = states_until_meter(&mut a).await;
    let seen_b = states_until_meter(&mut b).await;
    let mut c = Page::open(&server).await;
    let last = key_value(&c.text("state").await, "intensity").unwrap();
    assert!(
        last == format!("1.{n:02}") || last == format!("2.{n:02}"),
        "{last}"
    );
    // Both pages converge on that document.
    settle(&mut a, seen_a.last(), &last).await;
    settle(&mut b, seen_b.last(), &last).await;
    // Walk the history back: the values are a merge of the two pages'
    // sequences, each in its page's order (some coalesced away).
    let mut history = vec![last.clone()];
    loop {
        c.send_json(&json!({"type": "undo"})).await;
        let v = loop {
            match c.next().await {
                Reply::Text(m) if m["type"] == "state" => break key_value(&m, "intensity"),
                Reply::Text(m) if m["type"] == "info" => break None,
                _ => {}
            }
        };
        match v {
            Some(v) if v != "12.095775" => history.push(v),
            _ => break,
        }
    }
    history.reverse();
    for page in ["1.", "2."] {
        let seq: Vec<u32> = history
            .iter()
            .filter(|v| v.starts_with(page))
            .map(|v| v[2..].parse().unwrap())
            .collect();
        assert!(
            seq.windows(2).all(|w| w[0] < w[1]),
            "page {page}'s edits out of order: {history:?}"
        );
    }
    assert!(history.len() >= 2, "{history:?}");
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_file_saved_broken_shows_its_error_and_the_server_keeps_serving() {
    let (_dir, scene) = fixture();
    let original = std::fs::read_to_string(&scene).unwrap();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let first = page.image().await;
    // An editor saves the file with a bad value.
    let broken = original.replace("roundness = 1", "roundness = \"round\"");
    std::fs::write(&scene, &broken).unwrap();
    let e = page.text("error").await;
    assert_eq!(e["source"], "file");
    assert_eq!(e["file"], scene.display().to_string());
    let line = broken
        .lines()
        .position(|l| l.starts_with("roundness"))
        .unwrap()
        + 1;
    assert_eq!(e["line"], line);
    assert!(e["key"].as_str().unwrap().contains("roundness"), "{e}");
    // The last good image stays; a new page still gets it.
    let mut second = Page::open(&server).await;
    assert_eq!(second.image().await.rgba, first.rgba);
    // Saving from the page now would not write the broken value either:
    // the session still holds the last good document.
    // The editor fixes the file: the page updates.
    let fixed = original.replace("roundness = 1", "roundness = 0");
    std::fs::write(&scene, &fixed).unwrap();
    let img = page.updated_image().await;
    let doc = rig::load(&scene).unwrap();
    assert_eq!(img.rgba, expected_rgba(&doc));
    assert_ne!(img.rgba, first.rgba, "a square light lights differently");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), fixed);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn save_writes_the_value_where_it_is_and_keeps_the_rest() {
    let (_dir, scene) = fixture();
    let original = std::fs::read_to_string(&scene).unwrap();
    let base = std::fs::read_to_string(scene.with_file_name("base.rig")).unwrap();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    page.image().await;
    page.send_json(&edit("key", "intensity", "9.5")).await;
    page.error_or_update().await.unwrap();
    // A second edit in one message: all or none.
    page.send_json(&json!({"type": "edit", "edits": [
        {"table": "light", "name": "key", "key": "cutoff", "value": "8"},
        {"table": "light", "name": "key", "key": "cutoff_edge", "value": "-1"},
    ]}))
    .await;
    assert_eq!(page.text("error").await["source"], "edit");
    page.send_json(&json!({"type": "save"})).await;
    let saved = page.text("saved").await;
    assert_eq!(saved["files"][0], scene.display().to_string());
    let on_disk = std::fs::read_to_string(&scene).unwrap();
    assert_eq!(
        on_disk,
        original.replace(
            "intensity = 12.095775     # 38 W/sr / pi",
            "intensity = 9.5     # 38 W/sr / pi"
        )
    );
    assert!(
        !on_disk.contains("cutoff"),
        "the refused batch wrote nothing"
    );
    assert_eq!(
        std::fs::read_to_string(scene.with_file_name("base.rig")).unwrap(),
        base
    );
    // Saving is not a change on disk the watcher reloads: no new image.
    let state = page.text("state").await;
    assert_eq!(state["dirty"], false);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_edit_the_renderer_rejects_keeps_the_image_and_is_never_saved() {
    let (_dir, scene) = fixture();
    let original = std::fs::read_to_string(&scene).unwrap();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let first = page.image().await;
    // An `intensity_at` target behind the key: the reader accepts any
    // point, the light (compiled by the renderer) finds that it receives
    // no light there.
    page.send_json(&json!({"type": "edit", "edits": [
        {"table": "light", "name": "key", "key": "intensity_at", "value": "[0, -50, 0]"},
    ]}))
    .await;
    let e = page.text("error").await;
    assert_eq!(e["source"], "render", "{e}");
    assert!(
        e["message"].as_str().unwrap().contains("intensity_at"),
        "{e}"
    );
    // The last good image stays, for this page and a new one.
    let mut second = Page::open(&server).await;
    assert_eq!(second.image().await.rgba, first.rgba);
    page.send_json(&json!({"type": "save"})).await;
    let e = page.text("error").await;
    assert_eq!(e["source"], "save");
    assert!(e["message"].as_str().unwrap().contains("not saved"), "{e}");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original);
    // Undo brings back a document that renders; saving is allowed again.
    page.send_json(&json!({"type": "undo"})).await;
    let img = page.updated_image().await;
    assert_eq!(img.rgba, first.rgba);
    server.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_edit_of_a_light_from_an_included_file_applies_and_saves() {
    let (_dir, scene) = fixture();
    let root = std::fs::read_to_string(&scene).unwrap();
    let base_path = scene.with_file_name("base.rig");
    let base = std::fs::read_to_string(&base_path).unwrap();
    let server = serve(&scene);
    let mut page = Page::open(&server).await;
    let first = page.image().await;
    page.send_json(&edit("fill1", "intensity", "4")).await;
    let img = page.error_or_update().await.expect("the edit applies");
    assert_ne!(img.rgba, first.rgba);
    page.send_json(&json!({"type": "save"})).await;
    page.text("saved").await;
    // The value is written where it came from, the included base.rig; the
    // root file is untouched, and so is the rest of base.rig.
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), root);
    let saved = std::fs::read_to_string(&base_path).unwrap();
    let fill = base.find("name = \"fill1\"").unwrap();
    let at = fill + base[fill..].find("intensity = ").unwrap();
    let end = at + base[at..].find('\n').unwrap();
    let line = &base[at..end];
    let value_end = at
        + "intensity = ".len()
        + line["intensity = ".len()..]
            .find([' ', '#'])
            .unwrap_or(line.len() - "intensity = ".len());
    assert_eq!(
        saved,
        format!("{}intensity = 4{}", &base[..at], &base[value_end..])
    );
    let doc = rig::load(&scene).unwrap();
    let fill = doc.lights.iter().find(|l| l.name == "fill1").unwrap();
    assert_eq!(fill.params.intensity, 4.0);
    assert_eq!(img.rgba, expected_rgba(&doc));
    server.stop();
}
