//! Levels from seeds: a run of platforms at varying heights left to right, with pits between
//! some, crates on some and, in hard levels, saws and enemies on others; the coin waits on the
//! last platform.
//!
//! Every level can be won: a rise between neighbouring platforms is at most 2 tiles, a rise
//! across a pit at most 1 (none across wide ones), a crate stands a tile in from either end of
//! its platform so there is room to land before it, and pits are narrower than a running jump
//! (see [`super::physics`]). Hazards never stand on the first or last platform.

use super::{Difficulty, ENEMY_SIZE, Enemy, LEVEL_HEIGHT, PlatformerLevel, SAW_RADIUS, Saw, Tile};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::ops::RangeInclusive;

/// Length of the flat, safe platforms the agent starts on and the coin stands on.
const START_PLATFORM: usize = 4;
const END_PLATFORM: usize = 4;
const PLATFORM_LENGTH: RangeInclusive<usize> = 2..=6;
/// Heights of the ground's top; the highest leaves room above for a jump onto crates.
const GROUND_HEIGHT: RangeInclusive<usize> = 1..=6;
const START_HEIGHT: RangeInclusive<usize> = 2..=4;
/// The most a platform rises over its neighbour on the left.
const MAX_RISE: usize = 2;
/// The most the ground drops from one platform to the next.
const MAX_DROP: usize = 3;
/// Pits this wide never lead up.
const WIDE_PIT: usize = 4;
/// Shortest platform that holds a crate or a saw (with a free tile on each side).
const FEATURE_PLATFORM: usize = 3;
/// Shortest platform that an enemy patrols.
const ENEMY_PLATFORM: usize = 4;

/// How a difficulty shapes its levels.
struct LevelShape {
    width: RangeInclusive<usize>,
    pit_width: RangeInclusive<usize>,
    /// Chance that a pit comes before a platform.
    pit_chance: f64,
    /// Chances that a platform long enough holds a crate stack, a saw or an enemy (one at most).
    crate_chance: f64,
    crate_stack: RangeInclusive<usize>,
    saw_chance: f64,
    enemy_chance: f64,
}

const EASY: LevelShape = LevelShape {
    width: 40..=56,
    pit_width: 1..=3,
    pit_chance: 0.35,
    crate_chance: 0.35,
    crate_stack: 1..=1,
    saw_chance: 0.0,
    enemy_chance: 0.0,
};

const HARD: LevelShape = LevelShape {
    width: 64..=96,
    pit_width: 2..=5,
    pit_chance: 0.4,
    crate_chance: 0.25,
    crate_stack: 1..=2,
    saw_chance: 0.3,
    enemy_chance: 0.3,
};

/// The level of `level_seed` at `difficulty`.
pub(super) fn generate(difficulty: Difficulty, level_seed: u64) -> PlatformerLevel {
    let shape = match difficulty {
        Difficulty::Easy => &EASY,
        Difficulty::Hard => &HARD,
    };
    let mut rng = StdRng::seed_from_u64(level_seed);
    let width = rng.random_range(shape.width.clone());
    let mut level = PlatformerLevel {
        width,
        tiles: vec![Tile::Empty; width * LEVEL_HEIGHT],
        start: (0.0, 0.0),
        coin: (0.0, 0.0),
        saws: Vec::new(),
        enemies: Vec::new(),
    };
    let mut height = rng.random_range(START_HEIGHT);
    level.raise_ground(0, START_PLATFORM, height);
    level.start = (1.0 + (1.0 - super::AGENT_WIDTH) / 2.0, height as f64);
    let end = width - END_PLATFORM;
    let mut column = START_PLATFORM;
    while column < end {
        let pit = if rng.random_bool(shape.pit_chance) {
            rng.random_range(shape.pit_width.clone()).min(end - column)
        } else {
            0
        };
        column += pit;
        height = next_height(&mut rng, height, pit);
        let length = rng.random_range(PLATFORM_LENGTH).min(end - column);
        level.raise_ground(column, length, height);
        level.add_feature(&mut rng, shape, column, length, height);
        column += length;
    }
    level.raise_ground(end, END_PLATFORM, height);
    level.coin = (width as f64 - 1.5, height as f64 + 0.5);
    level
}

/// The height of the next platform, `pit` tiles past one at `height`.
fn next_height(rng: &mut StdRng, height: usize, pit: usize) -> usize {
    let rise = match pit {
        0 => MAX_RISE,
        p if p < WIDE_PIT => 1,
        _ => 0,
    };
    let lowest = height.saturating_sub(MAX_DROP).max(*GROUND_HEIGHT.start());
    let highest = (height + rise).min(*GROUND_HEIGHT.end());
    rng.random_range(lowest..=highest)
}

