//! The `lightrig` command: render, probe, check and light `.rig` scenes.

mod check;
mod diagnostic;
mod live_cmd;
mod probe;
mod render_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// lightrig — cinematographic lights after Barzel, "Lighting Controls for
/// Computer Cinematography" (Pixar, 1997).
#[derive(Parser, Debug)]
#[command(name = "lightrig", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a .rig scene to a multi-layer EXR (and optionally a PNG).
    Render(render_cmd::RenderArgs),
    /// A light meter: what each light delivers at points in space.
    Probe(probe::ProbeArgs),
    /// Read a scene as `render` would (includes, meshes, textures, shadow
    /// maps, every light) and report it, without rendering.
    Check(check::CheckArgs),
    /// Light a scene interactively: serve a page that relights it as its
    /// keys are edited, and saves the edits back to the .rig.
    Live(live_cmd::LiveArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render_cmd::run(args),
        Command::Probe(args) => probe::run(args),
        Command::Check(args) => check::run(args),
        Command::Live(args) => live_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(report) => {
            eprintln!("{report:?}");
            ExitCode::FAILURE
        }
    }
}
