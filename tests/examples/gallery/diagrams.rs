//! The paper's diagram figures (Figs. 4, 8, 19, 21, 22, 23), drawn from
//! the project's own code: the superellipse crate's curves, the falloff
//! crate's beam and distance functions, and lights compiled by `lightrig`
//! and probed on a grid.

use crate::draw::{text_width, Canvas, Color, Plot, BLACK, GREY, INK, LIGHT_GREY, PALETTE, WHITE};
use falloff::{beam, DistanceFalloff};
use glam::Vec3;
use image::RgbImage;
use lightrig::{Light, LightDesc, LightParams, Placement, Rays, ShapeParams, SideEdges};
use std::f32::consts::{PI, TAU};
use std::path::Path;
use superellipse::ray_param;

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// One diagram: its figure number, file stem and how it is drawn.
pub struct Diagram {
    pub figure: u32,
    pub draw: fn(&Path) -> Result<RgbImage>,
}

/// Every diagram, by figure.
pub const DIAGRAMS: [Diagram; 6] = [
    Diagram {
        figure: 4,
        draw: fig04,
    },
    Diagram {
        figure: 8,
        draw: fig08,
    },
    Diagram {
        figure: 19,
        draw: fig19,
    },
    Diagram {
        figure: 21,
        draw: fig21,
    },
    Diagram {
        figure: 22,
        draw: fig22,
    },
    Diagram {
        figure: 23,
        draw: fig23,
    },
];

const W: u32 = 480;
const H: u32 = 360;
const BG: Color = WHITE;

/// The point at angle `theta` on the superellipse with radii (a, b) and
/// roundness d: the direction scaled by appendix A's ray parameter q.
fn on_curve(theta: f32, a: f32, b: f32, d: f32) -> (f32, f32) {
    let (s, c) = theta.sin_cos();
    let q = ray_param(c, s, a, b, d);
    (q * c, q * s)
}

/// The closed curve as `n` points through `map`.
fn curve_points(
    a: f32,
    b: f32,
    d: f32,
    n: usize,
    map: impl Fn(f32, f32) -> (f32, f32),
) -> Vec<(f32, f32)> {
    (0..=n)
        .map(|k| {
            let (x, y) = on_curve(TAU * k as f32 / n as f32, a, b, d);
            map(x, y)
        })
        .collect()
}

fn title(canvas: &mut Canvas, text: &str) {
    canvas.text(10, 8, text, 2, INK);
}

// --- Fig. 4 ------------------------------------------------------------------

