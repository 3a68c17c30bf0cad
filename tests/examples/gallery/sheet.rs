//! The contact sheet (every gallery image, scaled down and labelled) and
//! docs/gallery.md (each image with the paper's caption and the keys that
//! make it).

use crate::diagrams::DIAGRAMS;
use crate::draw::{text_height, Canvas, LIGHT_GREY, WHITE};
use image::imageops::{self, FilterType};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The paper's captions, Figs. 1–23 (Barzel 1997).
pub const CAPTIONS: [&str; 23] = [
    "Cylinder and cube on the floor, torus in midair.",
    "Same as Fig. 1, with a conical key light.",
    "Selection. Same as Fig. 2, but the torus is unaffected by the key light.",
    "Shape. A superellipse profile is swept into a pyramid, which may be truncated or sheared.",
    "Rounded rectangle shape, as in Fig. 4b.",
    "A sheared barn door light, as in Fig. 4d.",
    "Same as Fig. 5, but with soft edges (Fig. 8).",
    "Nested pyramids define the soft edges in Fig. 7.",
    "same as Fig. 2, but with a sharp cutoff.",
    "Same as Fig. 2, but with a gradual cutoff.",
    "Basic shadows. Same as Fig. 2, but with shadows from the key light.",
    "Shadow selection. Same as Fig. 11, but the cube casts no shadow.",
    "Cheated shadows. All light parameters are the same as in Fig. 11, but the shadow \
     directions have been cheated so that the torus slightly shadows the cylinder.",
    "Shared shadows. Same as Fig. 11, but the key light shares its shadows with the fill lights.",
    "Faked shadow. Same as Fig. 2, but with a blocker that casts a shadow.",
    "Shape trimming. Same as Fig. 2, but a large blocker has been placed just in front of \
     the rear wall, to eliminate unwanted illumination of the wall.",
    "Projecting a matte image as a \u{201c}cookie cutter\u{201d} to get alternate light \
     shapes (Fig. 19).",
    "Projecting a matte image to get simulated shadows, here for a dappled-leaf effect \
     (Fig. 19).",
    "The matte images used in Fig. 17 and Fig. 18.",
    "Projecting a color image (the well-known mandrill) to get a slide effect.",
    "Intensity distribution across beam.",
    "Intensity falloff with distance.",
    "Cross section of light shape, with radial and parallel light rays.",
];

/// How each diagram is made (for docs/gallery.md).
fn diagram_notes(figure: u32) -> &'static str {
    match figure {
        4 => {
            "(a) the superellipse of appendix A, `(x/a)^(2/d) + (y/b)^(2/d) = 1`, for \
              `roundness` d = 1 (ellipse) to 0 (rectangle), each curve traced with \
              `superellipse::ray_param`; (b) a rounded-rectangle profile (`width`, `height`, \
              `roundness`) swept into a pyramid from the apex; (c) the pyramid truncated by a \
              lamp face (`lamp_width`, `lamp_height`); (d) the pyramid sheared (`shear`). \
              Figs. 5 and 6 are these shapes as lights."
        }
        8 => {
            "A light compiled by `lightrig` (`width = 0.45`, `height = 0.3`, \
              `width_edge = 0.25`, `height_edge = 0.2`, `roundness = 0.5`) and probed on a \
              grid with `Light::probe`: the shading is its shape factor on the plane z = 1 \
              (left, seen from behind the light) and on the side section y = 0 (right, apex \
              at the top). The inner superellipse and pyramid (full light) and the outer \
              ones (no light) are drawn over it from the parameters alone: the probe's soft \
              zone lies exactly between them."
        }
        19 => {
            "The two cookies, `examples/textures/cutout.png` (Fig. 17: white where light \
               passes, an arched four-pane window) and `examples/textures/leaves.png` \
               (Fig. 18: soft dark leaves on white). `make_textures.py` makes them."
        }
        21 => {
            "`falloff::beam` across a beam whose edge is at 30 degrees, for \
                `beam_distribution` n = 0 (none) to 16: `cos(pi/2 · theta/theta_edge)^n`, \
                normalized so that it reaches 0 at the edge of the beam."
        }
        22 => {
            "`falloff::DistanceFalloff` for `falloff` alpha = 1, 2, 3 with `intensity` \
               K = 1, `falloff_distance` L = 1 and `max_intensity` M = 3: the inverse power \
               law `K (L/d)^alpha` beyond L and appendix B's smooth clamp to M inside it \
               (same value and slope at L), beside the plain power law for alpha = 2 \
               (dashed), which grows without bound."
        }
        23 => {
            "One light (`width = height = 0.45`, edges 0.12) probed on its side section \
               with `rays = \"radial\"` (left) and `rays = \"parallel\"` (right): rays are \
               traced back from the far end along the probe's direction toward the light \
               until they leave the shape. Radial rays meet at the apex; parallel rays run \
               along the centre line, so with a widening shape those near the sides begin \
               at its edges (section 2.6: \"light rays are created along the edges of the \
               shape\"). `examples/fig23.rig` renders the set with a parallel key."
        }
        _ => "",
    }
}

