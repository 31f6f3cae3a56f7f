//! Eq. 29's training pairs on rooms mazes. Pair `i` is a state with the agent in a room of colour
//! `c` and a goal picture of `c`; pair `j` stands for any other goal: a state of the same maze with
//! the agent anywhere outside that room (another room or a corridor, so corridors learn a low
//! reward too) and a goal picture of another colour.

use super::GoalBank;
use super::training::PairSource;
use crate::Result;
use crate::rl::observations::rgb_batch;
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use perceptual_goals_envs::Env;
use perceptual_goals_envs::maze::{Cell, MazeSplit};
use perceptual_goals_envs::rooms::{RoomColour, Rooms, RoomsConfig, RoomsMaze};
use perceptual_goals_models::GoalPairs;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

/// One row of a batch: the maze, then each pair's agent cell, colour and goal sample.
#[derive(Debug, Clone)]
pub(super) struct PairSample {
    maze: usize,
    cell_i: Cell,
    colour_i: RoomColour,
    goal_i: usize,
    cell_j: Cell,
    colour_j: RoomColour,
    goal_j: usize,
}

/// The first `count` levels of `split`, each with the rooms its seed draws (one to three).
pub fn level_mazes(rooms: &RoomsConfig, split: MazeSplit, count: usize) -> Result<Vec<RoomsMaze>> {
    let config = RoomsConfig {
        split,
        goal_in_every_maze: false,
        ..rooms.clone()
    };
    let mut env = Rooms::new(config, RoomColour::Green)?;
    Ok((0..count as u64)
        .map(|level| {
            env.reset(level);
            env.maze().clone()
        })
        .collect())
}

fn pick<T: Copy>(items: &[T], rng: &mut StdRng) -> T {
    items[rng.random_range(0..items.len())]
}

/// `count` rows drawn uniformly: a maze, one of its rooms, a cell in it, then a cell outside it
/// and another colour; goal samples uniformly from `goal_samples` per colour.
pub(super) fn sample_pairs(
    mazes: &[RoomsMaze],
    goal_samples: usize,
    count: usize,
    seed: u64,
) -> Vec<PairSample> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let maze_index = rng.random_range(0..mazes.len());
            let maze = &mazes[maze_index];
            let room = maze.rooms()[rng.random_range(0..maze.rooms().len())];
            let inside: Vec<Cell> = room.cells().collect();
            let outside: Vec<Cell> = maze.free_cells().filter(|&c| !room.contains(c)).collect();
            let others: Vec<RoomColour> = RoomColour::ALL
                .into_iter()
                .filter(|&c| c != room.colour)
                .collect();
            PairSample {
                maze: maze_index,
                cell_i: pick(&inside, &mut rng),
                colour_i: room.colour,
                goal_i: rng.random_range(0..goal_samples),
                cell_j: pick(&outside, &mut rng),
                colour_j: pick(&others, &mut rng),
                goal_j: rng.random_range(0..goal_samples),
            }
        })
        .collect()
}

/// Renders the sampled rows into eq. 29's four image batches.
#[derive(Clone)]
pub(super) struct PairBatcher {
    pub mazes: Arc<Vec<RoomsMaze>>,
    pub goals: Arc<GoalBank>,
    pub cell_pixels: usize,
}

impl PairSource<PairSample> for PairBatcher {
    fn draw(&self, count: usize, seed: u64) -> Vec<PairSample> {
        sample_pairs(&self.mazes, self.goals.per_colour(), count, seed)
    }
}

impl Batcher<PairSample, GoalPairs> for PairBatcher {
    fn batch(&self, items: Vec<PairSample>, device: &Device) -> GoalPairs {
        let render = |cell_of: fn(&PairSample) -> Cell| {
            let pictures: Vec<_> = items
                .iter()
                .map(|s| self.mazes[s.maze].render(cell_of(s), self.cell_pixels))
                .collect();
            rgb_batch(&pictures, device).expect("every maze of a set has one size")
        };
        let goals = |goal_of: fn(&PairSample) -> (RoomColour, usize)| {
            let pictures = items.iter().map(|s| {
                let (colour, k) = goal_of(s);
                self.goals.picture(colour, k)
            });
            rgb_batch(pictures, device).expect("every picture of a bank has one size")
        };
        GoalPairs {
            states_i: render(|s| s.cell_i),
            goals_i: goals(|s| (s.colour_i, s.goal_i)),
            states_j: render(|s| s.cell_j),
            goals_j: goals(|s| (s.colour_j, s.goal_j)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_i_is_in_its_room_and_pair_j_is_elsewhere_with_another_colour() {
        let mazes = level_mazes(&RoomsConfig::default(), MazeSplit::Train, 10).unwrap();
        let samples = sample_pairs(&mazes, 4, 300, 0);
        for s in &samples {
            let maze = &mazes[s.maze];
            assert_eq!(maze.room_of(s.cell_i), Some(s.colour_i));
            assert_ne!(maze.room_of(s.cell_j), Some(s.colour_i));
            assert!(maze.layout().is_free(s.cell_j));
            assert_ne!(s.colour_j, s.colour_i);
            assert!(s.goal_i < 4 && s.goal_j < 4);
        }
        // Every colour is a positive sometimes, and corridors are negatives sometimes.
        for colour in RoomColour::ALL {
            assert!(samples.iter().any(|s| s.colour_i == colour));
        }
        assert!(
            samples
                .iter()
                .any(|s| mazes[s.maze].room_of(s.cell_j).is_none())
        );
    }
}