/// Fig. 4: "Shape. A superellipse profile is swept into a pyramid, which
/// may be truncated or sheared." (a) the superellipse family for d from 1
/// (ellipse) to 0 (rectangle); (b) a rounded-rectangle profile swept into a
/// pyramid; (c) truncated by a lamp face; (d) sheared.
fn fig04(_: &Path) -> Result<RgbImage> {
    let mut c = Canvas::new(W, H, BG);
    title(&mut c, "FIG. 4  SHAPE");

    // (a) The family, radii 1.3 x 1.
    let plot = Plot {
        px: (20.0, 60.0, 220.0, 214.0),
        data: (-1.45, 1.45, -1.12, 1.12),
    };
    let ds = [1.0, 0.8, 0.6, 0.4, 0.2, 0.0];
    for (k, &d) in ds.iter().enumerate() {
        let pts = curve_points(1.3, 1.0, d, 720, |x, y| plot.to_screen(x, y));
        c.polyline(&pts, PALETTE[k], 0.9, None);
    }
    c.text(14, 40, "(A) D = 1 ... 0", 1, INK);
    for (k, &d) in ds.iter().enumerate() {
        let y = 230 + 12 * k as i32;
        c.line(
            (22.0, y as f32 + 3.0),
            (40.0, y as f32 + 3.0),
            PALETTE[k],
            1.0,
        );
        let label = match k {
            0 => format!("D = {d:.1}  ELLIPSE"),
            5 => format!("D = {d:.1}  RECTANGLE"),
            _ => format!("D = {d:.1}"),
        };
        c.text(46, y, &label, 1, INK);
    }

    // (b)-(d): wireframe pyramids in an oblique view: the light's axis z to
    // the right, y up, x toward the viewer (down and to the left).
    // Each panel: its label, the lamp face's half-size, the shear.
    type Panel<'a> = (&'a str, (f32, f32), (f32, f32));
    let panels: [Panel; 3] = [
        ("(B) PYRAMID", (0.0, 0.0), (0.0, 0.0)),
        ("(C) TRUNCATED", (0.16, 0.12), (0.0, 0.0)),
        ("(D) SHEARED", (0.0, 0.0), (0.0, 0.22)),
    ];
    let (w, h, d) = (0.42, 0.3, 0.35);
    for (k, (label, lamp, shear)) in panels.iter().enumerate() {
        let (ox, oy) = (268.0, 60.0 + 100.0 * k as f32);
        let s = 112.0;
        let view = |x: f32, y: f32, z: f32| (ox + s * (z - 0.5 * x), oy + 50.0 - s * (y - 0.3 * x));
        c.text(ox as i32 - 18, oy as i32 - 4, label, 1, INK);
        // The section at depth z: radii lamp + z * slope (the slope less
        // the lamp face, so every far section is the same), centre z * shear.
        let (w, h) = (w - lamp.0, h - lamp.1);
        let section = |z: f32| -> Vec<(f32, f32)> {
            curve_points(lamp.0 + z * w, lamp.1 + z * h, d, 240, |x, y| {
                view(x + z * shear.0, y + z * shear.1, z)
            })
        };
        // Sweep lines at the curve's four corners (45 degrees).
        for q in 0..4 {
            let theta = PI / 4.0 + q as f32 * PI / 2.0;
            let pts: Vec<(f32, f32)> = (0..=20)
                .map(|i| {
                    let z = i as f32 / 20.0;
                    let (x, y) = on_curve(theta, lamp.0 + z * w, lamp.1 + z * h, d);
                    view(x + z * shear.0, y + z * shear.1, z)
                })
                .collect();
            c.polyline(&pts, GREY, 0.6, None);
        }
        for z in [0.33, 0.66] {
            c.polyline(&section(z), LIGHT_GREY, 0.6, None);
        }
        c.polyline(&section(1.0), PALETTE[3], 1.0, None);
        if lamp.0 > 0.0 {
            c.polyline(&section(0.0), PALETTE[1], 1.0, None);
            c.text(ox as i32 - 24, oy as i32 + 76, "LAMP FACE", 1, PALETTE[1]);
        } else {
            let apex = view(0.0, 0.0, 0.0);
            c.disc(apex.0, apex.1, 2.0, BLACK);
        }
        // The centre line.
        let (a, b) = (
            view(0.0, 0.0, 0.0),
            view(shear.0 * 1.15, shear.1 * 1.15, 1.15),
        );
        c.polyline(&[a, b], GREY, 0.4, Some((3.0, 3.0)));
    }
    Ok(c.image)
}

// --- Fig. 8 ------------------------------------------------------------------

/// A light at the origin looking down +Z with up +Y, so that light space is
/// world space.
fn light_at_origin(shape: ShapeParams, rays: Rays) -> Result<Light> {
    let desc = LightDesc {
        name: "diagram".into(),
        params: LightParams {
            placement: Placement::LookAt {
                from: Vec3::ZERO,
                to: Vec3::Z,
                up: Vec3::Y,
            },
            shape: Some(shape),
            rays,
            ..LightParams::default()
        },
        ..LightDesc::default()
    };
    Ok(Light::compile(&desc, &[])?)
}

/// Shades the plot's pixels by `f(x, y)` in [0, 1] from `dark` to `lit`.
fn shade(c: &mut Canvas, plot: &Plot, dark: Color, lit: Color, f: impl Fn(f32, f32) -> f32) {
    let (l, t, r, b) = plot.px;
    for py in t as i32..b as i32 {
        for px in l as i32..r as i32 {
            let (x, y) = plot.to_data(px, py);
            let v = f(x, y).clamp(0.0, 1.0);
            let col =
                [0, 1, 2].map(|k| (dark[k] as f32 + (lit[k] as f32 - dark[k] as f32) * v) as u8);
            c.set(px, py, col);
        }
    }
}