/// One image of the gallery.
struct Entry {
    figure: u32,
    diagram: bool,
    path: PathBuf,
}

/// The gallery's images in `dir`: `figNN.png` (renders) and
/// `figNN-diagram.png`, by figure, the render first.
fn entries(dir: &Path) -> Result<Vec<Entry>> {
    let mut out = Vec::new();
    for item in std::fs::read_dir(dir)? {
        let path = item?.path();
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        let Some(stem) = name
            .strip_prefix("fig")
            .and_then(|n| n.strip_suffix(".png"))
        else {
            continue;
        };
        let (number, diagram) = match stem.strip_suffix("-diagram") {
            Some(n) => (n, true),
            None => (stem, false),
        };
        if number.len() != 2 {
            continue;
        }
        let Ok(figure) = number.parse::<u32>() else {
            continue;
        };
        out.push(Entry {
            figure,
            diagram,
            path,
        });
    }
    out.sort_by_key(|e| (e.figure, e.diagram));
    Ok(out)
}

fn label(e: &Entry) -> String {
    if e.diagram {
        format!("FIG. {} DIAGRAM", e.figure)
    } else {
        format!("FIG. {}", e.figure)
    }
}

/// Composes `dir/contact.png`: every image scaled into a 160 × 120 cell,
/// six to a row, each with its label underneath.
pub fn contact(dir: &Path) -> Result<PathBuf> {
    const CELL_W: u32 = 160;
    const CELL_H: u32 = 120;
    const COLUMNS: u32 = 6;
    const GAP: u32 = 6;
    const LABEL: u32 = 14;
    const HEADER: u32 = 26;
    let entries = entries(dir)?;
    if entries.is_empty() {
        return Err(format!("no figNN.png in {}", dir.display()).into());
    }
    let rows = (entries.len() as u32).div_ceil(COLUMNS);
    let width = GAP + COLUMNS * (CELL_W + GAP);
    let height = HEADER + rows * (CELL_H + LABEL + GAP) + GAP;
    let mut c = Canvas::new(width, height, [28, 28, 30]);
    c.text(
        GAP as i32,
        8,
        "LIGHTRIG: BARZEL 1997, LIGHTING CONTROLS FOR COMPUTER CINEMATOGRAPHY, FIGS. 1-23",
        1,
        WHITE,
    );
    for (k, e) in entries.iter().enumerate() {
        let (col, row) = (k as u32 % COLUMNS, k as u32 / COLUMNS);
        let x = GAP + col * (CELL_W + GAP);
        let y = HEADER + row * (CELL_H + LABEL + GAP);
        let img = image::open(&e.path)
            .map_err(|err| format!("{}: {err}", e.path.display()))?
            .to_rgb8();
        let scale = (CELL_W as f32 / img.width() as f32).min(CELL_H as f32 / img.height() as f32);
        let (w, h) = (
            ((img.width() as f32 * scale).round() as u32).max(1),
            ((img.height() as f32 * scale).round() as u32).max(1),
        );
        let small = imageops::resize(&img, w, h, FilterType::Triangle);
        c.fill_rect(
            x as i32,
            y as i32,
            (x + CELL_W) as i32,
            (y + CELL_H) as i32,
            [0, 0, 0],
        );
        imageops::overlay(
            &mut c.image,
            &small,
            (x + (CELL_W - w) / 2) as i64,
            (y + (CELL_H - h) / 2) as i64,
        );
        let ly = (y + CELL_H) as i32 + (LABEL as i32 - text_height(1)) / 2;
        c.text(x as i32 + 2, ly, &label(e), 1, LIGHT_GREY);
    }
    let out = dir.join("contact.png");
    crate::save_png(&c.image.into(), &out)?;
    Ok(out)
}

