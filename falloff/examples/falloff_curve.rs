//! Draws appendix B's picture: the plain inverse power law `K (L/d)^α`
//! (solid, clipped at the top of the plot) beside the smoothly clamped
//! curve of [`falloff::DistanceFalloff`] (dashed), which leaves the power
//! law at the canonical distance `L` with the same value and slope and
//! rises to the maximum intensity `M` at the light.
//!
//! ```sh
//! cargo run -p falloff --example falloff_curve -- [out.png]
//! ```
//!
//! Writes a 640x400 PNG (default `falloff_curve.png`). Parameters: K = 1,
//! M = 4, L = 1, α = 2. Grey guides mark `d = L` and the levels `K` and
//! `M`; the axes run over `d` in [0, 4L] and `I` in [0, 1.25 M].

use falloff::DistanceFalloff;
use image::{Rgb, RgbImage};

const WIDTH: u32 = 640;
const HEIGHT: u32 = 400;
/// The plot rectangle, in pixels: left, top, right, bottom.
const PLOT: (f32, f32, f32, f32) = (56.0, 16.0, 624.0, 360.0);

const K: f32 = 1.0;
const M: f32 = 4.0;
const L: f32 = 1.0;
const ALPHA: f32 = 2.0;
const D_MAX: f32 = 4.0 * L;
const I_MAX: f32 = 1.25 * M;

const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const GREY: Rgb<u8> = Rgb([170, 170, 170]);
const SOLID: Rgb<u8> = Rgb([20, 60, 170]);
const DASHED: Rgb<u8> = Rgb([210, 60, 20]);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "falloff_curve.png".to_owned());
    let clamp = DistanceFalloff::new(K, M, L, ALPHA)?;
    let image = draw(&clamp);
    image.save(&path)?;
    println!("wrote {path}");
    Ok(())
}

/// How a line is drawn: its color, disc radius (pixels), dashes (`(on,
/// off)` lengths in pixels) and whether it is clipped to the plot.
#[derive(Clone, Copy)]
struct Pen {
    color: Rgb<u8>,
    radius: f32,
    dash: Option<(f32, f32)>,
    clip: bool,
}

impl Pen {
    /// An unclipped pen.
    fn new(color: Rgb<u8>, radius: f32, dash: Option<(f32, f32)>) -> Self {
        Self {
            color,
            radius,
            dash,
            clip: false,
        }
    }
}

/// The whole picture.
fn draw(clamp: &DistanceFalloff) -> RgbImage {
    let mut canvas = Canvas::new();
    let (left, top, right, bottom) = PLOT;

    // Guides: d = L, and the levels K and M.
    let (xl, _) = to_screen(L, 0.0);
    canvas.line(
        (xl, top),
        (xl, bottom),
        Pen::new(GREY, 0.6, Some((4.0, 4.0))),
    );
    for level in [K, M] {
        let (_, y) = to_screen(0.0, level);
        canvas.line((left, y), (right, y), Pen::new(GREY, 0.6, Some((4.0, 4.0))));
    }

    // The plain power law, from where it leaves the top of the plot
    // (clipped pixel by pixel) to the right edge; then the clamp over it,
    // so that beyond L, where they coincide, the dashes show on the line.
    let d_top = L * (K / (1.1 * I_MAX)).powf(1.0 / ALPHA);
    let plain = |d: f32| K * (L / d).powf(ALPHA);
    canvas.curve(d_top, D_MAX, plain, SOLID, None);
    canvas.curve(
        0.0,
        D_MAX,
        |d| clamp.intensity(d),
        DASHED,
        Some((12.0, 7.0)),
    );

    // Axes, drawn last so that the curves do not cover them.
    canvas.line((left, bottom), (right, bottom), Pen::new(BLACK, 0.8, None));
    canvas.line((left, top), (left, bottom), Pen::new(BLACK, 0.8, None));
    for i in 0..=4 {
        let (x, _) = to_screen(i as f32 * L, 0.0);
        canvas.line((x, bottom), (x, bottom + 5.0), Pen::new(BLACK, 0.6, None));
    }
    for level in [K, M] {
        let (_, y) = to_screen(0.0, level);
        canvas.line((left - 5.0, y), (left, y), Pen::new(BLACK, 0.6, None));
    }

    // Labels in a tiny hand-made bitmap font.
    let (x0, _) = to_screen(0.0, 0.0);
    canvas.text(x0 - 3.0, bottom + 10.0, "0");
    canvas.text(xl - 3.0, bottom + 10.0, "L");
    canvas.text(right - 12.0, bottom + 10.0, "d");
    let (_, yk) = to_screen(0.0, K);
    let (_, ym) = to_screen(0.0, M);
    canvas.text(left - 20.0, yk - 6.0, "K");
    canvas.text(left - 20.0, ym - 6.0, "M");
    canvas.text(left - 40.0, top, "I");
    canvas.image
}

