//! A small anti-aliased canvas over an `image::RgbImage`: discs, lines
//! (solid or dashed), filled rectangles, and text in a 5 × 7 bitmap font of
//! our own (upper case, digits and a little punctuation; lower case is drawn
//! as upper case).

use image::{Rgb, RgbImage};

pub type Color = [u8; 3];

pub const WHITE: Color = [255, 255, 255];
pub const BLACK: Color = [0, 0, 0];
pub const GREY: Color = [150, 150, 150];
pub const LIGHT_GREY: Color = [215, 215, 215];
pub const INK: Color = [40, 40, 40];

/// Distinct line colors for families of curves.
pub const PALETTE: [Color; 6] = [
    [200, 40, 30],
    [230, 130, 20],
    [40, 150, 60],
    [30, 120, 200],
    [110, 60, 180],
    [20, 20, 20],
];

pub struct Canvas {
    pub image: RgbImage,
}

impl Canvas {
    pub fn new(width: u32, height: u32, background: Color) -> Self {
        Self {
            image: RgbImage::from_pixel(width, height, Rgb(background)),
        }
    }

    pub fn width(&self) -> u32 {
        self.image.width()
    }

    pub fn height(&self) -> u32 {
        self.image.height()
    }

    /// Mixes `color` into pixel (x, y) with coverage `a` in [0, 1].
    pub fn blend(&mut self, x: i32, y: i32, color: Color, a: f32) {
        if x < 0 || y < 0 || x >= self.width() as i32 || y >= self.height() as i32 || a <= 0.0 {
            return;
        }
        let a = a.min(1.0);
        let p = self.image.get_pixel_mut(x as u32, y as u32);
        for c in 0..3 {
            p[c] = (p[c] as f32 * (1.0 - a) + color[c] as f32 * a).round() as u8;
        }
    }

    pub fn set(&mut self, x: i32, y: i32, color: Color) {
        self.blend(x, y, color, 1.0);
    }

    /// A disc of `radius` pixels at (x, y) with a one-pixel soft rim.
    pub fn disc(&mut self, x: f32, y: f32, radius: f32, color: Color) {
        let r = radius.ceil() as i32 + 1;
        let (cx, cy) = (x.floor() as i32, y.floor() as i32);
        for py in cy - r..=cy + r {
            for px in cx - r..=cx + r {
                let d = ((px as f32 + 0.5 - x).powi(2) + (py as f32 + 0.5 - y).powi(2)).sqrt();
                self.blend(px, py, color, (radius + 0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    /// A line of half-width `radius` from `a` to `b`.
    pub fn line(&mut self, a: (f32, f32), b: (f32, f32), color: Color, radius: f32) {
        let mut walked = 0.0;
        self.segment(a, b, color, radius, None, &mut walked);
    }

    /// A polyline, optionally dashed (`(on, off)` in pixels, running on
    /// across its segments).
    pub fn polyline(
        &mut self,
        points: &[(f32, f32)],
        color: Color,
        radius: f32,
        dash: Option<(f32, f32)>,
    ) {
        let mut walked = 0.0;
        for w in points.windows(2) {
            self.segment(w[0], w[1], color, radius, dash, &mut walked);
        }
    }

    fn segment(
        &mut self,
        a: (f32, f32),
        b: (f32, f32),
        color: Color,
        radius: f32,
        dash: Option<(f32, f32)>,
        walked: &mut f32,
    ) {
        let length = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let steps = (length * 3.0).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let t = k as f32 / steps as f32;
            let on = match dash {
                None => true,
                Some((on, off)) => (*walked + t * length) % (on + off) < on,
            };
            if on {
                self.disc(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1), radius, color);
            }
        }
        *walked += length;
    }

    /// A line from `a` to `b` with an arrowhead at `b`.
    pub fn arrow(&mut self, a: (f32, f32), b: (f32, f32), color: Color, radius: f32) {
        self.line(a, b, color, radius);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-6);
        let (ux, uy) = (dx / len, dy / len);
        let size = 6.0;
        for side in [-1.0f32, 1.0] {
            let tip = (
                b.0 - size * ux + side * 0.5 * size * -uy,
                b.1 - size * uy + side * 0.5 * size * ux,
            );
            self.line(b, tip, color, radius);
        }
    }

    /// Fills the rectangle [x0, x1) × [y0, y1).
    pub fn fill_rect(&mut self, x0: i32, y0: i32, x1: i32, y1: i32, color: Color) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.set(x, y, color);
            }
        }
    }

    /// Draws `text` with its top-left corner at (x, y), each font pixel
    /// `scale` × `scale`.
    pub fn text(&mut self, x: i32, y: i32, text: &str, scale: i32, color: Color) {
        let mut x = x;
        for ch in text.chars() {
            for (row, bits) in glyph(ch).iter().enumerate() {
                for col in 0..5 {
                    if bits & (0b10000 >> col) != 0 {
                        self.fill_rect(
                            x + col * scale,
                            y + row as i32 * scale,
                            x + (col + 1) * scale,
                            y + (row as i32 + 1) * scale,
                            color,
                        );
                    }
                }
            }
            x += 6 * scale;
        }
    }

    /// `text` centred horizontally on `cx`.
    pub fn text_centred(&mut self, cx: i32, y: i32, text: &str, scale: i32, color: Color) {
        self.text(cx - text_width(text, scale) / 2, y, text, scale, color);
    }
}

