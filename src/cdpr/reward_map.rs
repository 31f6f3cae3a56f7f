//! A learned reward over every agent position of a rooms maze (Fig. 16), and the room it favours.

use super::GoalReward;
use crate::rl::observations::rgb_batch;
use burn::prelude::*;
use perceptual_goals_envs::rooms::{RoomColour, RoomsMaze};

/// States scored per forward pass.
const CHUNK: usize = 256;

/// The reward at every cell of a maze for one goal picture, row-major; `None` on walls.
#[derive(Debug, Clone, PartialEq)]
pub struct RewardMap {
    pub size: usize,
    pub rewards: Vec<Option<f32>>,
}

/// Places the agent on every free cell of `maze` and scores each picture against `goal`, an
/// encoding from [`GoalReward::encode_goal`].
pub fn reward_map(
    reward: &dyn GoalReward,
    maze: &RoomsMaze,
    goal: &Tensor<2>,
    cell_pixels: usize,
    device: &Device,
) -> RewardMap {
    let cells: Vec<_> = maze.free_cells().collect();
    let mut scores = Vec::with_capacity(cells.len());
    for chunk in cells.chunks(CHUNK) {
        let pictures: Vec<_> = chunk.iter().map(|&c| maze.render(c, cell_pixels)).collect();
        let states = rgb_batch(&pictures, device).expect("one maze renders one size");
        scores.extend(reward.rewards(states, goal).into_data().iter::<f32>());
    }
    let layout = maze.layout();
    let mut rewards = vec![None; maze.size() * maze.size()];
    for (cell, score) in cells.iter().zip(scores) {
        rewards[layout.index(*cell)] = Some(score);
    }
    RewardMap {
        size: maze.size(),
        rewards,
    }
}

impl RewardMap {
    /// The mean reward over the cells of `colour`'s room; `None` if the maze has none.
    pub fn room_mean(&self, maze: &RoomsMaze, colour: RoomColour) -> Option<f64> {
        let room = maze.room(colour)?;
        let layout = maze.layout();
        let rewards: Vec<f64> = room
            .cells()
            .filter_map(|cell| self.rewards[layout.index(cell)])
            .map(f64::from)
            .collect();
        Some(crate::stats::statistics::mean(&rewards))
    }

    /// The room with the highest mean reward (section 5.5.2's reading of Fig. 16).
    pub fn best_room(&self, maze: &RoomsMaze) -> RoomColour {
        maze.rooms()
            .iter()
            .map(|room| {
                (
                    room.colour,
                    self.room_mean(maze, room.colour).unwrap_or(f64::MIN),
                )
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a rooms maze has at least one room")
            .0
    }
}
