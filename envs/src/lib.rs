//! Environments for perceptual-goals.
//!
//! A small Gymnasium-like [`Env`] trait, wrappers that change one thing ([`TimeLimit`], [`FixedReset`], [`Downscaled`]), and the
//! simulators of the dissertation's experiments (classic control, the robot face of [`face`]
//! with its human goal videos, the grid mazes of [`maze`], the coloured-room mazes of [`rooms`]
//! with their handshape and speech goals in [`goals`], the pouring videos of [`pouring`], and the
//! CoinRun-like side-scroller of [`platformer`]).
//! This crate knows nothing of learning and has no burn dependency, so it compiles fast and is
//! usable on its own.

mod acrobot;
mod cartpole;
mod colour;
mod downscaled;
mod env;
mod error;
pub mod face;
mod fixed_reset;
mod frame;
pub mod goals;
pub mod maze;
pub mod platformer;
pub mod pouring;
mod raster;
mod registry;
pub mod rooms;
mod time_limit;

pub use acrobot::{Acrobot, AcrobotState};
pub use cartpole::{CartPole, CartPoleState};
pub use downscaled::Downscaled;
pub use env::{Env, EnvSpec, Observation, ObservationSpace, Step};
pub use error::EnvError;
pub use face::{
    ActionUnit, Expression, FaceConfig, FaceState, HumanStyle, RobotFace, human_expression_video,
    render_human_face, render_robot_face,
};
pub use fixed_reset::FixedReset;
pub use frame::Frame;
pub use image::RgbImage;
pub use maze::{Maze, MazeConfig};
pub use platformer::{Difficulty, Platformer, PlatformerConfig};
pub use pouring::{PouringConfig, PouringVideo, render_pouring_video};
pub use registry::{ENV_NAMES, make};
pub use rooms::{RoomColour, Rooms, RoomsConfig, RoomsMaze};
pub use time_limit::TimeLimit;
