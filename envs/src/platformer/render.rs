//! The agent's view: a square window of the level that follows the agent, drawn straight into
//! a reused pixel buffer (tiles, then the coin, hazards and agent on top), with two grey
//! patches in the top-left corner whose brightness tells the x and y velocities, as CoinRun's
//! do.
//!
//! The sky shades along the level, from [`BACKGROUND_COLOUR`] at its left edge to
//! [`BACKGROUND_END_COLOUR`] at its right, as CoinRun's scrolling background pictures tell one
//! part of a level from another. Without it a view that follows the agent shows nothing of how
//! far it has come, and a value learned from pictures (PVO) has only the coin, half a view
//! ahead, to go by.

use super::level::COIN_RADIUS;
use super::{
    AGENT_HEIGHT, AGENT_WIDTH, JUMP_SPEED, MAX_FALL_SPEED, MAX_RUN_SPEED, PlatformerLevel,
    PlatformerState, Rect, SAW_RADIUS, Tile,
};
use image::Rgb;

/// Tiles across (and up) the view; as many as a level has rows, so the camera only scrolls
/// sideways.
pub const VIEW_TILES: f64 = super::LEVEL_HEIGHT as f64;

/// The sky at the level's left edge.
pub const BACKGROUND_COLOUR: Rgb<u8> = Rgb([24, 28, 56]);
/// The sky at the level's right edge, behind the coin.
pub const BACKGROUND_END_COLOUR: Rgb<u8> = Rgb([136, 28, 56]);
pub const GROUND_COLOUR: Rgb<u8> = Rgb([70, 160, 70]);
pub const CRATE_COLOUR: Rgb<u8> = Rgb([190, 125, 55]);
pub const WALL_COLOUR: Rgb<u8> = Rgb([70, 70, 80]);
pub const AGENT_COLOUR: Rgb<u8> = Rgb([80, 200, 255]);
pub const COIN_COLOUR: Rgb<u8> = Rgb([255, 215, 0]);
pub const SAW_COLOUR: Rgb<u8> = Rgb([230, 40, 40]);
pub const ENEMY_COLOUR: Rgb<u8> = Rgb([200, 60, 210]);

/// Draws views of `side` pixels into one buffer, so a step allocates nothing to draw.
#[derive(Debug, Clone)]
pub(super) struct Renderer {
    side: usize,
    /// Side of each velocity patch in pixels.
    patch: usize,
    /// HWC RGB bytes, top row first.
    pixels: Vec<u8>,
    /// The tile column under each pixel column and the sky's colour there, refilled per view.
    columns: Vec<(i64, Rgb<u8>)>,
}

/// Where the view sits in the level, and its scale.
struct Camera {
    left: f64,
    bottom: f64,
    pixels_per_tile: f64,
}

impl Renderer {
    /// Views `side` pixels square, with velocity patches `patch_sixteenths` of it wide.
    pub fn new(side: usize, patch_sixteenths: usize) -> Self {
        Self {
            side,
            patch: side * patch_sixteenths / 16,
            pixels: vec![0; side * side * 3],
            columns: vec![(0, BACKGROUND_COLOUR); side],
        }
    }

    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    pub fn side(&self) -> usize {
        self.side
    }

    /// Draws the view of `level` with the agent in `state`.
    pub fn draw(&mut self, level: &PlatformerLevel, state: &PlatformerState) {
        let side = self.side;
        let pixels_per_tile = side as f64 / VIEW_TILES;
        let highest_bottom = (level.height() as f64 - VIEW_TILES).max(0.0);
        let camera = Camera {
            left: state.x + AGENT_WIDTH / 2.0 - VIEW_TILES / 2.0,
            bottom: (state.y + AGENT_HEIGHT / 2.0 - VIEW_TILES / 2.0).clamp(0.0, highest_bottom),
            pixels_per_tile,
        };
        let width = level.width() as f64;
        for (px, column) in self.columns.iter_mut().enumerate() {
            let x = camera.left + (px as f64 + 0.5) / pixels_per_tile;
            *column = (x.floor() as i64, sky_colour(x / width));
        }
        for py in 0..side {
            let y = camera.bottom + (side as f64 - py as f64 - 0.5) / pixels_per_tile;
            let row = y.floor() as i64;
            let line = &mut self.pixels[py * side * 3..(py + 1) * side * 3];
            for (pixel, &(column, sky)) in line.chunks_exact_mut(3).zip(&self.columns) {
                pixel.copy_from_slice(&tile_colour(level.tile(column, row), sky).0);
            }
        }
        let (coin_x, coin_y) = level.coin();
        self.fill_disc(&camera, (coin_x, coin_y), COIN_RADIUS, COIN_COLOUR);
        for saw in level.saws() {
            self.fill_disc(&camera, (saw.x, saw.y), SAW_RADIUS, SAW_COLOUR);
        }
        for enemy in level.enemies() {
            self.fill_rect(&camera, enemy.body_at(state.tick), ENEMY_COLOUR);
        }
        self.fill_rect(&camera, state.body(), AGENT_COLOUR);
        self.draw_velocities(state);
    }

