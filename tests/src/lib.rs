//! Workspace-level integration tests and the paper's figures as scenes.
//!
//! The tests live in `tests/tests/`: `figures.rs` and `figures_textures.rs`
//! render every `examples/figNN.rig` at low resolution and assert what the
//! figure demonstrates against the figure it is "the same as" (Barzel 1997,
//! Figs. 1–23); `plates.rs` does the same for the *Toy Story* plates of
//! section 4. `cargo run -p tests --example gallery` draws the diagrams and
//! the contact sheet of `docs/gallery.sh`.
//!
//! This library only locates the shipped scenes for them.
//!
//! # Example
//! ```
//! let fig02 = tests::example("fig02.rig");
//! assert!(fig02.is_file());
//! assert_eq!(tests::figures().len(), 23);
//! ```
#![deny(missing_docs)]

use std::path::PathBuf;

/// The path of a file under the repository's `examples/` folder (no check
/// that it exists).
#[must_use]
pub fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("examples")
        .join(name)
}

/// Every figure scene shipped, `examples/fig01.rig` … `fig23.rig`, in
/// order.
#[must_use]
pub fn figures() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(example(""))
        .map(|dir| {
            dir.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("fig") && n.ends_with(".rig"))
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}
