//! One generated level: its tiles, the agent's start, the coin and the hazards.

use super::generation::generate;
use super::{Difficulty, Enemy, Rect, Saw};

/// Rows of tiles in every level; the camera shows them all, so it only scrolls sideways.
pub const LEVEL_HEIGHT: usize = 12;
/// Radius of the coin in tiles.
pub(super) const COIN_RADIUS: f64 = 0.35;

/// What fills one tile of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Tile {
    Empty,
    /// A platform, from its top down to the bottom of the level.
    Ground,
    /// A crate standing on a platform.
    Crate,
    /// The walls left and right of the level, which keep the agent in.
    Wall,
}

impl Tile {
    pub fn is_solid(self) -> bool {
        !matches!(self, Tile::Empty)
    }
}

/// A level on a grid of unit tiles: column 0 at the left, row 0 at the bottom. Columns without
/// ground are pits; the agent dies when it falls below row 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatformerLevel {
    pub(super) width: usize,
    /// Row-major from the bottom row, `width * LEVEL_HEIGHT` tiles.
    pub(super) tiles: Vec<Tile>,
    /// The bottom-left corner of the agent at the start.
    pub(super) start: (f64, f64),
    /// The centre of the coin.
    pub(super) coin: (f64, f64),
    pub(super) saws: Vec<Saw>,
    pub(super) enemies: Vec<Enemy>,
}

impl PlatformerLevel {
    /// The level of `level_seed` at `difficulty`: the same seed always gives the same level.
    pub fn generate(difficulty: Difficulty, level_seed: u64) -> Self {
        generate(difficulty, level_seed)
    }

    /// Columns of tiles, the walls not included.
    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        LEVEL_HEIGHT
    }

    /// The tile at `(column, row)`: walls left and right of the level, open sky above it and
    /// the open pit below it.
    pub fn tile(&self, column: i64, row: i64) -> Tile {
        if column < 0 || column >= self.width as i64 {
            Tile::Wall
        } else if row < 0 || row >= LEVEL_HEIGHT as i64 {
            Tile::Empty
        } else {
            self.tiles[row as usize * self.width + column as usize]
        }
    }

    /// The height of the ground's top in `column` (0 over a pit); crates not included.
    pub fn ground_height(&self, column: usize) -> usize {
        (0..LEVEL_HEIGHT)
            .take_while(|&row| self.tiles[row * self.width + column] == Tile::Ground)
            .count()
    }

    /// Where the agent's bottom-left corner starts.
    pub fn start(&self) -> (f64, f64) {
        self.start
    }

    /// The centre of the coin.
    pub fn coin(&self) -> (f64, f64) {
        self.coin
    }

    /// The box the agent must touch to collect the coin.
    pub fn coin_box(&self) -> Rect {
        Rect::around(self.coin.0, self.coin.1, COIN_RADIUS)
    }

    pub fn saws(&self) -> &[Saw] {
        &self.saws
    }

    pub fn enemies(&self) -> &[Enemy] {
        &self.enemies
    }
}
