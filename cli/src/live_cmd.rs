//! `lightrig live`: serve a page that relights a scene as its keys are
//! edited (the `lightrig-live` crate does the work).

use crate::diagnostic::rig_report;
use miette::{miette, Result};
use std::net::IpAddr;
use std::path::PathBuf;

/// Arguments of `lightrig live`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
The page (plain HTML, CSS and JavaScript built into the binary):
  - the image, relit after every edit, with the time each update took;
  - a panel per light, its controls grouped as Barzel's paper groups them
    (selection, placement, shape, cuton/cutoff, dropoff, direction,
    properties, shadows, textures, blockers, fog): a slider or field for
    every key of docs/rig-format.md, with its range and default, and the
    light's blockers, shadows and textures inside it;
  - on/off (the light's `enabled` key), solo, and a light's layer alone
    (view only: the file does not change); the exposure of the view;
  - click the image: the light meter at that pixel (each light's share of
    the pixel and every factor there, as `lightrig probe` reports);
  - Outline: where the light's outer and inner shape meet the surfaces;
  - Save (Ctrl+S) writes the edits into the .rig file, comments and
    layout kept; Undo (Ctrl+Z) and Redo (Ctrl+Shift+Z).
The files are watched: save the .rig in an editor and the page updates; a
file saved broken shows its error (file, line, key) over the last good
image. Two tabs may edit at once: their edits apply in order.

Examples:
  lightrig live examples/fig02.rig
  lightrig live examples/fig11.rig --port 8080 --width 960 --height 540
  lightrig live shot.rig --bind 0.0.0.0      # reachable from other machines

Stop it with Ctrl-C.")]
pub struct LiveArgs {
    /// The .rig scene to light.
    #[arg(value_name = "SCENE.rig")]
    pub scene: PathBuf,
    /// The port to serve on (0: any free port; the URL printed says which).
    #[arg(long, default_value_t = 8017)]
    pub port: u16,
    /// The address to listen on. Only 127.0.0.1 (this machine) unless you
    /// give another: the page can edit your files.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1")]
    pub bind: IpAddr,
    /// Render at this width (pixels) instead of the scene's [render] width.
    #[arg(long, value_name = "W", requires = "height", value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub width: Option<u32>,
    /// Render at this height (pixels) instead of the scene's [render] height.
    #[arg(long, value_name = "H", requires = "width", value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub height: Option<u32>,
    /// Render threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// Runs the server until Ctrl-C.
pub fn run(args: LiveArgs) -> Result<()> {
    let options = live::Options {
        scene: args.scene.clone(),
        bind: args.bind,
        port: args.port,
        size: args.width.zip(args.height),
        threads: args.threads,
        ctrl_c: true,
    };
    let server = live::start(&options).map_err(|e| match e {
        live::StartError::Document(e) => rig_report(e),
        live::StartError::Io(e) if e.kind() == std::io::ErrorKind::AddrInUse => miette!(
            help = "give another `--port N`, or `--port 0` for any free port",
            "cannot serve on {}:{}: the port is in use",
            args.bind,
            args.port
        ),
        other => miette!("{}: {other}", args.scene.display()),
    })?;
    println!(
        "lightrig live: {} at {}",
        args.scene.display(),
        server.url()
    );
    println!("press Ctrl-C to stop");
    server.wait();
    println!("stopped");
    Ok(())
}
