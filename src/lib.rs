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
//!
//! ## Layers
//!
//! Each folder is one layer, and a layer uses only the layers listed before it:
//!
//! 1. [`stats`], [`figures`], [`io`], [`train`] (and [`device`]): statistics, pictures, files
//!    and training glue, which know nothing of reinforcement learning;
//! 2. [`rl`]: the replay buffer, the interaction loop, policies, evaluation;
//! 3. [`data`]: demonstrations, their recording and loading;
//! 4. [`dqn`]: the DQN trainer, whose reward and bootstrap target are plug-ins;
//! 5. [`imitation`]: BC, BCO and ILPO, learning from demonstrations;
//! 6. [`prf`], [`cdpr`], [`pvo`]: the dissertation's perceptual rewards and values, and the
//!    plug-ins that give them to the DQN;
//! 7. [`experiments`]: each chapter's tasks, runs, figures and report sections;
//! 8. `cli` (the `pgs` binary): argument parsing and the commands that call the layers above.
//!
//! The networks live in the [`models`] crate and the environments in [`envs`]; every layer may
//! use them.

pub mod cdpr;
pub mod data;
pub mod device;
pub mod dqn;
mod error;
pub mod experiments;
pub mod figures;
pub mod imitation;
pub mod io;
pub mod prf;
pub mod pvo;
pub mod rl;
pub mod stats;
pub mod train;

pub use error::{Error, Result};
pub use perceptual_goals_envs as envs;
pub use perceptual_goals_models as models;

/// Compiles the README's Rust examples as doctests, so they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
