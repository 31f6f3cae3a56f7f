//! Records what happened in every training episode, for the reward-per-episode curves and the
//! episode figures (the DQN trainer itself only reports greedy evaluations).

use perceptual_goals_envs::{Env, EnvSpec, Observation, RgbImage, Step};
use serde::{Deserialize, Serialize};

/// The actions an episode took and the rewards it got.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    pub actions: Vec<usize>,
    pub rewards: Vec<f64>,
}

impl EpisodeRecord {
    pub fn total_reward(&self) -> f64 {
        self.rewards.iter().sum()
    }
}

/// An env wrapper that keeps an [`EpisodeRecord`] per finished episode; the face is
/// deterministic, so the actions are enough to rebuild every state and picture afterwards.
pub struct EpisodeLog<E> {
    inner: E,
    current: EpisodeRecord,
    finished: Vec<EpisodeRecord>,
}

impl<E: Env> EpisodeLog<E> {
    pub fn new(inner: E) -> Self {
        Self {
            inner,
            current: EpisodeRecord::default(),
            finished: Vec::new(),
        }
    }

    /// Every finished episode, in order.
    pub fn episodes(&self) -> &[EpisodeRecord] {
        &self.finished
    }
}

impl<E: Env> Env for EpisodeLog<E> {
    fn spec(&self) -> EnvSpec {
        self.inner.spec()
    }

    fn reset(&mut self, seed: u64) -> Observation {
        self.current = EpisodeRecord::default();
        self.inner.reset(seed)
    }

    fn step(&mut self, action: usize) -> Step {
        let step = self.inner.step(action);
        self.current.actions.push(action);
        self.current.rewards.push(step.reward);
        if step.done() {
            self.finished.push(std::mem::take(&mut self.current));
        }
        step
    }

    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}
