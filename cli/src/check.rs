//! `lightrig check`: reads a scene the way `render` does — the `.rig` file
//! and its includes, every mesh, texture and shadow map, every light
//! compiled — for every frame it renders, and reports what it found without
//! rendering a pixel. A quick test before sending a shot to the farm.

use crate::diagnostic::rig_report;
use miette::{miette, Result};
use std::path::PathBuf;

/// Arguments of `lightrig check`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  lightrig check examples/fig11.rig
  lightrig check examples/plates/plate6.rig --all-frames

Exits 0 when the scene renders, 1 with the error (file, line, column and
key) when it does not.")]
pub struct CheckArgs {
    /// The .rig scene to check.
    #[arg(value_name = "SCENE.rig")]
    pub scene: PathBuf,
    /// Check every frame of `[render] frames` (default: the first frame
    /// only; animated values are validated at each frame read).
    #[arg(long)]
    pub all_frames: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the check.
pub fn run(args: CheckArgs) -> Result<()> {
    let sequence = rig::Sequence::load(&args.scene).map_err(rig_report)?;
    let frames: Vec<f32> = match (args.all_frames, sequence.frames()) {
        (true, Some(range)) => range.iter().map(|f| f as f32).collect(),
        _ => vec![sequence.default_frame()],
    };
    for &frame in &frames {
        let doc = sequence.document(frame).map_err(rig_report)?;
        let scene = render::Scene::from_document(&doc).map_err(|e| miette!("{e}"))?;
        if args.quiet {
            continue;
        }
        let stats = scene.stats();
        let maps = scene.shadows().maps.iter().flatten().count();
        let names: Vec<&str> = scene.lights().iter().map(|l| l.name.as_str()).collect();
        println!(
            "{}: frame {frame}: {}x{} at {} spp; {} object(s), {} triangles; {} light(s) [{}]; \
             {} shadow(s) ({} map(s) built in {:.3} s); {} texture(s); fog {}",
            args.scene.display(),
            doc.render.width,
            doc.render.height,
            doc.render.spp,
            doc.objects.len(),
            stats.triangles,
            names.len(),
            names.join(", "),
            doc.shadows.len(),
            maps,
            stats.shadow_pass.as_secs_f64(),
            doc.textures.len(),
            if doc.fog.is_some() { "on" } else { "off" },
        );
    }
    Ok(())
}