    /// The pixel ranges (columns, rows) whose centres lie in `rect`, clipped to the view.
    fn pixel_ranges(
        &self,
        camera: &Camera,
        rect: Rect,
    ) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let side = self.side as f64;
        let scale = camera.pixels_per_tile;
        // Pixel centre `p + 0.5` is inside `[a, b)` for `p` in `ceil(a - 0.5)..ceil(b - 0.5)`.
        let range = |a: f64, b: f64| {
            let start = (a - 0.5).ceil().clamp(0.0, side) as usize;
            let end = (b - 0.5).ceil().clamp(0.0, side) as usize;
            start..end.max(start)
        };
        let columns = range(
            (rect.left - camera.left) * scale,
            (rect.right - camera.left) * scale,
        );
        let rows = range(
            side - (rect.top - camera.bottom) * scale,
            side - (rect.bottom - camera.bottom) * scale,
        );
        (columns, rows)
    }

    fn fill_rect(&mut self, camera: &Camera, rect: Rect, colour: Rgb<u8>) {
        let (columns, rows) = self.pixel_ranges(camera, rect);
        for py in rows {
            let line = py * self.side * 3;
            for px in columns.clone() {
                self.pixels[line + px * 3..line + px * 3 + 3].copy_from_slice(&colour.0);
            }
        }
    }

    fn fill_disc(&mut self, camera: &Camera, centre: (f64, f64), radius: f64, colour: Rgb<u8>) {
        let bounds = Rect::around(centre.0, centre.1, radius);
        let (columns, rows) = self.pixel_ranges(camera, bounds);
        let scale = camera.pixels_per_tile;
        let (cx, cy) = (
            (centre.0 - camera.left) * scale,
            self.side as f64 - (centre.1 - camera.bottom) * scale,
        );
        let radius_squared = (radius * scale).powi(2);
        for py in rows {
            let dy = py as f64 + 0.5 - cy;
            let line = py * self.side * 3;
            for px in columns.clone() {
                let dx = px as f64 + 0.5 - cx;
                if dx * dx + dy * dy <= radius_squared {
                    self.pixels[line + px * 3..line + px * 3 + 3].copy_from_slice(&colour.0);
                }
            }
        }
    }

    /// Two squares, top left: x velocity then y velocity, mid grey at rest, white at the top
    /// speed right (up), black at the top speed left (down).
    fn draw_velocities(&mut self, state: &PlatformerState) {
        let patch = self.patch;
        let vertical_limit = JUMP_SPEED.max(MAX_FALL_SPEED);
        for (slot, share) in [
            (0, state.vx / MAX_RUN_SPEED),
            (1, state.vy / vertical_limit),
        ] {
            let grey = (127.5 + 127.5 * share.clamp(-1.0, 1.0)).round() as u8;
            for py in 0..patch {
                let start = (py * self.side + slot * patch) * 3;
                self.pixels[start..start + patch * 3].fill(grey);
            }
        }
    }
}

/// The sky `share` of the way along the level (clamped to its edges).
pub fn sky_colour(share: f64) -> Rgb<u8> {
    let share = share.clamp(0.0, 1.0);
    let (start, end) = (BACKGROUND_COLOUR.0, BACKGROUND_END_COLOUR.0);
    Rgb(std::array::from_fn(|channel| {
        (start[channel] as f64 + share * (end[channel] as f64 - start[channel] as f64)).round()
            as u8
    }))
}

fn tile_colour(tile: Tile, sky: Rgb<u8>) -> Rgb<u8> {
    match tile {
        Tile::Empty => sky,
        Tile::Ground => GROUND_COLOUR,
        Tile::Crate => CRATE_COLOUR,
        Tile::Wall => WALL_COLOUR,
    }
}
