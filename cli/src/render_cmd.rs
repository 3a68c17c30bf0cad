//! `lightrig render` (being written).

/// Arguments of `lightrig render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// The scene.
    pub scene: std::path::PathBuf,
}

/// Runs the render.
pub fn run(_args: RenderArgs) -> miette::Result<()> {
    Err(miette::miette!("render is not implemented yet"))
}
