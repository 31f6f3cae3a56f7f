//! # perceptual-goals
//!
//! Agents that learn from what a goal *looks like* — an image, a video, a spectrogram, a sequence
//! of observations — instead of from a hand-written reward. This crate holds the machinery the
//! methods of "Emulation and Imitation via Perceptual Goal Specifications" stand on: a replay
//! buffer, a DQN whose reward and bootstrap target are plug-ins, demonstrations and their
//! loaders, behavioural cloning through burn's `Learner`, and the `pgs` command-line program.
//!
//! Everything takes an explicit burn [`Device`](burn::prelude::Device): NdArray or Flex on the
//! CPU, wgpu (feature `wgpu`) on a GPU.

pub mod adam;
pub mod atomic;
pub mod bc;
pub mod bco;
pub mod cdpr;
pub mod config_file;
pub mod data;
pub mod device;
pub mod dqn;
mod error;
pub mod evaluation;
pub mod experiments;
pub mod heat_map;
pub mod ilpo;
pub mod image_grid;
pub mod interaction;
pub mod learner;
pub mod module_file;
pub mod observations;
pub mod plot;
pub mod policy;
pub mod prf;
pub mod pvo;
pub mod rank_correlation;
pub mod replay;
pub mod run_output;
pub mod saved_policy;
pub mod schedule;
pub mod seeding;

pub use error::{Error, Result};
pub use perceptual_goals_envs as envs;
pub use perceptual_goals_models as models;

/// Compiles the README's Rust examples as doctests, so they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