/// (d, I) to pixel coordinates.
fn to_screen(d: f32, i: f32) -> (f32, f32) {
    let (left, top, right, bottom) = PLOT;
    (
        left + (right - left) * d / D_MAX,
        bottom - (bottom - top) * i / I_MAX,
    )
}

struct Canvas {
    image: RgbImage,
}

impl Canvas {
    fn new() -> Self {
        Self {
            image: RgbImage::from_pixel(WIDTH, HEIGHT, WHITE),
        }
    }

    /// A disc of `radius` at (x, y), with a one-pixel soft rim; with `clip`,
    /// only inside the plot rectangle.
    fn dot(&mut self, x: f32, y: f32, radius: f32, color: Rgb<u8>, clip: bool) {
        let (left, top, right, bottom) = PLOT;
        let r = radius.ceil() as i32 + 1;
        for py in (y as i32 - r)..=(y as i32 + r) {
            for px in (x as i32 - r)..=(x as i32 + r) {
                if px < 0 || py < 0 || px >= WIDTH as i32 || py >= HEIGHT as i32 {
                    continue;
                }
                let (cx, cy) = (px as f32 + 0.5, py as f32 + 0.5);
                if clip && (cx < left || cx > right || cy < top || cy > bottom) {
                    continue;
                }
                let dist = ((cx - x).powi(2) + (cy - y).powi(2)).sqrt();
                let cover = (radius + 0.5 - dist).clamp(0.0, 1.0);
                if cover > 0.0 {
                    let p = self.image.get_pixel_mut(px as u32, py as u32);
                    for c in 0..3 {
                        let ink = p[c] as f32 * (1.0 - cover) + color[c] as f32 * cover;
                        p[c] = ink.round() as u8;
                    }
                }
            }
        }
    }

    /// A straight line drawn with `pen`.
    fn line(&mut self, a: (f32, f32), b: (f32, f32), pen: Pen) {
        self.segment(a, b, pen, &mut 0.0);
    }

    /// Stamps `pen`'s discs every half pixel from `a` to `b`; `walked`
    /// carries the arc length so that dashes run on across segments.
    fn segment(&mut self, a: (f32, f32), b: (f32, f32), pen: Pen, walked: &mut f32) {
        let Pen {
            color,
            radius,
            dash,
            clip,
        } = pen;
        let length = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let steps = (length * 2.0).ceil().max(1.0) as usize;
        for k in 0..steps {
            let t = k as f32 / steps as f32;
            let on = match dash {
                None => true,
                Some((on, off)) => (*walked + t * length) % (on + off) < on,
            };
            if on {
                let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                self.dot(x, y, radius, color, clip);
            }
        }
        *walked += length;
    }

    /// The graph of `f` over [d0, d1], clipped to the plot.
    fn curve(
        &mut self,
        d0: f32,
        d1: f32,
        f: impl Fn(f32) -> f32,
        color: Rgb<u8>,
        dash: Option<(f32, f32)>,
    ) {
        const SAMPLES: usize = 4000;
        let pen = Pen {
            color,
            radius: 1.4,
            dash,
            clip: true,
        };
        let mut walked = 0.0;
        let mut previous = to_screen(d0, f(d0));
        for k in 1..=SAMPLES {
            let d = d0 + (d1 - d0) * k as f32 / SAMPLES as f32;
            let next = to_screen(d, f(d));
            self.segment(previous, next, pen, &mut walked);
            previous = next;
        }
    }

    /// Draws `text` (letters of [`glyph`] only) with its top-left corner at
    /// (x, y), each font pixel 2x2.
    fn text(&mut self, x: f32, y: f32, text: &str) {
        let mut x = x;
        for ch in text.chars() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                for col in 0..5 {
                    if bits & (0b10000 >> col) != 0 {
                        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                            let px = (x as i32 + 2 * col + dx) as u32;
                            let py = (y as i32 + 2 * row as i32 + dy) as u32;
                            if px < WIDTH && py < HEIGHT {
                                self.image.put_pixel(px, py, BLACK);
                            }
                        }
                    }
                }
            }
            x += 12.0;
        }
    }
}

/// A 5x7 bitmap of the few letters the plot uses.
fn glyph(ch: char) -> [u8; 7] {
    match ch {
        '0' => [
            0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110,
        ],
        'L' => [
            0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111,
        ],
        'K' => [
            0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001,
        ],
        'M' => [
            0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001,
        ],
        'I' => [
            0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110,
        ],
        'd' => [
            0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10011, 0b01101,
        ],
        _ => [0; 7],
    }
}
