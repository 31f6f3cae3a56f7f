//! The environment interface every simulator implements and every learner consumes.

use crate::Frame;
use image::RgbImage;
use serde::{Deserialize, Serialize};

/// What an agent sees: a vector of f32 (classic control) or an image of u8 (HWC).
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    Vector(Vec<f32>),
    Image(Frame),
}

impl Observation {
    /// The vector of a vector observation, `None` for an image.
    pub fn as_vector(&self) -> Option<&[f32]> {
        match self {
            Observation::Vector(v) => Some(v),
            Observation::Image(_) => None,
        }
    }

    /// The frame of an image observation, `None` for a vector.
    pub fn as_image(&self) -> Option<&Frame> {
        match self {
            Observation::Vector(_) => None,
            Observation::Image(f) => Some(f),
        }
    }

    /// The space this observation belongs to (its kind and shape).
    pub fn space(&self) -> ObservationSpace {
        match self {
            Observation::Vector(v) => ObservationSpace::Vector { dim: v.len() },
            Observation::Image(f) => ObservationSpace::Image {
                height: f.height,
                width: f.width,
                channels: f.channels,
            },
        }
    }
}

/// The kind and shape of an environment's observations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ObservationSpace {
    Vector {
        dim: usize,
    },
    Image {
        height: usize,
        width: usize,
        channels: usize,
    },
}

impl ObservationSpace {
    /// Number of scalars in one observation.
    pub fn len(&self) -> usize {
        match *self {
            ObservationSpace::Vector { dim } => dim,
            ObservationSpace::Image {
                height,
                width,
                channels,
            } => height * width * channels,
        }
    }

    /// True for a zero-sized space (never a valid environment).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Static description of an environment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvSpec {
    /// Registry name, e.g. `cartpole`.
    pub name: String,
    pub observation: ObservationSpace,
    /// Human-readable action names; their count is the number of discrete actions.
    pub action_names: Vec<String>,
    /// Episode length at which a [`crate::TimeLimit`] truncates, if any.
    pub max_episode_steps: Option<usize>,
    /// Return at which the task counts as solved (Gymnasium's `reward_threshold`).
    pub reward_threshold: Option<f64>,
}

impl EnvSpec {
    pub fn num_actions(&self) -> usize {
        self.action_names.len()
    }
}

/// The result of one environment step.
///
/// `terminated` means the MDP reached a terminal state (no bootstrapping past it); `truncated`
/// means the episode was cut by a time limit (the next state still has value).
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub observation: Observation,
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

impl Step {
    /// The episode is over, for either reason.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A Gymnasium-style environment with discrete actions.
pub trait Env: Send {
    fn spec(&self) -> EnvSpec;
    /// Start a new episode; the same seed gives the same episode.
    fn reset(&mut self, seed: u64) -> Observation;
    /// Apply `action` (in `0..spec().num_actions()`); panics on an out-of-range action, which is a
    /// bug of the caller, not bad user input.
    fn step(&mut self, action: usize) -> Step;
    /// The agent's mirror state as an RGB picture (for templates, videos and figures).
    fn render(&self) -> RgbImage;
}

impl<E: Env + ?Sized> Env for Box<E> {
    fn spec(&self) -> EnvSpec {
        (**self).spec()
    }
    fn reset(&mut self, seed: u64) -> Observation {
        (**self).reset(seed)
    }
    fn step(&mut self, action: usize) -> Step {
        (**self).step(action)
    }
    fn render(&self) -> RgbImage {
        (**self).render()
    }
}