impl PlatformerLevel {
    /// Fills `length` columns from `column` with ground up to `height`.
    fn raise_ground(&mut self, column: usize, length: usize, height: usize) {
        self.fill(column..column + length, 0..height, Tile::Ground);
    }

    fn fill(&mut self, columns: std::ops::Range<usize>, rows: std::ops::Range<usize>, tile: Tile) {
        for row in rows {
            for col in columns.clone() {
                self.tiles[row * self.width + col] = tile;
            }
        }
    }

    /// Maybe puts a crate stack, a saw or an enemy on the platform of `length` columns from
    /// `column` whose top is at `height`.
    fn add_feature(
        &mut self,
        rng: &mut StdRng,
        shape: &LevelShape,
        column: usize,
        length: usize,
        height: usize,
    ) {
        if length < FEATURE_PLATFORM {
            return;
        }
        let roll: f64 = rng.random();
        let interior = column + 1..=column + length - 2;
        if roll < shape.crate_chance {
            let crate_width = rng.random_range(1..=(length - 2).min(2));
            let first = rng.random_range(column + 1..=column + length - 1 - crate_width);
            let stack = rng.random_range(shape.crate_stack.clone());
            self.fill(
                first..first + crate_width,
                height..height + stack,
                Tile::Crate,
            );
        } else if roll < shape.crate_chance + shape.saw_chance {
            let saw_column = rng.random_range(interior);
            self.saws.push(Saw {
                x: saw_column as f64 + 0.5,
                y: height as f64 + SAW_RADIUS,
            });
        } else if roll < shape.crate_chance + shape.saw_chance + shape.enemy_chance
            && length >= ENEMY_PLATFORM
        {
            let beat_start = column as f64;
            let beat_end = (column + length) as f64 - ENEMY_SIZE;
            self.enemies.push(Enemy {
                beat_start,
                beat_end,
                y: height as f64,
                phase: rng.random_range(0.0..2.0 * (beat_end - beat_start)),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DIFFICULTIES: [Difficulty; 2] = [Difficulty::Easy, Difficulty::Hard];

    #[test]
    fn same_seed_same_level_and_different_seeds_differ() {
        for difficulty in DIFFICULTIES {
            assert_eq!(generate(difficulty, 9), generate(difficulty, 9));
            let levels: Vec<PlatformerLevel> = (0..30).map(|s| generate(difficulty, s)).collect();
            for (i, level) in levels.iter().enumerate() {
                assert!(!levels[..i].contains(level), "{difficulty:?} seed {i}");
            }
        }
    }

    #[test]
    fn levels_keep_their_shape_bounds() {
        for difficulty in DIFFICULTIES {
            let shape = match difficulty {
                Difficulty::Easy => &EASY,
                Difficulty::Hard => &HARD,
            };
            for seed in 0..200 {
                let level = generate(difficulty, seed);
                assert!(shape.width.contains(&level.width()));
                let heights: Vec<usize> =
                    (0..level.width()).map(|c| level.ground_height(c)).collect();
                let mut pit = 0;
                for (column, pair) in heights.windows(2).enumerate() {
                    pit = if pair[1] == 0 { pit + 1 } else { 0 };
                    assert!(pit <= *shape.pit_width.end(), "seed {seed} column {column}");
                }
                // The start and end platforms are flat ground without hazards.
                let last = level.width() - 1;
                assert!(heights[..START_PLATFORM].iter().all(|&h| h == heights[0]));
                assert!(
                    heights[last + 1 - END_PLATFORM..]
                        .iter()
                        .all(|&h| h == heights[last])
                );
                let safe =
                    |x: f64| x > START_PLATFORM as f64 && x < (last + 1 - END_PLATFORM) as f64;
                assert!(level.saws().iter().all(|s| safe(s.x)));
                assert!(level.enemies().iter().all(|e| safe(e.beat_start + 0.5)));
                assert_eq!(level.tile(last as i64, heights[last] as i64), Tile::Empty);
                if difficulty == Difficulty::Easy {
                    assert!(level.saws().is_empty() && level.enemies().is_empty());
                }
            }
        }
        let hard: Vec<PlatformerLevel> = (0..50).map(|s| generate(Difficulty::Hard, s)).collect();
        assert!(hard.iter().any(|l| !l.saws().is_empty()));
        assert!(hard.iter().any(|l| !l.enemies().is_empty()));
    }
}
