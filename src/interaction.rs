//! Playing an environment episode after episode and storing every transition: the part of the
//! interaction loop that DQN, ILPO's remapping step and BCO share.

use crate::Result;
use crate::replay::{ReplayBuffer, Transition};
use perceptual_goals_envs::{Env, Observation, Step};

/// Seed of episode `episode` of a run seeded `seed`.
pub fn episode_seed(seed: u64, episode: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(episode as u64)
}

/// An environment mid-episode; each step goes into a replay buffer.
pub struct Interaction<'e> {
    env: &'e mut dyn Env,
    observation: Observation,
    seed: u64,
    episodes: usize,
}

impl<'e> Interaction<'e> {
    /// Starts episode `episodes` (the number already played) of a run seeded `seed`.
    pub fn start(env: &'e mut dyn Env, seed: u64, episodes: usize) -> Self {
        let observation = env.reset(episode_seed(seed, episodes));
        Self {
            env,
            observation,
            seed,
            episodes,
        }
    }

    /// What the agent sees now.
    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// Episodes finished so far (including those before `start`).
    pub fn episodes(&self) -> usize {
        self.episodes
    }

    /// Takes `action`, stores the transition in `buffer`, and starts the next episode when this
    /// one ends (by termination or truncation). Returns the environment's step.
    pub fn step(&mut self, action: usize, buffer: &mut ReplayBuffer) -> Result<Step> {
        let step = self.env.step(action);
        buffer.push(Transition {
            observation: &self.observation,
            action,
            reward: step.reward as f32,
            next_observation: &step.observation,
            terminated: step.terminated,
            truncated: step.truncated,
        })?;
        self.observation = if step.done() {
            self.episodes += 1;
            self.env.reset(episode_seed(self.seed, self.episodes))
        } else {
            step.observation.clone()
        };
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::make;

    #[test]
    fn stores_every_step_and_starts_new_episodes() {
        let mut env = make("cartpole").unwrap();
        let mut buffer = ReplayBuffer::new(env.spec().observation, 1_000).unwrap();
        let mut play = Interaction::start(env.as_mut(), 3, 0);
        let mut ended = 0;
        for _ in 0..300 {
            let step = play.step(0, &mut buffer).unwrap();
            ended += usize::from(step.done());
        }
        assert_eq!(buffer.len(), 300);
        assert!(ended > 5, "always pushing left ends episodes quickly");
        assert_eq!(play.episodes(), ended);
    }
}
