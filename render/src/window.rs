//! The render window and its tiles: the pixel rectangles that the tile
//! renderer ([`crate::render()`]) and rasterized visibility
//! ([`crate::visible`]) both lay out, defined once below both of them.

/// Tile side in pixels: tiles are the unit of parallel work and of progress.
pub const TILE: u32 = 32;

/// A half-open pixel rectangle of the full image: columns `x0..x1`, rows
/// `y0..y1`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Window {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Window {
    /// Columns in the window.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Rows in the window.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Pixels in the window.
    #[must_use]
    pub fn pixels(&self) -> usize {
        self.width() as usize * self.height() as usize
    }

    /// The window cut into [`TILE`] × [`TILE`] tiles (smaller at the right
    /// and bottom edges), row-major from the top-left: tile `i` of a render
    /// is `tiles()[i]`, in the renderer and in the raster's bins alike.
    #[must_use]
    pub(crate) fn tiles(&self) -> Vec<Window> {
        let mut tiles = Vec::new();
        for y0 in (self.y0..self.y1).step_by(TILE as usize) {
            for x0 in (self.x0..self.x1).step_by(TILE as usize) {
                tiles.push(Window {
                    x0,
                    y0,
                    x1: (x0 + TILE).min(self.x1),
                    y1: (y0 + TILE).min(self.y1),
                });
            }
        }
        tiles
    }
}