/// Fig. 8: "Nested pyramids define the soft edges in Fig. 7." A rounded
/// rectangle light with soft edges (as Fig. 7), probed on a grid: its
/// shape factor on the plane z = 1 (seen from behind the light) and on the
/// side section y = 0, with the inner and outer superellipses and pyramids
/// drawn over it.
fn fig08(_: &Path) -> Result<RgbImage> {
    let shape = ShapeParams {
        width: 0.45,
        height: 0.3,
        edges: SideEdges::symmetric(0.25, 0.2),
        roundness: 0.5,
        ..ShapeParams::default()
    };
    let light = light_at_origin(shape, Rays::Radial)?;
    let mut c = Canvas::new(W, H, BG);
    title(&mut c, "FIG. 8  NESTED PYRAMIDS");
    let (dark, lit) = ([25, 25, 35], [250, 235, 190]);
    let (inner, outer) = (PALETTE[1], PALETTE[3]);

    // The cross-section at z = 1; the screen's right is the light's right
    // (-x), as seen from behind it.
    let cross = Plot {
        px: (14.0, 70.0, 234.0, 235.0),
        data: (-1.0, 1.0, -0.75, 0.75),
    };
    shade(&mut c, &cross, dark, lit, |u, v| {
        light.probe(Vec3::new(-u, v, 1.0)).factors.shape
    });
    let (a, b, e_w, e_h, d) = (0.45, 0.3, 0.25, 0.2, 0.5);
    let pts = curve_points(a, b, d, 480, |x, y| cross.to_screen(x, y));
    c.polyline(&pts, inner, 0.8, None);
    let pts = curve_points(a + e_w, b + e_h, d, 480, |x, y| cross.to_screen(x, y));
    c.polyline(&pts, outer, 0.8, Some((5.0, 3.0)));
    c.text(14, 52, "SECTION AT Z = 1", 1, INK);

    // The side section y = 0: the apex at the top, z downward.
    let side = Plot {
        px: (262.0, 52.0, 470.0, 260.0),
        data: (-1.25, 1.25, -1.75, 0.0),
    };
    shade(&mut c, &side, dark, lit, |x, negz| {
        light.probe(Vec3::new(-x, 0.0, -negz)).factors.shape
    });
    for (slope, color, dash) in [(a, inner, None), (a + e_w, outer, Some((5.0, 3.0)))] {
        for sign in [-1.0, 1.0] {
            let z = 1.75f32.min(1.25 / slope);
            c.polyline(
                &[
                    side.to_screen(0.0, 0.0),
                    side.to_screen(sign * slope * z, -z),
                ],
                color,
                0.8,
                dash,
            );
        }
    }
    let zline = side.to_screen(-1.25, -1.0);
    c.polyline(
        &[zline, side.to_screen(1.25, -1.0)],
        GREY,
        0.4,
        Some((2.0, 3.0)),
    );
    c.text(
        zline.0 as i32 + 2,
        zline.1 as i32 - 10,
        "Z = 1",
        1,
        LIGHT_GREY,
    );
    c.text(262, 38, "SIDE SECTION Y = 0", 1, INK);

    // Legend.
    let y = 282;
    c.line((16.0, y as f32 + 3.0), (36.0, y as f32 + 3.0), inner, 1.0);
    c.text(42, y, "INNER: FULL LIGHT INSIDE (WIDTH, HEIGHT)", 1, INK);
    c.polyline(
        &[(16.0, y as f32 + 17.0), (36.0, y as f32 + 17.0)],
        outer,
        1.0,
        Some((5.0, 3.0)),
    );
    c.text(
        42,
        y + 14,
        "OUTER: NO LIGHT OUTSIDE (+ WIDTH_EDGE, HEIGHT_EDGE)",
        1,
        INK,
    );
    c.text(
        16,
        y + 32,
        "SHADING: THE LIGHT'S SHAPE FACTOR, PROBED (APPENDIX A)",
        1,
        INK,
    );
    c.text(
        16,
        y + 46,
        "WIDTH 0.45 HEIGHT 0.3 EDGES 0.25 0.2 ROUNDNESS 0.5",
        1,
        GREY,
    );
    Ok(c.image)
}

// --- Fig. 19 -----------------------------------------------------------------

/// Fig. 19: "The matte images used in Fig. 17 and Fig. 18." The two
/// cookies, side by side.
fn fig19(examples: &Path) -> Result<RgbImage> {
    let mut c = Canvas::new(W, 300, [90, 90, 90]);
    c.text(10, 8, "FIG. 19  THE MATTES", 2, WHITE);
    let side = 210;
    for (k, (file, label)) in [
        ("cutout.png", "CUTOUT.PNG (FIG. 17)"),
        ("leaves.png", "LEAVES.PNG (FIG. 18)"),
    ]
    .iter()
    .enumerate()
    {
        let img = image::open(examples.join("textures").join(file))
            .map_err(|e| format!("{file}: {e}"))?
            .to_rgb8();
        let small =
            image::imageops::resize(&img, side, side, image::imageops::FilterType::Triangle);
        let x0 = 20 + k as i64 * 240;
        image::imageops::overlay(&mut c.image, &small, x0, 40);
        let cx = x0 as i32 + side as i32 / 2;
        c.text_centred(cx, 260, label, 1, WHITE);
    }
    Ok(c.image)
}

