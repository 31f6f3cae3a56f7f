//! Replaces an env's reward by a perceptual reward of its observation (the PRF as a reward
//! wrapper: the motion PRF needs the episode's history, which the observation already holds).

use super::motion_observation::grey_frame_size;
use super::{PerceptualReward, Template};
use crate::{Error, Result};
use perceptual_goals_envs::{Env, EnvSpec, Observation, RgbImage, Step};

/// `r_t = F(T_A, T_G)` where `T_A` is the observation after the step: the mirror state itself
/// (direct task descriptor, the face PRF) or, wrapped around [`super::MotionTemplateObservation`],
/// the agent's motion template (the motion PRF).
pub struct PerceptualRewardEnv<E> {
    inner: E,
    reward: PerceptualReward,
}

impl<E: Env> PerceptualRewardEnv<E> {
    /// Fails when the env's observations are not grey images of the goal's size.
    pub fn new(inner: E, reward: PerceptualReward) -> Result<Self> {
        let spec = inner.spec();
        let (width, height) = grey_frame_size(&spec)?;
        let (goal_height, goal_width) = reward.template_size();
        if (height as usize, width as usize) != (goal_height, goal_width) {
            return Err(Error::Config(format!(
                "{} observes {height}x{width} frames but the goal template is {goal_height}x{goal_width}",
                spec.name
            )));
        }
        Ok(Self { inner, reward })
    }

    pub fn inner(&self) -> &E {
        &self.inner
    }

    fn perceptual_reward(&self, observation: &Observation) -> f64 {
        let frame = observation
            .as_image()
            .expect("the env's spec declares image observations");
        let template = Template::from_grey_frame(frame);
        self.reward
            .reward(&template)
            .expect("the observation size was checked against the goal's")
    }
}

impl<E: Env> Env for PerceptualRewardEnv<E> {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: format!("{}+prf", self.inner.spec().name),
            reward_threshold: None,
            ..self.inner.spec()
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        self.inner.reset(seed)
    }

    fn step(&mut self, action: usize) -> Step {
        let mut step = self.inner.step(action);
        step.reward = self.perceptual_reward(&step.observation);
        step
    }

    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}
