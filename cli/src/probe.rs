//! `lightrig probe`: a light meter. For points in world space it prints
//! what each light delivers there and every factor of Fig. 24 separately,
//! so an artist can see why a point is dark.

use crate::diagnostic::{rig_report, scene_context};
use glam::Vec3;
use live::meter;
use miette::{miette, IntoDiagnostic, Result, WrapErr};
use rig::Document;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Arguments of `lightrig probe`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  lightrig probe examples/probe.rig --at 0,0,0
  lightrig probe examples/probe.rig --at 0,0,0 --at 1,0,-2 --light key --json
  lightrig probe examples/probe.rig --points points.txt --json > meter.jsonl
  lightrig probe shot.rig --at 0,1,0 --frame 24

Factors (each in [0, 1] unless noted; 1 when the light does not use the feature):
  cuton, cutoff  near/far truncation along the light's axis
  shape          the soft superellipse pyramid (appendix A)
  blockers       product of the blockers' [r, g, b] factors
  cookies        product of the cookies' mattes
  slides         product of the slides' [r, g, b] filters
  noise          product of the noise factors [r, g, b] (can exceed 1)
  shadow         product of the shadows' [r, g, b] factors (1 = lit)
  falloff        distance falloff relative to the nominal intensity, I(d)/K
                 (above 1 inside the canonical distance, up to M/K)
  beam           beam distribution
")]
pub struct ProbeArgs {
    /// The .rig scene whose lights are probed.
    pub scene: PathBuf,
    /// A world-space point `X,Y,Z` (world units). Repeat for several points.
    #[arg(long = "at", value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_point)]
    pub at: Vec<Vec3>,
    /// A file of points, one `x,y,z` per line (blank lines and `#` comments
    /// are skipped); probed after any `--at` points.
    #[arg(long, value_name = "FILE")]
    pub points: Option<PathBuf>,
    /// Probe only the light with this name (default: every light).
    #[arg(long, value_name = "NAME")]
    pub light: Option<String>,
    /// Also report whether each light is selected for the object of this
    /// name (its include/exclude globs and the object's ignore_lights).
    #[arg(long, value_name = "NAME")]
    pub object: Option<String>,
    /// Print JSON: one object for one point, one object per line (JSON
    /// lines) for several points.
    #[arg(long)]
    pub json: bool,
    /// The frame whose animated values are probed (a frame number; may be
    /// fractional). Default: the first frame of `[render] frames`, else 1.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = parse_frame)]
    pub frame: Option<f32>,
}

fn parse_frame(s: &str) -> std::result::Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(f) if f.is_finite() => Ok(f),
        _ => Err(format!("expected a frame number, got `{s}`")),
    }
}

fn parse_point(s: &str) -> std::result::Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected X,Y,Z (three numbers), got `{s}`"));
    }
    let mut v = [0.0f32; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        let x: f32 = p
            .parse()
            .map_err(|_| format!("`{p}` is not a number (in `{s}`)"))?;
        if !x.is_finite() {
            return Err(format!("`{p}` is not a finite number (in `{s}`)"));
        }
        *slot = x;
    }
    Ok(Vec3::from_array(v))
}

fn read_points(path: &Path) -> Result<Vec<Vec3>> {
    let text = std::fs::read_to_string(path)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot read the points file {}", path.display()))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let p = parse_point(line).map_err(|e| miette!("{}:{}: {e}", path.display(), i + 1))?;
        out.push(p);
    }
    Ok(out)
}

/// Runs the probe.
pub fn run(args: ProbeArgs) -> Result<()> {
    let doc = match args.frame {
        Some(frame) => rig::load_frame(&args.scene, frame),
        None => rig::load(&args.scene),
    }
    .map_err(rig_report)?;
    let mut points = args.at.clone();
    if let Some(file) = &args.points {
        points.extend(read_points(file)?);
    }
    if points.is_empty() {
        return Err(miette!(
            help = "give `--at X,Y,Z` (repeatable) or `--points FILE`",
            "no points to probe"
        ));
    }
    let scene = render::Scene::from_document(&doc).map_err(|e| miette!("{e}"))?;
    let lights = compile(&doc, &scene, args.light.as_deref())?;
    let occ = render::shadow::SceneOccluder::new(&scene, scene.shadows());
    let object = args
        .object
        .as_ref()
        .map(|name| (name.clone(), object_ignores(&doc, name)));
    for p in &points {
        let v = meter::report(
            *p,
            &lights,
            &occ,
            object.as_ref().map(|(n, i)| (n.as_str(), i.as_slice())),
        );
        if args.json {
            println!("{v}");
        } else {
            print_text(&v);
        }
    }
    Ok(())
}

fn object_ignores(doc: &Document, name: &str) -> Vec<String> {
    doc.objects
        .iter()
        .find(|o| o.name == name)
        .map(|o| o.ignore_lights.clone())
        .unwrap_or_default()
}

/// The lights to probe, compiled by the renderer's scene (so textures are
/// loaded, shadow maps rendered from the scene's geometry, and ray-traced
/// shadows answered by its BVH), each with its `[[light]]` table (lights
/// that a mesh file brings have none).
fn compile<'a>(
    doc: &'a Document,
    scene: &'a render::Scene,
    only: Option<&str>,
) -> Result<Vec<(Option<&'a lightrig::LightDesc>, &'a lightrig::Light)>> {
    let out = meter::lights(doc, scene, only);
    if let Some(name) = only {
        if out.is_empty() {
            let names: Vec<&str> = scene.lights().iter().map(|l| l.name.as_str()).collect();
            return Err(miette!(
                help = format!("the lights are: {}", names.join(", ")),
                "{}: no light named `{name}`",
                scene_context(doc)
            ));
        }
    }
    Ok(out)
}

fn fmt3(v: &Value) -> String {
    match v.as_array() {
        Some(a) => {
            let parts: Vec<String> = a.iter().map(fmt1).collect();
            format!("[{}]", parts.join(", "))
        }
        None => fmt1(v),
    }
}

fn fmt1(v: &Value) -> String {
    match v.as_f64() {
        Some(x) => format!("{x:.4}"),
        None => v.to_string(),
    }
}

fn print_text(v: &Value) {
    println!("point {}", fmt3(&v["point"]));
    for l in v["lights"].as_array().into_iter().flatten() {
        let mut head = format!(
            "  {:<12} color {}  ultraviolet {}  direction {}",
            l["name"].as_str().unwrap_or("?"),
            fmt3(&l["color"]),
            fmt1(&l["ultraviolet"]),
            fmt3(&l["direction"]),
        );
        if l["enabled"] == json!(false) {
            head.push_str("  (disabled)");
        }
        if let Some(sel) = l.get("selected") {
            head.push_str(if sel == &json!(true) {
                "  selected"
            } else {
                "  not selected"
            });
        }
        println!("{head}");
        let f = &l["factors"];
        println!(
            "  {:<12} cuton {}  cutoff {}  shape {}  blockers {}  falloff {}  beam {}",
            "",
            fmt1(&f["cuton"]),
            fmt1(&f["cutoff"]),
            fmt1(&f["shape"]),
            fmt3(&f["blockers"]),
            fmt1(&f["falloff"]),
            fmt1(&f["beam"]),
        );
        println!(
            "  {:<12} cookies {}  slides {}  noise {}  shadow {}",
            "",
            fmt1(&f["cookies"]),
            fmt3(&f["slides"]),
            fmt3(&f["noise"]),
            fmt3(&f["shadow"]),
        );
    }
}
