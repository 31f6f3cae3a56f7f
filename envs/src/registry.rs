//! Makes environments by name, with their standard wrappers.

use crate::face::{Expression, FaceConfig, RobotFace};
use crate::maze::{Maze, MazeConfig, MazeFamily};
use crate::platformer::{Difficulty, Platformer, PlatformerConfig};
use crate::rooms::{RoomColour, Rooms, RoomsConfig};
use crate::{Acrobot, CartPole, Env, EnvError, TimeLimit};

/// Every name [`make`] accepts.
pub const ENV_NAMES: &[&str] = &[
    "cartpole",
    "acrobot",
    "maze",
    "maze-obstacles",
    "face-happiness",
    "face-surprise",
    "rooms-green",
    "rooms-blue",
    "rooms-yellow",
    "platformer-easy",
    "platformer-hard",
];

/// The named environment: the classic-control tasks wrapped in their Gymnasium time limit (500
/// steps for both v1 tasks); the mazes are [`MazeConfig::default`]'s 10x10 training mazes, empty
/// or with obstacles, which truncate themselves at their step limit; the faces are
/// [`FaceConfig::default`]'s 64-pixel robot face learning happiness or surprise in 10 steps; the
/// rooms are [`RoomsConfig::default`]'s 15x15 training mazes, each with the named goal room, in
/// 50-step episodes; the platformers are [`PlatformerConfig::default`]'s CoinRun-like 64-pixel
/// views of 500 easy or hard training levels, in 1000-step episodes.
pub fn make(name: &str) -> Result<Box<dyn Env>, EnvError> {
    match name {
        "cartpole" | "CartPole-v1" => Ok(Box::new(TimeLimit::new(CartPole::new(), 500))),
        "acrobot" | "Acrobot-v1" => Ok(Box::new(TimeLimit::new(Acrobot::new(), 500))),
        "maze" => Ok(Box::new(Maze::new(MazeConfig::default())?)),
        "maze-obstacles" => Ok(Box::new(Maze::new(MazeConfig {
            family: MazeFamily::Obstacles,
            ..MazeConfig::default()
        })?)),
        "face-happiness" => Ok(Box::new(RobotFace::new(
            FaceConfig::default(),
            Expression::Happiness,
        )?)),
        "face-surprise" => Ok(Box::new(RobotFace::new(
            FaceConfig::default(),
            Expression::Surprise,
        )?)),
        "rooms-green" | "rooms-blue" | "rooms-yellow" => {
            let goal: RoomColour = name["rooms-".len()..].parse()?;
            Ok(Box::new(Rooms::new(RoomsConfig::default(), goal)?))
        }
        "platformer-easy" | "platformer-hard" => {
            let difficulty = if name == "platformer-easy" {
                Difficulty::Easy
            } else {
                Difficulty::Hard
            };
            Ok(Box::new(Platformer::new(PlatformerConfig {
                difficulty,
                ..PlatformerConfig::default()
            })?))
        }
        _ => Err(EnvError::UnknownEnv {
            name: name.to_string(),
            known: ENV_NAMES.join(", "),
        }),
    }
}
