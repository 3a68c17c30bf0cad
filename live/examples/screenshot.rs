//! A screenshot of the live page, as the README shows it: the scene served
//! at a size, the light meter at a pixel, a light's outline on, taken with
//! headless chromium through chromedriver.
//!
//! ```text
//! cargo run -p lightrig-live --example screenshot -- \
//!     examples/fig02.rig docs/images/live.png [WIDTH HEIGHT [LIGHT [X Y]]]
//! ```
//!
//! Needs Debian's `chromium` and `chromium-driver`.

#[path = "../tests/common/webdriver.rs"]
mod webdriver;

use fantoccini::actions::{InputSource, MouseActions, PointerAction, MOUSE_BUTTON_LEFT};
use fantoccini::Locator;
use std::path::PathBuf;
use webdriver::*;

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: screenshot SCENE.rig OUT.png [WIDTH HEIGHT [LIGHT [X Y]]]";
    let scene = PathBuf::from(args.first().expect(usage));
    let out = PathBuf::from(args.get(1).expect(usage));
    let num = |i: usize, d: u32| args.get(i).map_or(d, |s| s.parse().expect(usage));
    let (w, h) = (num(2, 640), num(3, 480));
    let light = args.get(4).cloned().unwrap_or_else(|| "key".into());
    let (x, y) = (num(5, w * 3 / 4), num(6, h * 7 / 10));

    let mut options = lightrig_live::Options::new(&scene);
    options.size = Some((w, h));
    let server = lightrig_live::start(&options).expect("the server starts");
    let driver = start_driver();
    let c = browser(&driver, (1500, 980)).await;
    c.goto(&server.url()).await.unwrap();
    until(
        &c,
        "the image",
        "return window.live.frames > 0 && window.live.state",
    )
    .await;
    // The meter at a pixel.
    let image = c.find(Locator::Id("image")).await.unwrap();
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
            x: ((f64::from(x) + 0.5) * cw / f64::from(w) - cw / 2.0).round(),
            y: ((f64::from(y) + 0.5) * ch / f64::from(h) - ch / 2.0).round(),
        })
        .then(PointerAction::Down {
            button: MOUSE_BUTTON_LEFT,
        })
        .then(PointerAction::Up {
            button: MOUSE_BUTTON_LEFT,
        });
    c.perform_actions(click).await.unwrap();
    until(
        &c,
        "the meter",
        "return window.live.meter && window.live.meter.point",
    )
    .await;
    // The light's outline.
    let sel = format!(r#"button[data-role="outline"][data-light="{light}"]"#);
    let frames = c
        .execute("return window.live.frames", vec![])
        .await
        .unwrap();
    c.find(Locator::Css(&sel))
        .await
        .expect("the light's Outline button")
        .click()
        .await
        .unwrap();
    until(
        &c,
        "the outline",
        &format!("return window.live.frames > {frames}"),
    )
    .await;
    tokio::time::sleep(std::time::Duration::from_millis(300)).await;
    std::fs::write(&out, c.screenshot().await.unwrap()).unwrap();
    println!("wrote {}", out.display());
    c.close().await.unwrap();
    drop(driver);
    server.stop();
}