/// The header comment of a `.rig` file, as markdown paragraphs: its
/// comment lines up to the first line that is not a comment, without the
/// first paragraph when it quotes the paper's caption (the page shows the
/// caption already) and without the example command lines.
fn rig_header(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path)?;
    let mut paragraphs: Vec<Vec<String>> = vec![Vec::new()];
    for line in text.lines() {
        let Some(rest) = line.strip_prefix('#') else {
            break;
        };
        let rest = rest.strip_prefix(' ').unwrap_or(rest);
        if rest.trim().is_empty() {
            paragraphs.push(Vec::new());
        } else if !rest.trim_start().starts_with("lightrig ") {
            paragraphs
                .last_mut()
                .unwrap()
                .push(rest.trim_end().to_string());
        }
    }
    paragraphs.retain(|p| !p.is_empty());
    if paragraphs
        .first()
        .is_some_and(|p| p[0].contains("Fig.") && p.join(" ").contains('"'))
    {
        paragraphs.remove(0);
    }
    Ok(paragraphs
        .iter()
        .map(|p| p.join(" "))
        .collect::<Vec<_>>()
        .join("\n\n"))
}

/// Writes docs/gallery.md for the images in `gallery` (a folder next to
/// it), reading each scene's header from `examples`.
pub fn markdown(gallery: &Path, examples: &Path, out: &Path) -> Result<()> {
    let entries = entries(gallery)?;
    let folder = gallery
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("gallery");
    let mut md = String::new();
    writeln!(
        md,
        "# Gallery\n\n\
         The figures of Barzel, \"Lighting Controls for Computer Cinematography\" (JGT \
         1997), reproduced by lightrig. Renders are `examples/figNN.rig` on the paper's \
         set (`examples/base.rig`: floor, wall, cylinder, cube, torus, two fills, fog); \
         the paper's diagrams (Figs. 4, 8, 19, 21, 22, 23) are drawn from the project's \
         own code. Each entry quotes the paper's caption, then says which keys make it.\n\n\
         Made by `docs/gallery.sh` (renders at 320 × 240, 4 samples per pixel; see the \
         script for options). The contact sheet is [`{folder}/contact.png`]({folder}/contact.png).\n"
    )?;
    let mut figure = 0;
    for e in &entries {
        if e.figure != figure {
            figure = e.figure;
            let caption = CAPTIONS.get(figure as usize - 1).copied().unwrap_or("");
            writeln!(md, "## Fig. {figure}\n\n> {caption}\n")?;
        }
        let name = e.path.file_name().unwrap().to_string_lossy();
        if e.diagram {
            writeln!(md, "![Fig. {figure} (diagram)]({folder}/{name})\n")?;
            writeln!(md, "*Diagram.* {}\n", diagram_notes(figure))?;
            writeln!(
                md,
                "Drawn by `cargo run -p tests --example gallery -- diagrams DIR`.\n"
            )?;
        } else {
            let rig = format!("fig{figure:02}.rig");
            writeln!(md, "![Fig. {figure}]({folder}/{name})\n")?;
            let header = rig_header(&examples.join(&rig))?;
            if !header.is_empty() {
                writeln!(md, "{header}\n")?;
            }
            writeln!(md, "Scene: [`examples/{rig}`](../examples/{rig}).\n")?;
        }
    }
    let missing: Vec<String> = (1..=23u32)
        .filter(|f| !entries.iter().any(|e| e.figure == *f))
        .map(|f| f.to_string())
        .collect();
    if !missing.is_empty() {
        writeln!(
            md,
            "## Not yet in the gallery\n\nFigs. {}: no `examples/figNN.rig` yet.",
            missing.join(", ")
        )?;
    }
    debug_assert!(DIAGRAMS.iter().all(|d| !diagram_notes(d.figure).is_empty()));
    std::fs::write(out, md)?;
    Ok(())
}
