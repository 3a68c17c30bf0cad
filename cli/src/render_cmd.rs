//! `lightrig render`: read a `.rig` scene, render it, write the EXR (and
//! optionally a PNG), print a one-line summary.

use miette::miette;
use render::{RenderOptions, Window};
use rig::anim::{frame_path, has_frame_pattern};
use rig::FrameRange;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `lightrig render`. Values given here override the scene's
/// `[render]` table.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Frames:
  A scene with keyed values renders the frames of its `[render] frames`
  (else frame 1); --frame or --frames override that. Each frame is read
  and rendered on its own, with nothing carried from one to the next, so
  a farm may split a shot into any frame ranges (and --crop splits a frame).
  Several frames need a frame number in the output names: each run of `#`
  is the frame zero-padded to the run's length (out.####.exr at frame 7 is
  out.0007.exr); `%d` and `%04d` work too.

Examples:
  lightrig render examples/fig02.rig -o fig02.exr --png fig02.png
  lightrig render shot.rig -o shot.exr --frame 12
  lightrig render shot.rig -o shot.####.exr --png shot.####.png --frames 1-48
  lightrig render shot.rig -o shot.%04d.exr --frames 1-48:4    # 1, 5, ..., 45
  lightrig render shot.rig -o shot.####.exr                     # [render] frames
  lightrig render shot.rig -o tile.exr --crop 0,0,320,180 --frame 7
  lightrig render shot.rig -o small.exr --half --exr-compression piz
")]
pub struct RenderArgs {
    /// The .rig scene to render (mesh paths in it are relative to its folder).
    #[arg(value_name = "SCENE.rig")]
    pub scene: PathBuf,

    /// The multi-layer OpenEXR to write: the beauty as R G B A, one layer
    /// per light (`key.R key.G key.B`, ...; a light's layer includes its
    /// fog, and the layers sum to the beauty), Z, N.X N.Y N.Z, id,
    /// ultraviolet and, with fog, `fog.R fog.G fog.B` (the fog alone).
    /// Every channel is a 32-bit float (see --half). Written to a temporary
    /// file and renamed, so a failed render leaves an earlier file intact. A frame-number pattern
    /// (`out.####.exr`, `out.%04d.exr`) is replaced by each frame; it is
    /// required when several frames are rendered.
    #[arg(short, long, value_name = "OUT.exr")]
    pub output: PathBuf,

    /// Also write an 8-bit sRGB PNG of the beauty (of the crop alone with
    /// --crop); a frame-number pattern as for --output. [default: no PNG]
    #[arg(long, value_name = "OUT.png")]
    pub png: Option<PathBuf>,

