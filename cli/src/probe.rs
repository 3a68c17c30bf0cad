//! `lightrig probe` (being written).

/// Arguments of `lightrig probe`.
#[derive(clap::Args, Debug)]
pub struct ProbeArgs {
    /// The scene.
    pub scene: std::path::PathBuf,
}

/// Runs the probe.
pub fn run(_args: ProbeArgs) -> miette::Result<()> {
    Err(miette::miette!("probe is not implemented yet"))
}
