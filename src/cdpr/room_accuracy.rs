//! `room_accuracy`: how often a learned reward favours the goal's room, over unseen mazes, every
//! goal each maze offers and unseen goal samples.

use super::{GoalBank, GoalReward, reward_map};
use crate::Result;
use burn::prelude::*;
use perceptual_goals_envs::rooms::RoomsMaze;

/// The share of (maze, goal colour present in it, goal sample among the first `samples` of
/// `goals`) whose highest-mean-reward room is the goal's room. Mazes with a single room are
/// left out: there any reward would pick the right room.
pub fn room_accuracy(
    reward: &dyn GoalReward,
    mazes: &[RoomsMaze],
    goals: &GoalBank,
    samples: usize,
    cell_pixels: usize,
    device: &Device,
) -> Result<f64> {
    let samples = samples.min(goals.per_colour());
    let (mut right, mut total) = (0usize, 0usize);
    for maze in mazes.iter().filter(|m| m.rooms().len() >= 2) {
        for colour in maze.rooms_present() {
            for k in 0..samples {
                let context = maze.render(maze.evaluation_start(colour), cell_pixels);
                let goal = reward.encode_goal(goals.picture(colour, k), &context, device)?;
                let map = reward_map(reward, maze, &goal, cell_pixels, device);
                right += usize::from(map.best_room(maze) == colour);
                total += 1;
            }
        }
    }
    Ok(if total == 0 {
        0.0
    } else {
        right as f64 / total as f64
    })
}