    /// Render only frame N (a whole number, may be negative), overriding
    /// the scene's `[render] frames`.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        conflicts_with = "frames"
    )]
    pub frame: Option<i64>,

    /// Render the frames START-END (inclusive) or every STEP-th of them,
    /// START-END:STEP (`1-48:4` is 1, 5, ..., 45), overriding the scene's
    /// `[render] frames`. [default: the scene's `[render] frames`, else
    /// frame 1]
    #[arg(long, value_name = "START-END[:STEP]", allow_hyphen_values = true, value_parser = parse_frames)]
    pub frames: Option<FrameRange>,

    /// Image width in pixels, 1 to 16384. [default: the scene's
    /// `[render] width`, else 640]
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,

    /// Image height in pixels, 1 to 16384 (and at most 2^26 pixels in all).
    /// [default: the scene's `[render] height`, else 360]
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,

    /// Samples per pixel, 1 to 4096, stratified. [default: the scene's
    /// `[render] spp`, else 4]
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,

    /// Render threads, at most 1024; 0 means one per core. The image is the same at any
    /// thread count.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,

    /// Render only the pixels X0 <= x < X1, Y0 <= y < Y1 of the full image
    /// (row 0 at the top). The EXR keeps the full image as its display
    /// window with the crop as its data window; the PNG holds the crop
    /// alone. [default: the whole image]
    #[arg(long, value_name = "X0,Y0,X1,Y1", value_parser = parse_crop)]
    pub crop: Option<Window>,

    /// How camera rays find the surface they see: `raster` projects the
    /// triangles into each tile and confirms every sample's triangle with
    /// the exact ray/triangle test (camera visibility 2-3 times cheaper,
    /// whole renders about 1.1-1.2x faster; the same hits except where two
    /// surfaces touch), `trace` sends every camera ray through the BVH, in
    /// packets of 16 neighbouring samples (the reference). Shadows, fog
    /// and everything else
    /// are the same either way. Overrides the scene's `[render] visibility`.
    /// [default: the scene's `[render] visibility`, itself raster by default]
    #[arg(long, value_enum, value_name = "MODE")]
    pub visibility: Option<VisibilityArg>,

    /// Where the lights are evaluated: `sample` shades every camera sample
    /// (the reference), `pixel` shades once per surface per pixel
    /// (RenderMan's shading rate 1: the samples of a pixel that see one
    /// surface share one shading point, while edges and silhouettes stay
    /// anti-aliased by every sample). `pixel` makes high sample counts
    /// cheap: at 16 spp the lights run about once per pixel instead of 16
    /// times. Overrides the scene's `[render] shading`.
    /// [default: the scene's `[render] shading`, itself sample by default]
    #[arg(long, value_enum, value_name = "MODE")]
    pub shading: Option<ShadingArg>,

    /// How the EXR's scanlines are compressed, all lossless: `zip` gives
    /// the smallest files; `rle` writes about twice as fast at about twice
    /// the size, `none` a little faster still at 3 times (1920x1080, 3
    /// lights and fog: 63, 138 and 182 MB; with --half 24, 57 and 112 MB).
    /// Writing a ZIP EXR can take longer than the render itself; the
    /// summary line shows both.
    #[arg(long, value_enum, value_name = "CODEC", default_value = "zip")]
    pub exr_compression: CompressionArg,

    /// Write the light layers, fog.*, Z, N.* and ultraviolet as 16-bit half
    /// floats, for EXRs less than half the size (zip: 24 instead of 63 MB
    /// at 1920x1080 with 3 lights and fog). Half floats keep about 3
    /// significant digits and cannot hold values above 65504: a light that
    /// bright becomes infinite in its layer, and the layers then sum to
    /// the beauty only to about 1e-3. The beauty (R G B A) and id stay
    /// 32-bit. [default: every channel 32-bit]
    #[arg(long)]
    pub half: bool,

    /// No progress bar and no summary line. (The progress bar is also off
    /// when stderr is not a terminal.)
    #[arg(short, long)]
    pub quiet: bool,
}

/// `--exr-compression` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CompressionArg {
    /// ZIP: the smallest files, the slowest to write.
    Zip,
    /// Run-length: about 2x faster to write than ZIP, about twice the size.
    Rle,
    /// PIZ: slower than ZIP, and larger on rendered images.
    Piz,
    /// None: the fastest to write, 3x ZIP's size.
    None,
}

impl From<CompressionArg> for render::ExrCompression {
    fn from(c: CompressionArg) -> Self {
        match c {
            CompressionArg::Zip => render::ExrCompression::Zip,
            CompressionArg::Rle => render::ExrCompression::Rle,
            CompressionArg::Piz => render::ExrCompression::Piz,
            CompressionArg::None => render::ExrCompression::Uncompressed,
        }
    }
}

/// `--visibility` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum VisibilityArg {
    /// Rasterize per tile, confirm by the exact test.
    Raster,
    /// Trace every camera ray through the BVH.
    Trace,
}

impl From<VisibilityArg> for render::Visibility {
    fn from(v: VisibilityArg) -> Self {
        match v {
            VisibilityArg::Raster => render::Visibility::Raster,
            VisibilityArg::Trace => render::Visibility::Trace,
        }
    }
}

/// `--shading` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ShadingArg {
    /// Every camera sample is its own shading point.
    Sample,
    /// One shading point per surface per pixel.
    Pixel,
}

impl From<ShadingArg> for render::Shading {
    fn from(v: ShadingArg) -> Self {
        match v {
            ShadingArg::Sample => render::Shading::Sample,
            ShadingArg::Pixel => render::Shading::Pixel,
        }
    }
}

/// Parses a frame range, `START-END[:STEP]` or `N`.
fn parse_frames(s: &str) -> Result<FrameRange, String> {
    FrameRange::parse(s).map_err(|e| e.message().to_string())
}

/// Parses `X0,Y0,X1,Y1`.
fn parse_crop(s: &str) -> Result<Window, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<u32>()
                .map_err(|_| format!("`{p}` is not a pixel coordinate (expected X0,Y0,X1,Y1)"))
        })
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x0, y0, x1, y1] if x0 < x1 && y0 < y1 => Ok(Window { x0, y0, x1, y1 }),
        [_, _, _, _] => Err("the window is empty (need X0 < X1 and Y0 < Y1)".into()),
        _ => Err(format!(
            "expected four numbers X0,Y0,X1,Y1, got {}",
            v.len()
        )),
    }
}

