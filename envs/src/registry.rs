//! Makes environments by name, with their standard wrappers.

use crate::maze::{Maze, MazeConfig, MazeFamily};
use crate::{Acrobot, CartPole, Env, EnvError, TimeLimit};

/// Every name [`make`] accepts.
pub const ENV_NAMES: &[&str] = &["cartpole", "acrobot", "maze", "maze-obstacles"];

/// The named environment: the classic-control tasks wrapped in their Gymnasium time limit (500
/// steps for both v1 tasks); the mazes are [`MazeConfig::default`]'s 10x10 training mazes, empty
/// or with obstacles, which truncate themselves at their step limit.
pub fn make(name: &str) -> Result<Box<dyn Env>, EnvError> {
    match name {
        "cartpole" | "CartPole-v1" => Ok(Box::new(TimeLimit::new(CartPole::new(), 500))),
        "acrobot" | "Acrobot-v1" => Ok(Box::new(TimeLimit::new(Acrobot::new(), 500))),
        "maze" => Ok(Box::new(Maze::new(MazeConfig::default())?)),
        "maze-obstacles" => Ok(Box::new(Maze::new(MazeConfig {
            family: MazeFamily::Obstacles,
            ..MazeConfig::default()
        })?)),
        _ => Err(EnvError::UnknownEnv {
            name: name.to_string(),
            known: ENV_NAMES.join(", "),
        }),
    }
}
