//! Plots `bench/out/scaling.csv` (written by `bench/scaling.sh`) as three
//! PNGs: render time against pixels, against the number of lights, and a
//! bar chart of the small against the large mesh (render time, BVH build,
//! peak memory). Prints the derived figures (ratios, time per pixel and per
//! light) that docs/performance.md quotes.
//!
//! usage: cargo run --release -p tests --example plot_scaling -- [CSV] [OUT_DIR]
//! (defaults: bench/out/scaling.csv, docs/images)

#[allow(dead_code)]
#[path = "gallery/draw.rs"]
mod draw;

use draw::{text_width, Canvas, Color, Plot, GREY, INK, LIGHT_GREY, PALETTE, WHITE};
use std::error::Error;
use std::path::{Path, PathBuf};

type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// One CSV row.
#[derive(Clone, Debug)]
struct Row {
    experiment: String,
    label: String,
    pixels: f64,
    lights: f64,
    render_s: f64,
    shadow_s: f64,
    bvh_ms: f64,
    rss_kib: f64,
}

impl Row {
    /// The camera part of the render: everything but the shadow pass.
    fn camera_s(&self) -> f64 {
        self.render_s - self.shadow_s
    }
}

fn read_csv(path: &Path) -> Result<Vec<Row>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().ok_or("empty CSV")?.split(',').collect();
    let col = |name: &str| -> Result<usize> {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("CSV has no column {name}").into())
    };
    let (e, l, p, n) = (
        col("experiment")?,
        col("label")?,
        col("pixels")?,
        col("lights")?,
    );
    let (r, s, b, m) = (
        col("render_s")?,
        col("shadow_s")?,
        col("bvh_ms")?,
        col("peak_rss_kib")?,
    );
    let mut rows = Vec::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| -> Result<f64> {
            f.get(i)
                .ok_or("short row")?
                .trim()
                .parse::<f64>()
                .map_err(|err| format!("{line}: {err}").into())
        };
        rows.push(Row {
            experiment: f[e].to_string(),
            label: f[l].to_string(),
            pixels: num(p)?,
            lights: num(n)?,
            render_s: num(r)?,
            shadow_s: num(s)?,
            bvh_ms: num(b)?,
            rss_kib: num(m)?,
        });
    }
    Ok(rows)
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) for about `n` ticks
/// over `span`.
fn tick_step(span: f64, n: f64) -> f64 {
    let raw = span / n;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// A tick label without trailing zeros.
fn fmt_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    format!("{v:.decimals$}")
}

/// Least squares y = a + b x.
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    (my - b * mx, b)
}

/// The largest relative deviation of the points from the fitted line.
fn worst_residual(points: &[(f64, f64)], (a, b): (f64, f64)) -> f64 {
    points
        .iter()
        .map(|(x, y)| ((y - (a + b * x)) / y).abs())
        .fold(0.0, f64::max)
}

struct Series<'a> {
    name: &'a str,
    color: Color,
    points: Vec<(f64, f64)>,
    /// A fitted line drawn dashed across the plot.
    line: Option<(f64, f64)>,
}

const SCALE: i32 = 2;

/// A line chart with axes, ticks, grid, points, lines and a legend.
fn line_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    x_max: f64,
    series: &[Series],
    legend_top_left: bool,
) -> Canvas {
    let (w, h) = (720u32, 440u32);
    let mut c = Canvas::new(w, h, WHITE);
    let (l, t, r, b) = (78.0f32, 66.0f32, w as f32 - 24.0, h as f32 - 58.0);
    let y_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold(0.0, f64::max)
        * 1.12;
    let (xs, ys) = (tick_step(x_max, 6.0), tick_step(y_max, 6.0));
    let plot = Plot {
        px: (l, t, r, b),
        data: (0.0, x_max as f32, 0.0, y_max as f32),
    };
    // Grid and tick labels.
    let mut v = 0.0;
    while v <= y_max + 1e-9 {
        let (_, py) = plot.to_screen(0.0, v as f32);
        c.line((l, py), (r, py), LIGHT_GREY, 0.4);
        let s = fmt_tick(v, ys);
        c.text(
            l as i32 - 8 - text_width(&s, SCALE),
            py as i32 - 7,
            &s,
            SCALE,
            INK,
        );
        v += ys;
    }
    let mut v = 0.0;
    while v <= x_max + 1e-9 {
        let (px, _) = plot.to_screen(v as f32, 0.0);
        c.line((px, t), (px, b), LIGHT_GREY, 0.4);
        c.text_centred(px as i32, b as i32 + 8, &fmt_tick(v, xs), SCALE, INK);
        v += xs;
    }
    plot.axes(&mut c);
    c.text_centred(w as i32 / 2, 14, title, SCALE, INK);
    c.text_centred((l + r) as i32 / 2, h as i32 - 24, x_label, SCALE, INK);
    c.text(8, t as i32 - 24, y_label, SCALE, INK);
    // Fitted lines, then data.
    for s in series {
        if let Some((a, k)) = s.line {
            plot.curve(
                &mut c,
                |x| (a + k * x as f64) as f32,
                s.color,
                0.7,
                Some((6.0, 5.0)),
            );
        }
    }
    for s in series {
        let pts: Vec<(f32, f32)> = s
            .points
            .iter()
            .map(|&(x, y)| plot.to_screen(x as f32, y as f32))
            .collect();
        c.polyline(&pts, s.color, 1.2, None);
        for p in &pts {
            c.disc(p.0, p.1, 4.5, s.color);
            c.disc(p.0, p.1, 2.0, WHITE);
        }
    }
    // Legend, inside the plot.
    let note = "DASHED: LEAST-SQUARES LINE";
    let widest = series
        .iter()
        .map(|s| 34 + text_width(s.name, SCALE))
        .chain([text_width(note, SCALE)])
        .max()
        .unwrap_or(0);
    let height = (series.len() as i32 + 1) * 22;
    let (x, y0) = if legend_top_left {
        (l as i32 + 16, t as i32 + 12)
    } else {
        (r as i32 - 12 - widest, b as i32 - 14 - height)
    };
    for (i, s) in series.iter().enumerate() {
        let y = y0 + i as i32 * 22;
        c.line(
            (x as f32, y as f32 + 7.0),
            (x as f32 + 24.0, y as f32 + 7.0),
            s.color,
            1.2,
        );
        c.disc(x as f32 + 12.0, y as f32 + 7.0, 4.0, s.color);
        c.text(x + 34, y, s.name, SCALE, INK);
    }
    c.text(x, y0 + series.len() as i32 * 22, note, SCALE, GREY);
    c
}

