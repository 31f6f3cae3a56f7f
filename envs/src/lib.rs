//! Environments for perceptual-goals.
//!
//! A small Gymnasium-like [`Env`] trait, wrappers that change one thing ([`TimeLimit`]), and the
//! simulators of the dissertation's experiments (classic control, the grid mazes of [`maze`],
//! and the pouring videos of [`pouring`]). This crate knows nothing of learning and has no burn
//! dependency, so it compiles fast and is usable on its own.

mod acrobot;
mod cartpole;
mod env;
mod error;
mod frame;
pub mod maze;
pub mod pouring;
mod raster;
mod registry;
mod time_limit;

pub use acrobot::{Acrobot, AcrobotState};
pub use cartpole::{CartPole, CartPoleState};
pub use env::{Env, EnvSpec, Observation, ObservationSpace, Step};
pub use error::EnvError;
pub use frame::Frame;
pub use image::RgbImage;
pub use maze::{Maze, MazeConfig};
pub use pouring::{PouringConfig, PouringVideo, render_pouring_video};
pub use registry::{ENV_NAMES, make};
pub use time_limit::TimeLimit;
