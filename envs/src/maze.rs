//! Procedural grid mazes seen from above, with an A* expert: the environments of the
//! dissertation's "Perceptual Values from Observation" experiments (chapter 6), where a value
//! network learns from maze images and a DQN is tested on mazes it never saw.
//!
//! [`Maze`] is the environment, [`MazeConfig`] its settings, [`MazeSplit`] keeps train,
//! validation and test levels apart, and [`MazeExpert`] / [`record_demonstration`] give (optionally
//! imperfect) observation-only demonstrations.

mod astar;
mod config;
mod env;
mod expert;
mod generation;
mod grid;
mod seeds;

pub use astar::{optimal_move, shortest_path};
pub use config::{MAX_IMAGE_SIDE, MAX_MAZE_SIZE, MazeConfig, MazeFamily};
pub use env::{AGENT_COLOR, GOAL_COLOR, GOAL_REWARD, Maze, OBSTACLE_COLOR};
pub use expert::{Demonstration, ExpertOptions, MazeExpert, record_demonstration};
pub use grid::{Cell, MazeLayout, Move};
pub use seeds::MazeSplit;
