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
#[path = "common/webdriver.rs"]
mod webdriver;

use common::*;
use fantoccini::actions::{InputSource, MouseActions, PointerAction, MOUSE_BUTTON_LEFT};
use fantoccini::{Client, Locator};
use serde_json::Value;
use std::time::{Duration, Instant};
use webdriver::*;

/// The library's own render of `doc` at the test size.
fn render_frame(doc: &rig::Document) -> (render::Scene, render::Frame) {
    let mut doc = doc.clone();
    doc.render.width = SIZE.0;
    doc.render.height = SIZE.1;
    let scene = render::Scene::from_document(&doc).unwrap();
    let frame = render::render(&scene, &render::RenderOptions::default()).unwrap();
    (scene, frame)
}

fn layer<'a>(frame: &'a render::Frame, name: &str) -> &'a [glam::Vec3] {
    &frame.lights.iter().find(|l| l.name == name).unwrap().pixels
}

/// The text of the key light's `width_edge` in the page's state.
async fn width_edge(c: &Client) -> String {
    let v = c
        .execute(
            "const k = window.live.state.tables.light.find((l) => l.name === 'key');
             return k.values.width_edge.text;",
            vec![],
        )
        .await
        .unwrap();
    v.as_str().unwrap().to_string()
}

async fn wait_canvas(c: &Client, what: &str, want: &[u8]) {
    let start = Instant::now();
    loop {
        if canvas(c).await == want {
            return;
        }
        assert!(
            start.elapsed() < TIMEOUT,
            "timed out waiting for the image {what}"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

async fn wait_width_edge(c: &Client, want: &str) {
    let start = Instant::now();
    while width_edge(c).await != want {
        assert!(
            start.elapsed() < TIMEOUT,
            "timed out waiting for width_edge = {want}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

const SLIDER: &str =
    r#"input[type="range"][data-table="light"][data-name="key"][data-key="width_edge"]"#;
const ORIGINAL: &str = "width_edge = 0.1413880";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_page_relights_meters_and_saves() {
    let (_dir, scene) = fixture();
    let original = std::fs::read_to_string(&scene).unwrap();
    assert!(original.contains(ORIGINAL));
    let server = serve(&scene);
    let driver = start_driver();
    let c = browser(&driver, (1400, 900)).await;
    c.goto(&server.url()).await.unwrap();
    until(
        &c,
        "the first image and the panels",
        &format!(
            "return window.live.frames > 0 && document.querySelector('{}') !== null",
            SLIDER.replace('\'', "\\'")
        ),
    )
    .await;

    // The page shows the scene as the library renders it.
    let before_doc = rig::load(&scene).unwrap();
    let before = canvas(&c).await;
    assert_eq!(
        before,
        expected_rgba(&before_doc),
        "the page shows the scene's render"
    );

    // Move the key's width_edge slider (PageUp: a tenth of its range).
    let slider = c
        .find(Locator::Css(SLIDER))
        .await
        .expect("the key's width_edge slider");
    slider.send_keys("\u{E00E}").await.unwrap();
    let start = Instant::now();
    let value = loop {
        let v = width_edge(&c).await;
        if v != "0.1413880" {
            break v;
        }
        assert!(
            start.elapsed() < TIMEOUT,
            "the edit did not reach the document"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    let slider_value = c
        .find(Locator::Css(SLIDER))
        .await
        .unwrap()
        .prop("value")
        .await
        .unwrap()
        .unwrap();
    assert_eq!(
        value.parse::<f64>().unwrap(),
        slider_value.parse::<f64>().unwrap(),
        "the document has the slider's value"
    );
    assert!(
        value.parse::<f64>().unwrap() > 0.2,
        "PageUp moved the edge by a tenth of [0, 1]: {value}"
    );

    // The image is the library's render of the edited file, and it changed
    // only where the key lights.
    let edited_text = original.replace(ORIGINAL, &format!("width_edge = {value}"));
    let after_doc = rig::parse_str(&edited_text, Some(&scene)).unwrap();
    let after = expected_rgba(&after_doc);
    wait_canvas(&c, "after the edit", &after).await;
    let (_, before_frame) = render_frame(&before_doc);
    let (after_scene, after_frame) = render_frame(&after_doc);
    let (key_before, key_after) = (layer(&before_frame, "key"), layer(&after_frame, "key"));
    let mut changed = 0;
    for i in 0..key_after.len() {
        if before[4 * i..4 * i + 4] != after[4 * i..4 * i + 4] {
            changed += 1;
            assert!(
                key_before[i].max_element() > 0.0 || key_after[i].max_element() > 0.0,
                "pixel {i} changed where the key does not light"
            );
        }
    }
    assert!(
        changed > 20,
        "a wider soft edge changes the image ({changed} pixels changed)"
    );

    // Click the brightest pixel of the key's layer: the meter there.
    let (i, _) = key_after
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.length().total_cmp(&b.1.length()))
        .unwrap();
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let (px, py) = (i % w, i / w);
    let image = c.find(Locator::Id("image")).await.unwrap();
    // The canvas is shown scaled: offsets from its centre in CSS pixels.
    let shown = c
        .execute(
            "const c = document.getElementById('image'); return [c.clientWidth, c.clientHeight];",
            vec![],
        )
        .await
        .unwrap();
    let (cw, ch) = (shown[0].as_f64().unwrap(), shown[1].as_f64().unwrap());
    let click = MouseActions::new("mouse".into())
        .then(PointerAction::MoveToElement {
            element: image,
            duration: None,
            x: ((px as f64 + 0.5) * cw / w as f64 - cw / 2.0).round(),
            y: ((py as f64 + 0.5) * ch / h as f64 - ch / 2.0).round(),
        })
        .then(PointerAction::Down {
            button: MOUSE_BUTTON_LEFT,
        })
        .then(PointerAction::Up {
            button: MOUSE_BUTTON_LEFT,
        });
    c.perform_actions(click).await.unwrap();
    let m = until(
        &c,
        "the meter",
        "return window.live.meter && window.live.meter.point && window.live.meter",
    )
    .await;
    let (mx, my) = (
        m["pixel"][0].as_u64().unwrap() as usize,
        m["pixel"][1].as_u64().unwrap() as usize,
    );
    assert!(
        mx.abs_diff(px) <= 1 && my.abs_diff(py) <= 1,
        "clicked ({px}, {py}), metered ({mx}, {my})"
    );
    // The light's own probe at that pixel's surface point.
    let j = my * w + mx;
    let camera = render::Camera::new(after_scene.camera(), SIZE.0, SIZE.1).unwrap();
    let ray = camera.ray(mx as f32 + 0.5, my as f32 + 0.5);
    let p = ray.origin + ray.direction * after_frame.depth[j];
    let key = after_scene
        .lights()
        .iter()
        .find(|l| l.name == "key")
        .unwrap();
    let probe = key.probe_with(
        p,
        &after_scene.occluder().with_normal(after_frame.normal[j]),
    );
    let got = m["lights"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "key")
        .expect("the key in the meter");
    let close = |v: &Value, x: f32| (v.as_f64().unwrap() - f64::from(x)).abs() < 1e-6;
    assert!(
        close(&got["factors"]["shape"], probe.factors.shape),
        "{got}"
    );
    assert!(
        close(&got["factors"]["falloff"], probe.factors.falloff),
        "{got}"
    );
    assert!(
        close(&got["factors"]["cutoff"], probe.factors.cutoff),
        "{got}"
    );
    for k in 0..3 {
        assert!(close(&got["color"][k], probe.color[k]), "{got}");
        assert!(
            close(&got["layer"][k], layer(&after_frame, "key")[j][k]),
            "{got}"
        );
    }
    assert!(
        probe.factors.shape > 0.0,
        "the key lights the clicked pixel"
    );
    // The meter's table shows it.
    let cell = c
        .find(Locator::Css(
            r#"#meter td[data-light="key"][data-factor="shape"]"#,
        ))
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_eq!(cell, format!("{:.4}", probe.factors.shape));

    // Undo and redo on the page.
    c.find(Locator::Id("undo"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_width_edge(&c, "0.1413880").await;
    wait_canvas(&c, "after undo", &before).await;
    c.find(Locator::Id("redo"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    wait_width_edge(&c, &value).await;
    wait_canvas(&c, "after redo", &after).await;

    // Save: the .rig on disk has the new value, and nothing else changed
    // (its comments intact).
    assert_eq!(
        std::fs::read_to_string(&scene).unwrap(),
        original,
        "nothing written before Save"
    );
    c.find(Locator::Id("save"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let start = Instant::now();
    while std::fs::read_to_string(&scene).unwrap() == original {
        assert!(start.elapsed() < TIMEOUT, "Save wrote nothing");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let saved = std::fs::read_to_string(&scene).unwrap();
    assert_eq!(saved, edited_text, "only the edited value changed");
    assert!(saved.contains(COMMENT) && saved.contains("intensity = 12.095775     # 38 W/sr / pi"));
    let reread = rig::load(&scene).unwrap();
    let shape = reread
        .lights
        .iter()
        .find(|l| l.name == "key")
        .unwrap()
        .params
        .shape
        .unwrap();
    assert_eq!(shape.edges.left, value.parse::<f32>().unwrap());

    if let Ok(path) = std::env::var("LIGHTRIG_LIVE_SCREENSHOT") {
        std::fs::write(path, c.screenshot().await.unwrap()).unwrap();
    }
    c.close().await.unwrap();
    drop(driver);
    server.stop();
}