/// A bar panel: name, small value, large value, an optional limit line
/// (value, tag).
type Panel<'a> = (&'a str, f64, f64, Option<(f64, &'a str)>);

/// Three panels of two bars each (small, large): render time, BVH build,
/// peak memory; a dashed limit line where the target has one.
fn mesh_bars(small: &Row, large: &Row) -> Canvas {
    let (w, h) = (720u32, 400u32);
    let mut c = Canvas::new(w, h, WHITE);
    c.text_centred(
        w as i32 / 2,
        14,
        "SMALL (20K) VS LARGE (1.6M TRIANGLES), 1920X1080, 1 SPP",
        SCALE,
        INK,
    );
    let gib = 1024.0 * 1024.0;
    let panels: [Panel; 3] = [
        (
            "RENDER S",
            small.render_s,
            large.render_s,
            Some((2.0 * small.render_s, "2X SMALL")),
        ),
        ("BVH MS", small.bvh_ms, large.bvh_ms, None),
        (
            "PEAK RSS MIB",
            small.rss_kib / 1024.0,
            large.rss_kib / 1024.0,
            Some((gib / 1024.0, "1 GIB")),
        ),
    ];
    let pw = (w as f32 - 40.0) / 3.0;
    for (i, (name, s, l, limit)) in panels.iter().enumerate() {
        let x0 = 20.0 + i as f32 * pw;
        let (top, bottom) = (100.0f32, h as f32 - 44.0);
        let top_value = l.max(*s).max(limit.map_or(0.0, |v| v.0)) * 1.15;
        let y = |v: f64| bottom - (bottom - top) * (v / top_value) as f32;
        let bw = pw * 0.28;
        for (k, (v, tag)) in [(*s, "SMALL"), (*l, "LARGE")].iter().enumerate() {
            let bx = x0 + pw * 0.18 + k as f32 * (bw + pw * 0.1);
            c.fill_rect(
                bx as i32,
                y(*v) as i32,
                (bx + bw) as i32,
                bottom as i32,
                PALETTE[3 + k],
            );
            let value = if *v >= 100.0 {
                format!("{v:.0}")
            } else if *v >= 10.0 {
                format!("{v:.1}")
            } else {
                format!("{v:.3}")
            };
            c.text_centred(
                (bx + bw / 2.0) as i32,
                y(*v) as i32 - 18,
                &value,
                SCALE,
                INK,
            );
            c.text_centred((bx + bw / 2.0) as i32, bottom as i32 + 8, tag, SCALE, INK);
        }
        c.line((x0 + 8.0, bottom), (x0 + pw - 8.0, bottom), INK, 0.6);
        if let Some((v, tag)) = limit {
            c.polyline(
                &[(x0 + 8.0, y(*v)), (x0 + pw - 8.0, y(*v))],
                PALETTE[0],
                0.8,
                Some((6.0, 5.0)),
            );
            c.text(x0 as i32 + 10, y(*v) as i32 - 18, tag, SCALE, PALETTE[0]);
        }
        c.text_centred((x0 + pw / 2.0) as i32, 44, name, SCALE, INK);
        let ratio = format!("RATIO {:.2}", l / s);
        c.text_centred((x0 + pw / 2.0) as i32, 62, &ratio, SCALE, GREY);
    }
    c
}

fn save(c: &Canvas, path: &Path) -> Result<()> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Best, FilterType::Adaptive)
        .write_image(
            c.image.as_raw(),
            c.width(),
            c.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let csv = PathBuf::from(args.first().map_or("bench/out/scaling.csv", |s| s));
    let out = PathBuf::from(args.get(1).map_or("docs/images", |s| s));
    std::fs::create_dir_all(&out)?;
    let rows = read_csv(&csv)?;
    let of = |e: &str| -> Vec<Row> { rows.iter().filter(|r| r.experiment == e).cloned().collect() };
    let (mesh, pixels, lights) = (of("mesh"), of("pixels"), of("lights"));

    // 1. Mesh size.
    let find = |l: &str| {
        mesh.iter()
            .find(|r| r.label == l)
            .ok_or(format!("no mesh row {l}"))
    };
    let (small, large) = (find("small")?, find("large")?);
    println!(
        "mesh: render {:.3} -> {:.3} s (x{:.2}), camera part {:.3} -> {:.3} s (x{:.2}), BVH {:.1} -> {:.1} ms, peak RSS {:.0} -> {:.0} MiB",
        small.render_s,
        large.render_s,
        large.render_s / small.render_s,
        small.camera_s(),
        large.camera_s(),
        large.camera_s() / small.camera_s(),
        small.bvh_ms,
        large.bvh_ms,
        small.rss_kib / 1024.0,
        large.rss_kib / 1024.0
    );
    save(&mesh_bars(small, large), &out.join("scaling_mesh.png"))?;

    // 2. Pixels (megapixels on x).
    let total: Vec<(f64, f64)> = pixels
        .iter()
        .map(|r| (r.pixels / 1e6, r.render_s))
        .collect();
    let camera: Vec<(f64, f64)> = pixels
        .iter()
        .map(|r| (r.pixels / 1e6, r.camera_s()))
        .collect();
    let (ft, fc) = (fit(&total), fit(&camera));
    for r in &pixels {
        println!(
            "pixels {}: render {:.3} s, camera part {:.3} s, {:.1} ns per pixel (camera part)",
            r.label,
            r.render_s,
            r.camera_s(),
            r.camera_s() / r.pixels * 1e9
        );
    }
    println!(
        "pixels fit: render = {:.3} s + {:.3} s/Mpx (worst residual {:.0} %), camera = {:.3} s + {:.3} s/Mpx (worst {:.0} %)",
        ft.0,
        ft.1,
        100.0 * worst_residual(&total, ft),
        fc.0,
        fc.1,
        100.0 * worst_residual(&camera, fc)
    );
    let x_max = pixels.iter().map(|r| r.pixels / 1e6).fold(0.0, f64::max) * 1.08;
    let chart = line_chart(
        "RENDER TIME VS PIXELS (SMALL MESH, 1 SPP, 3 LIGHTS)",
        "MEGAPIXELS",
        "SECONDS",
        x_max,
        &[
            Series {
                name: "RENDER (WITH SHADOW PASS)",
                color: PALETTE[0],
                points: total,
                line: Some(ft),
            },
            Series {
                name: "CAMERA PART (RENDER - SHADOW PASS)",
                color: PALETTE[3],
                points: camera,
                line: Some(fc),
            },
        ],
        true,
    );
    save(&chart, &out.join("scaling_pixels.png"))?;

    // 3. Lights.
    let total: Vec<(f64, f64)> = lights.iter().map(|r| (r.lights, r.render_s)).collect();
    let camera: Vec<(f64, f64)> = lights.iter().map(|r| (r.lights, r.camera_s())).collect();
    let (ft, fc) = (fit(&total), fit(&camera));
    for r in &lights {
        println!(
            "lights {}: render {:.3} s, camera part {:.3} s",
            r.lights,
            r.render_s,
            r.camera_s()
        );
    }
    println!(
        "lights fit: render = {:.3} s + {:.4} s/light (worst residual {:.0} %), camera = {:.3} s + {:.4} s/light (worst {:.0} %)",
        ft.0,
        ft.1,
        100.0 * worst_residual(&total, ft),
        fc.0,
        fc.1,
        100.0 * worst_residual(&camera, fc)
    );
    let x_max = lights.iter().map(|r| r.lights).fold(0.0, f64::max) + 1.0;
    let chart = line_chart(
        "RENDER TIME VS LIGHTS (SMALL MESH, 960X540, 1 SPP)",
        "LIGHTS",
        "SECONDS",
        x_max,
        &[
            Series {
                name: "RENDER (WITH SHADOW PASS)",
                color: PALETTE[0],
                points: total,
                line: Some(ft),
            },
            Series {
                name: "CAMERA PART (RENDER - SHADOW PASS)",
                color: PALETTE[3],
                points: camera,
                line: Some(fc),
            },
        ],
        false,
    );
    save(&chart, &out.join("scaling_lights.png"))?;
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("plot_scaling: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
