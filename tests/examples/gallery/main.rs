//! The gallery's images (issue 8): the paper's diagram figures, the
//! labelled contact sheet, and docs/gallery.md. `docs/gallery.sh` renders
//! the scenes with the `lightrig` binary and then runs `finish`.
//!
//! ```sh
//! cargo run -p tests --example gallery -- diagrams DIR    # figNN-diagram.png
//! cargo run -p tests --example gallery -- contact DIR     # DIR/contact.png
//! cargo run -p tests --example gallery -- markdown DIR OUT.md
//! cargo run -p tests --example gallery -- finish DIR OUT.md
//! ```
//!
//! `finish` does all three, after re-encoding the renders (`figNN.png`)
//! losslessly at the best deflate level.
//!
//! The diagrams (Figs. 4, 8, 19, 21, 22, 23) are drawn from the project's
//! code: superellipse curves from `superellipse::ray_param`, a light's
//! nested pyramids and its radial and parallel rays from `lightrig::Light`
//! probed on a grid, the beam and distance falloff from the `falloff`
//! crate, the mattes from `examples/textures/`. Text uses a 5 × 7 bitmap
//! font of our own (`draw.rs`).

mod diagrams;
mod draw;
mod sheet;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

/// Writes `image` as a PNG with the best (slowest) deflate level: the
/// committed images stay small.
pub fn save_png(image: &image::DynamicImage, path: &Path) -> Result<()> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Best, FilterType::Adaptive)
        .write_image(
            image.as_bytes(),
            image.width(),
            image.height(),
            image.color().into(),
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

fn write_diagrams(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)?;
    for d in &diagrams::DIAGRAMS {
        let image = (d.draw)(&examples_dir())?;
        let path = dir.join(format!("fig{:02}-diagram.png", d.figure));
        save_png(&image.into(), &path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Re-encodes every render (`figNN.png`) in `dir` losslessly at the best
/// deflate level (the renderer writes PNGs fast, about twice the size).
fn recompress(dir: &Path) -> Result<()> {
    for item in std::fs::read_dir(dir)? {
        let path = item?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with("fig") && name.ends_with(".png") && !name.contains("-diagram") {
            let image = image::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            save_png(&image, &path)?;
        }
    }
    Ok(())
}

fn run(args: &[String]) -> Result<()> {
    let usage =
        "usage: gallery diagrams DIR | contact DIR | markdown DIR OUT.md | finish DIR OUT.md";
    let dir = |i: usize| args.get(i).map(PathBuf::from).ok_or(usage);
    match args.first().map(String::as_str) {
        Some("diagrams") => write_diagrams(&dir(1)?),
        Some("contact") => {
            println!("wrote {}", sheet::contact(&dir(1)?)?.display());
            Ok(())
        }
        Some("markdown") => sheet::markdown(&dir(1)?, &examples_dir(), &dir(2)?),
        Some("finish") => {
            let (gallery, md) = (dir(1)?, dir(2)?);
            recompress(&gallery)?;
            write_diagrams(&gallery)?;
            println!("wrote {}", sheet::contact(&gallery)?.display());
            sheet::markdown(&gallery, &examples_dir(), &md)?;
            println!("wrote {}", md.display());
            Ok(())
        }
        _ => Err(usage.into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gallery: {e}");
            ExitCode::FAILURE
        }
    }
}
