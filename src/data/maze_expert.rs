//! Observation-only demonstration episodes from the maze's A* expert.

use super::Episode;
use crate::Result;
use perceptual_goals_envs::Observation;
use perceptual_goals_envs::maze::{ExpertOptions, Maze, record_demonstration};

/// One A* demonstration on `maze`'s level `seed`, as an episode of images without actions.
pub fn record_maze_episode(maze: &mut Maze, seed: u64, options: ExpertOptions) -> Result<Episode> {
    let demo = record_demonstration(maze, seed, options)?;
    Ok(Episode {
        observations: demo
            .observations
            .into_iter()
            .map(Observation::Image)
            .collect(),
        actions: None,
        episode_return: None,
    })
}