/// Runs the render: every frame asked for, each on its own.
pub fn run(args: RenderArgs) -> miette::Result<()> {
    let sequence = rig::Sequence::load(&args.scene).map_err(crate::diagnostic::rig_report)?;
    let range = match (args.frame, args.frames) {
        (Some(f), _) => {
            Some(FrameRange::single(f).map_err(|e| miette!("--frame: {}", e.message()))?)
        }
        (None, Some(r)) => Some(r),
        (None, None) => sequence.frames(),
    };
    let frames: Vec<i64> = match range {
        Some(r) => r.iter().collect(),
        None => vec![rig::DEFAULT_FRAME as i64],
    };
    if frames.len() > 1 {
        for (flag, path) in [("-o", Some(&args.output)), ("--png", args.png.as_ref())] {
            if let Some(path) = path.filter(|p| !has_frame_pattern(p)) {
                return Err(miette!(
                    help = format!(
                        "add `####` (or `%04d`) where the frame number goes, e.g. `{}`",
                        with_pattern(path).display()
                    ),
                    "{} frames ({}) would all be written to `{}` ({flag})",
                    frames.len(),
                    range.map_or_else(String::new, |r| r.to_string()),
                    path.display(),
                ));
            }
        }
    }
    // A frame-numbered summary whenever the shot is animated or a frame was
    // chosen; the plain one for a still.
    let numbered = range.is_some();
    for (i, &frame) in frames.iter().enumerate() {
        let label = numbered.then(|| format!("frame {frame} ({}/{}): ", i + 1, frames.len()));
        render_frame(&args, &sequence, frame, label.as_deref().unwrap_or(""))?;
    }
    Ok(())
}

/// `path` with `.####` before its extension: the name suggested when a
/// sequence needs a pattern.
fn with_pattern(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let name = match path.extension() {
        Some(ext) => format!("{stem}.####.{}", ext.to_string_lossy()),
        None => format!("{stem}.####"),
    };
    path.with_file_name(name)
}