/// The width in pixels of `text` at `scale` (without the last gap).
pub fn text_width(text: &str, scale: i32) -> i32 {
    let n = text.chars().count() as i32;
    (6 * n - 1).max(0) * scale
}

/// The height of a line of text at `scale`.
pub const fn text_height(scale: i32) -> i32 {
    7 * scale
}

/// A 5 × 7 bitmap of `ch` (rows top to bottom, bit 4 the leftmost column);
/// unknown characters are blank.
pub fn glyph(ch: char) -> [u8; 7] {
    match ch.to_ascii_uppercase() {
        'A' => [0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'B' => [0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'D' => [0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'G' => [0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F],
        'H' => [0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'I' => [0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'J' => [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'M' => [0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'P' => [0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10],
        'Q' => [0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        'T' => [0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04],
        'W' => [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A],
        'X' => [0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11],
        'Y' => [0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04],
        'Z' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F],
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        ',' => [0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '=' => [0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00],
        '+' => [0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00],
        '(' => [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02],
        ')' => [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08],
        '/' => [0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00],
        ':' => [0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00],
        '<' => [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02],
        '>' => [0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08],
        '\'' => [0x0C, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00],
        '^' => [0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00],
        '_' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F],
        _ => [0; 7],
    }
}

/// A rectangle of the canvas mapped to a rectangle of data coordinates,
/// y up.
#[derive(Clone, Copy)]
pub struct Plot {
    /// Pixel rectangle: left, top, right, bottom.
    pub px: (f32, f32, f32, f32),
    /// Data rectangle: x0, x1 (left to right), y0, y1 (bottom to top).
    pub data: (f32, f32, f32, f32),
}

impl Plot {
    pub fn to_screen(self, x: f32, y: f32) -> (f32, f32) {
        let (l, t, r, b) = self.px;
        let (x0, x1, y0, y1) = self.data;
        (
            l + (r - l) * (x - x0) / (x1 - x0),
            b - (b - t) * (y - y0) / (y1 - y0),
        )
    }

    /// The data point at the centre of pixel (px, py).
    pub fn to_data(self, px: i32, py: i32) -> (f32, f32) {
        let (l, t, r, b) = self.px;
        let (x0, x1, y0, y1) = self.data;
        let (sx, sy) = (px as f32 + 0.5, py as f32 + 0.5);
        (
            x0 + (x1 - x0) * (sx - l) / (r - l),
            y0 + (y1 - y0) * (b - sy) / (b - t),
        )
    }

    /// The graph of `f` over the plot's x range, clipped to its y range.
    pub fn curve(
        &self,
        canvas: &mut Canvas,
        f: impl Fn(f32) -> f32,
        color: Color,
        radius: f32,
        dash: Option<(f32, f32)>,
    ) {
        let (x0, x1, y0, y1) = self.data;
        let n = 1200;
        let mut run: Vec<(f32, f32)> = Vec::new();
        let mut runs = Vec::new();
        for k in 0..=n {
            let x = x0 + (x1 - x0) * k as f32 / n as f32;
            let y = f(x);
            if y.is_finite() && y <= y1 + (y1 - y0) * 0.01 && y >= y0 - (y1 - y0) * 0.01 {
                run.push(self.to_screen(x, y));
            } else if !run.is_empty() {
                runs.push(std::mem::take(&mut run));
            }
        }
        runs.push(run);
        for r in runs.iter().filter(|r| r.len() > 1) {
            canvas.polyline(r, color, radius, dash);
        }
    }

    /// Axes along the left and bottom sides.
    pub fn axes(&self, canvas: &mut Canvas) {
        let (l, t, r, b) = self.px;
        canvas.line((l, b), (r, b), INK, 0.6);
        canvas.line((l, t), (l, b), INK, 0.6);
    }
}