// --- Fig. 21 -----------------------------------------------------------------

/// Fig. 21: "Intensity distribution across beam." The beam distribution
/// `cos(pi/2 · theta/theta_edge)^n` across a beam whose edge is at 30
/// degrees, for several n (falloff::beam): it reaches 0 at the edge.
fn fig21(_: &Path) -> Result<RgbImage> {
    let mut c = Canvas::new(W, H, BG);
    title(&mut c, "FIG. 21  BEAM DISTRIBUTION");
    let edge = 30f32;
    let plot = Plot {
        px: (40.0, 48.0, 460.0, 300.0),
        data: (-40.0, 40.0, 0.0, 1.1),
    };
    for x in [-edge, edge] {
        let (sx, _) = plot.to_screen(x, 0.0);
        c.polyline(&[(sx, 48.0), (sx, 300.0)], GREY, 0.5, Some((4.0, 4.0)));
    }
    let (_, y1) = plot.to_screen(0.0, 1.0);
    c.polyline(
        &[(40.0, y1), (460.0, y1)],
        LIGHT_GREY,
        0.5,
        Some((4.0, 4.0)),
    );
    let ns = [0.0, 0.5, 1.0, 2.0, 4.0, 16.0];
    for (k, &n) in ns.iter().enumerate() {
        plot.curve(
            &mut c,
            |deg| beam(deg.abs().to_radians(), edge.to_radians(), n),
            PALETTE[k],
            1.1,
            None,
        );
    }
    plot.axes(&mut c);
    for deg in [-40, -30, -20, -10, 0, 10, 20, 30, 40] {
        let (sx, sy) = plot.to_screen(deg as f32, 0.0);
        c.line((sx, sy), (sx, sy + 4.0), INK, 0.5);
        let t = deg.to_string();
        c.text(sx as i32 - text_width(&t, 1) / 2, sy as i32 + 7, &t, 1, INK);
    }
    c.text(10, y1 as i32 - 3, "1", 1, INK);
    c.text(10, 296, "0", 1, INK);
    c.text(182, 322, "ANGLE FROM THE AXIS (DEGREES)", 1, INK);
    let (ex, _) = plot.to_screen(edge, 0.0);
    c.text(ex as i32 + 4, 60, "EDGE", 1, GREY);
    for (k, &n) in ns.iter().enumerate() {
        let y = 338;
        let x = 40 + 70 * k as i32;
        c.line(
            (x as f32, y as f32 + 3.0),
            (x as f32 + 14.0, y as f32 + 3.0),
            PALETTE[k],
            1.1,
        );
        c.text(x + 18, y, &format!("N = {n}"), 1, INK);
    }
    Ok(c.image)
}

// --- Fig. 22 -----------------------------------------------------------------

