//! The server without a browser: its files, hostile messages, edits from
//! two pages, files changed on disk, saving.

mod common;

use common::*;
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
