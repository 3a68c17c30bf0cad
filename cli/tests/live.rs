//! `lightrig live` as a command: it teaches with --help, prints its URL,
//! serves the page, refuses a broken scene with file, line and key, and
//! stops cleanly on Ctrl-C (SIGINT).

mod common;

use common::lightrig;
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scene(dir: &std::path::Path, extra: &str) -> std::path::PathBuf {
    let path = dir.join("shot.rig");
    std::fs::write(
        &path,
        format!(
            "[render]\nwidth = 32\nheight = 18\nspp = 1\n\n[[light]]\nname = \"key\"\nfrom = [0, 4, 0]\n{extra}\n\n\
             [[object]]\nname = \"floor\"\nprimitive = \"plane\"\nsize = 10\n"
        ),
    )
    .unwrap();
    path
}

#[test]
fn help_teaches_what_it_serves() {
    let (ok, out, _) = lightrig(&["live", "--help"]);
    assert!(ok);
    for needle in [
        "--port",
        "--bind",
        "--width",
        "--height",
        "light meter",
        "Save",
        "Ctrl-C",
        "lightrig live examples/fig02.rig",
    ] {
        assert!(out.contains(needle), "--help lacks {needle:?}:\n{out}");
    }
}

#[test]
fn a_broken_scene_is_refused_with_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene(dir.path(), "width_edge = -1");
    let (ok, _, err) = lightrig(&["live", path.to_str().unwrap(), "--port", "0"]);
    assert!(!ok);
    assert!(
        err.contains("shot.rig:9:14") && err.contains("width_edge"),
        "{err}"
    );
}

#[test]
fn it_prints_its_url_serves_and_stops_on_ctrl_c() {
    let dir = tempfile::tempdir().unwrap();
    let path = scene(dir.path(), "");
    let mut child = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .args([
            "live",
            path.to_str().unwrap(),
            "--port",
            "0",
            "--width",
            "16",
            "--height",
            "9",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let url = first.split_whitespace().last().unwrap().to_string();
    assert!(
        url.starts_with("http://127.0.0.1:") && url.ends_with('/'),
        "{first}"
    );
    let addr = url.trim_start_matches("http://").trim_end_matches('/');
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    write!(
        s,
        "GET / HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut page = String::new();
    s.read_to_string(&mut page).unwrap();
    assert!(
        page.starts_with("HTTP/1.1 200") && page.contains("lightrig live"),
        "{page}"
    );
    // Ctrl-C.
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "lightrig live did not stop on SIGINT"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{status}");
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    assert!(rest.iter().any(|l| l == "stopped"), "{rest:?}");
}