/// Fig. 22: "Intensity falloff with distance." Inverse-power falloff
/// `K (L/d)^alpha` for alpha = 1, 2, 3, each with appendix B's smooth clamp
/// to M inside the canonical distance L (falloff::DistanceFalloff), and the
/// plain power law for alpha = 2 (dashed), which grows without bound.
fn fig22(_: &Path) -> Result<RgbImage> {
    let mut c = Canvas::new(W, H, BG);
    title(&mut c, "FIG. 22  DISTANCE FALLOFF");
    let (k, m, l) = (1.0f32, 3.0f32, 1.0f32);
    let plot = Plot {
        px: (40.0, 48.0, 460.0, 300.0),
        data: (0.0, 4.0, 0.0, 3.6),
    };
    let (xl, _) = plot.to_screen(l, 0.0);
    c.polyline(&[(xl, 48.0), (xl, 300.0)], GREY, 0.5, Some((4.0, 4.0)));
    for level in [k, m] {
        let (_, y) = plot.to_screen(0.0, level);
        c.polyline(&[(40.0, y), (460.0, y)], LIGHT_GREY, 0.5, Some((4.0, 4.0)));
    }
    plot.curve(&mut c, |d| k * (l / d).powi(2), GREY, 1.0, Some((7.0, 5.0)));
    let alphas = [1.0, 2.0, 3.0];
    for (i, &alpha) in alphas.iter().enumerate() {
        let f = DistanceFalloff::new(k, m, l, alpha)?;
        plot.curve(&mut c, |d| f.intensity(d), PALETTE[i + 2], 1.2, None);
    }
    plot.axes(&mut c);
    for i in 0..=4 {
        let (sx, sy) = plot.to_screen(i as f32, 0.0);
        c.line((sx, sy), (sx, sy + 4.0), INK, 0.5);
    }
    c.text(37, 307, "0", 1, INK);
    c.text(xl as i32 - 2, 307, "L", 1, INK);
    c.text(452, 307, "D", 1, INK);
    let (_, yk) = plot.to_screen(0.0, k);
    let (_, ym) = plot.to_screen(0.0, m);
    c.text(24, yk as i32 - 3, "K", 1, INK);
    c.text(24, ym as i32 - 3, "M", 1, INK);
    c.text(24, 50, "I", 1, INK);
    let y = 326;
    for (i, &alpha) in alphas.iter().enumerate() {
        let x = 40 + 110 * i as i32;
        c.line(
            (x as f32, y as f32 + 3.0),
            (x as f32 + 14.0, y as f32 + 3.0),
            PALETTE[i + 2],
            1.2,
        );
        c.text(x + 18, y, &format!("ALPHA = {alpha}"), 1, INK);
    }
    c.polyline(
        &[(366.0, y as f32 + 3.0), (380.0, y as f32 + 3.0)],
        GREY,
        1.0,
        Some((7.0, 5.0)),
    );
    c.text(386, y, "K (L/D)^2", 1, INK);
    c.text(
        40,
        342,
        "K = 1, M = 3, L = 1: CLAMPED SMOOTHLY INSIDE L (APPENDIX B)",
        1,
        GREY,
    );
    Ok(c.image)
}

// --- Fig. 23 -----------------------------------------------------------------

/// Fig. 23: "Cross section of light shape, with radial and parallel light
/// rays." The side section of one light with its rays radial and parallel:
/// the shape factor probed on the grid, and rays traced back from the far
/// end along the probe's direction toward the light until they leave the
/// shape. Radial rays meet at the apex; parallel rays run along the centre
/// line, and those near the sides start at the widening edges.
fn fig23(_: &Path) -> Result<RgbImage> {
    let shape = ShapeParams {
        width: 0.45,
        height: 0.45,
        edges: SideEdges::symmetric(0.12, 0.12),
        ..ShapeParams::default()
    };
    let mut c = Canvas::new(W, H, BG);
    title(&mut c, "FIG. 23  RAYS");
    let (dark, lit) = ([30, 30, 40], [250, 235, 190]);
    for (k, (label, rays)) in [("RADIAL", Rays::Radial), ("PARALLEL", Rays::Parallel)]
        .into_iter()
        .enumerate()
    {
        let light = light_at_origin(shape, rays)?;
        let x0 = 12.0 + 236.0 * k as f32;
        let plot = Plot {
            px: (x0, 44.0, x0 + 220.0, 324.0),
            data: (-1.1, 1.1, -2.8, 0.0),
        };
        let probe = |x: f32, negz: f32| light.probe(Vec3::new(-x, 0.0, -negz));
        shade(&mut c, &plot, dark, lit, |x, negz| {
            probe(x, negz).factors.shape
        });
        let zmax = 2.7f32;
        for i in 0..15 {
            let x = -1.05 + 2.1 * i as f32 / 14.0;
            let start = Vec3::new(x, 0.0, -zmax); // (screen x, 0, -z)
            if probe(start.x, start.z).factors.shape < 0.02 {
                continue;
            }
            // Back toward the light along to_light, until the ray leaves
            // the shape or reaches the apex.
            let mut p = start;
            loop {
                let pr = probe(p.x, p.z);
                let to_light = Vec3::new(-pr.to_light.x, pr.to_light.y, -pr.to_light.z);
                let next = p + to_light * 0.01;
                if next.z >= -0.01 || probe(next.x, next.z).factors.shape < 0.02 {
                    break;
                }
                p = next;
            }
            c.arrow(
                plot.to_screen(p.x, p.z),
                plot.to_screen(start.x, start.z),
                PALETTE[1],
                0.7,
            );
        }
        let apex = plot.to_screen(0.0, 0.0);
        c.disc(apex.0, apex.1 + 1.0, 2.5, PALETTE[0]);
        c.text_centred(x0 as i32 + 110, 334, label, 2, INK);
    }
    Ok(c.image)
}
