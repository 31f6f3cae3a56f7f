//! Procedural levels: a layout of obstacles plus distinct agent start and goal cells.

use super::{Cell, MazeFamily, MazeLayout, Move};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The share of cells an obstacle maze tries to block, in percent. Blocks that would cut the
/// free cells apart are skipped, so small or crowded mazes can end a little below it.
const OBSTACLE_PERCENT: usize = 30;
/// Wall segments tried per cell before generation settles for fewer obstacles; only tiny grids
/// (where most cells are needed to stay connected) ever get there.
const SEGMENT_TRIES_PER_CELL: usize = 20;

/// One maze as the agent finds it after a reset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Level {
    pub layout: MazeLayout,
    pub agent: Cell,
    pub goal: Cell,
}

impl Level {
    /// The level of `level_seed`: the same seed always gives the same level.
    pub fn generate(size: usize, family: MazeFamily, level_seed: u64) -> Self {
        let mut rng = StdRng::seed_from_u64(level_seed);
        let mut layout = MazeLayout::open(size);
        if family == MazeFamily::Obstacles {
            add_wall_segments(&mut layout, &mut rng);
        }
        let free: Vec<Cell> = layout.free_cells().collect();
        let agent = rng.random_range(0..free.len());
        // Draw the goal from the other cells: shift indices at or past the agent's up by one.
        let mut goal = rng.random_range(0..free.len() - 1);
        if goal >= agent {
            goal += 1;
        }
        Self {
            agent: free[agent],
            goal: free[goal],
            layout,
        }
    }
}

/// Blocks straight wall segments (1 to `size / 3` cells, from a random cell in a random
/// direction) until the obstacle share is reached, skipping any cell whose blocking would
/// disconnect the free cells. Segments rather than single cells give corridors and dead ends.
fn add_wall_segments(layout: &mut MazeLayout, rng: &mut StdRng) {
    let size = layout.size();
    let cells = size * size;
    let target = cells * OBSTACLE_PERCENT / 100;
    let longest = (size / 3).max(1);
    let mut blocked = 0;
    for _ in 0..SEGMENT_TRIES_PER_CELL * cells {
        if blocked >= target {
            break;
        }
        let mut cell = Some(Cell::new(
            rng.random_range(0..size),
            rng.random_range(0..size),
        ));
        let direction = Move::ALL[rng.random_range(0..Move::ALL.len())];
        for _ in 0..rng.random_range(1..=longest) {
            let Some(here) = cell else { break };
            if blocked < target && layout.block_keeping_connected(here) {
                blocked += 1;
            }
            cell = here.moved(direction, size);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAMILIES: [MazeFamily; 2] = [MazeFamily::Empty, MazeFamily::Obstacles];

    #[test]
    fn same_seed_gives_the_same_level_and_different_seeds_differ() {
        for family in FAMILIES {
            assert_eq!(
                Level::generate(12, family, 5),
                Level::generate(12, family, 5)
            );
            let levels: Vec<Level> = (0..20).map(|s| Level::generate(12, family, s)).collect();
            let distinct = levels
                .iter()
                .enumerate()
                .filter(|(i, level)| !levels[..*i].contains(level))
                .count();
            assert_eq!(distinct, levels.len(), "{family:?}");
        }
    }

    #[test]
    fn every_free_cell_reaches_the_goal_in_both_families_and_sizes_2_to_25() {
        for family in FAMILIES {
            for size in 2..=25 {
                for seed in 0..20 {
                    let level = Level::generate(size, family, seed);
                    let layout = &level.layout;
                    assert_ne!(level.agent, level.goal);
                    assert!(layout.is_free(level.agent) && layout.is_free(level.goal));
                    let distances = layout.distances_from(level.goal);
                    assert!(
                        layout
                            .free_cells()
                            .all(|cell| distances[layout.index(cell)].is_some()),
                        "{family:?} size {size} seed {seed}"
                    );
                }
            }
        }
    }

    #[test]
    fn obstacle_mazes_block_about_30_percent_and_empty_ones_nothing() {
        for seed in 0..10 {
            assert_eq!(
                Level::generate(15, MazeFamily::Empty, seed)
                    .layout
                    .free_cell_count(),
                225
            );
            let blocked = 225
                - Level::generate(15, MazeFamily::Obstacles, seed)
                    .layout
                    .free_cell_count();
            assert!((60..=67).contains(&blocked), "seed {seed}: {blocked}");
        }
    }
}