/// Reads, renders and writes one frame, independently of any other: the
/// document of that frame, the scene built from it, the files named for it.
fn render_frame(
    args: &RenderArgs,
    sequence: &rig::Sequence,
    frame_number: i64,
    label: &str,
) -> miette::Result<()> {
    let wall = Instant::now();
    // Frames of a range are within ±2^24: exact as f32.
    let mut doc = sequence
        .document(frame_number as f32)
        .map_err(crate::diagnostic::rig_report)?;
    let output = frame_path(&args.output, frame_number);
    if let Some(w) = args.width {
        doc.render.width = w;
    }
    if let Some(h) = args.height {
        doc.render.height = h;
    }
    if let Some(spp) = args.spp {
        doc.render.spp = spp;
    }
    if let Some(v) = args.visibility {
        doc.render.visibility = v.into();
    }
    if let Some(v) = args.shading {
        doc.render.shading = v.into();
    }

    let scene = render::Scene::from_document(&doc).map_err(|e| miette!("{e}"))?;
    let options = RenderOptions {
        threads: args.threads,
        crop: args.crop,
        progress: !args.quiet && std::io::stderr().is_terminal(),
    };
    let frame = render::render(&scene, &options).map_err(|e| miette!("{e}"))?;
    let writing = Instant::now();
    let exr = render::ExrOptions {
        compression: args.exr_compression.into(),
        half: args.half,
    };
    render::write_exr_with(&frame, &output, exr).map_err(|e| miette!("{e}"))?;
    if let Some(png) = &args.png {
        render::write_png(&frame, &frame_path(png, frame_number)).map_err(|e| miette!("{e}"))?;
    }
    let writing = writing.elapsed();

    if !args.quiet {
        let s = scene.stats();
        let r = frame.stats;
        let w = frame.window;
        let crop = if (w.width(), w.height()) == (frame.width, frame.height) {
            String::new()
        } else {
            format!(" (crop {},{},{},{})", w.x0, w.y0, w.x1, w.y1)
        };
        // Render time as DECISIONS.md counts it: the shadow-map pass plus
        // the tiles (first ray to last pixel), without file writing.
        let shadows = if s.shadow_pass < std::time::Duration::from_micros(500) {
            String::new()
        } else {
            format!(" (shadow pass {:.3} s)", s.shadow_pass.as_secs_f64())
        };
        let setup = if r.visibility_setup < std::time::Duration::from_micros(500) {
            String::new()
        } else {
            format!(" (raster set-up {:.3} s)", r.visibility_setup.as_secs_f64())
        };
        eprintln!(
            "{label}{}x{}{crop}, {} spp, {} lights, {} triangles, BVH {:.1} ms, render {:.3} s{shadows}{setup} on {} threads, {:.2} M camera rays/s ({:.1} % through the BVH), {:.2} shading points per pixel, writing {:.3} s, total {:.3} s -> {}",
            frame.width,
            frame.height,
            r.spp,
            frame.lights.len(),
            s.triangles,
            s.bvh_build.as_secs_f64() * 1e3,
            (r.time + s.shadow_pass).as_secs_f64(),
            r.threads,
            r.rays_per_second() / 1e6,
            100.0 * r.bvh_camera_rays as f64 / r.camera_rays.max(1) as f64,
            r.shading_points as f64 / frame.window.pixels().max(1) as f64,
            writing.as_secs_f64(),
            wall.elapsed().as_secs_f64(),
            output.display(),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn fig02() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig02.rig")
    }

    fn args(scene: PathBuf, output: PathBuf) -> RenderArgs {
        RenderArgs {
            scene,
            output,
            png: None,
            width: Some(32),
            height: Some(24),
            spp: Some(1),
            threads: 1,
            crop: None,
            visibility: None,
            shading: None,
            exr_compression: CompressionArg::Zip,
            half: false,
            quiet: true,
            frame: None,
            frames: None,
        }
    }

    #[test]
    fn crop_parsing() {
        assert_eq!(
            parse_crop("1, 2,30,40"),
            Ok(Window {
                x0: 1,
                y0: 2,
                x1: 30,
                y1: 40
            })
        );
        assert!(parse_crop("5,5,5,9").is_err());
        assert!(parse_crop("1,2,3").is_err());
        assert!(parse_crop("a,b,c,d").is_err());
    }

    #[test]
    fn renders_the_shipped_example_with_overrides_and_a_cropped_png() {
        let dir = tempfile::tempdir().unwrap();
        let exr = dir.path().join("fig02.exr");
        let png = dir.path().join("fig02.png");
        let mut a = args(fig02(), exr.clone());
        a.png = Some(png.clone());
        a.crop = Some(Window {
            x0: 4,
            y0: 2,
            x1: 20,
            y1: 12,
        });
        run(a).unwrap();
        assert!(std::fs::metadata(&exr).unwrap().len() > 0);
        let header = std::fs::read(&png).unwrap();
        // PNG signature, then IHDR: width 16, height 10.
        assert_eq!(&header[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(u32::from_be_bytes(header[16..20].try_into().unwrap()), 16);
        assert_eq!(u32::from_be_bytes(header[20..24].try_into().unwrap()), 10);
    }

    #[test]
    fn errors_name_the_problem_and_leave_earlier_files_alone() {
        let dir = tempfile::tempdir().unwrap();
        let exr = dir.path().join("old.exr");
        std::fs::write(&exr, b"old").unwrap();

        let mut a = args(fig02(), exr.clone());
        a.crop = Some(Window {
            x0: 0,
            y0: 0,
            x1: 64,
            y1: 8,
        });
        let e = format!("{:?}", run(a).unwrap_err());
        assert!(e.contains("crop") && e.contains("leaves the image"), "{e}");

        let mut a = args(fig02(), exr.clone());
        a.width = Some(0);
        let e = format!("{:?}", run(a).unwrap_err());
        assert!(e.contains("render.width"), "{e}");

        let e = format!(
            "{:?}",
            run(args(fig02(), dir.path().join("no/dir/x.exr"))).unwrap_err()
        );
        assert!(e.contains("no/dir/x.exr"), "{e}");

        let e = format!(
            "{:?}",
            run(args(dir.path().join("nope.rig"), exr.clone())).unwrap_err()
        );
        assert!(e.contains("nope.rig"), "{e}");

        let bad = dir.path().join("bad.rig");
        std::fs::write(&bad, "[render]\nwidht = 3\n").unwrap();
        let report = run(args(bad, exr.clone())).unwrap_err();
        // A diagnostic pointing at the key in the source.
        let labels: Vec<_> = report.labels().expect("a labelled span").collect();
        assert_eq!(labels.len(), 1);
        assert!(report.source_code().is_some());
        let e = format!("{report:?}");
        assert!(e.contains("widht"), "{e}");

        assert_eq!(std::fs::read(&exr).unwrap(), b"old");
    }
}
