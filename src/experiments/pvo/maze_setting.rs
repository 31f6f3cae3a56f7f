//! The dissertation's maze setting (§6.4.0.2): A* demonstrations on mazes of sizes 4 to 20,
//! values scored on unseen 25x25 mazes. Every maze is drawn on one 25x25-cell canvas, one pixel
//! per cell, at a place drawn from its level, so one value network sees every size and every
//! part of the canvas.

use crate::Result;
use crate::data::{Demonstrations, record_maze_episode};
use crate::pvo::{ValueMap, value_map};
use burn::prelude::*;
use perceptual_goals_envs::Env;
use perceptual_goals_envs::Observation;
use perceptual_goals_envs::maze::{
    ExpertOptions, GOAL_COLOR, Maze, MazeConfig, MazeFamily, MazeSplit,
};
use perceptual_goals_models::ValueNetwork;
use std::ops::RangeInclusive;

/// The canvas side in cells: the unseen test size.
pub const CANVAS_CELLS: usize = 25;
/// The maze sizes demonstrations are recorded on.
pub const TRAINING_SIZES: RangeInclusive<usize> = 4..=20;

/// A maze of `size` in `family` and `split`, drawn on the shared canvas.
pub fn maze_config(size: usize, family: MazeFamily, split: MazeSplit) -> MazeConfig {
    MazeConfig {
        size,
        family,
        split,
        cell_pixels: 1,
        canvas_cells: Some(CANVAS_CELLS),
        place_randomly: true,
        ..MazeConfig::default()
    }
}

/// `episodes` A* demonstrations on training levels, the sizes of [`TRAINING_SIZES`] in turn.
pub fn maze_demonstrations(
    family: MazeFamily,
    episodes: usize,
    expert: ExpertOptions,
) -> Result<Demonstrations> {
    let mut mazes: Vec<Maze> = TRAINING_SIZES
        .map(|size| Maze::new(maze_config(size, family, MazeSplit::Train)))
        .collect::<std::result::Result<_, _>>()?;
    let count = mazes.len();
    let recorded = (0..episodes)
        .map(|i| record_maze_episode(&mut mazes[i % count], i as u64, expert))
        .collect::<Result<Vec<_>>>()?;
    let name = mazes[0].spec().name;
    Demonstrations::new(recorded, Some(name), &|i| format!("A* episode {i}").into())
}

/// The share of maze demonstrations that end on their goal: their last picture no longer shows
/// the goal, which the agent hides once on it.
pub fn goal_reached_share(demos: &Demonstrations) -> f64 {
    let reached = demos
        .episodes
        .iter()
        .filter(|episode| match episode.observations.last() {
            Some(Observation::Image(frame)) => !frame.pixels.chunks(3).any(|p| p == GOAL_COLOR.0),
            _ => false,
        })
        .count();
    reached as f64 / demos.episodes.len().max(1) as f64
}

/// Value maps of the first `count` unseen levels of `size` in `split`.
pub fn unseen_value_maps(
    value: &ValueNetwork,
    family: MazeFamily,
    size: usize,
    split: MazeSplit,
    count: usize,
    device: &Device,
) -> Result<Vec<ValueMap>> {
    let mut maze = Maze::new(maze_config(size, family, split))?;
    (0..count as u64)
        .map(|level| {
            maze.reset(level);
            value_map(&mut maze, value, device)
        })
        .collect()
}
