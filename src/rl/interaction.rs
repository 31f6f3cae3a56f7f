//! Playing an environment episode after episode and storing every transition: the part of the
//! interaction loop that DQN, ILPO's remapping step and BCO share.

use crate::rl::replay::{ReplayBuffer, Transition};
use crate::train::seeding::SeedStream;
use crate::{Error, Result};
use perceptual_goals_envs::{Env, Observation, Step};

/// Seed of episode `episode` of a run seeded `seed`.
fn episode_seed(seed: u64, episode: usize) -> u64 {
    SeedStream::Training.seed(seed, episode as u64)
}

/// An environment mid-episode; each step goes into a replay buffer.
pub struct Interaction<'e> {
    env: &'e mut dyn Env,
    observation: Observation,
    seed: u64,
    episodes: usize,
    /// The actions of the episode so far: with its seed, they are where the environment is, so a
    /// checkpoint can bring it back there ([`Interaction::resume`]).
    actions: Vec<usize>,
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
            actions: Vec::new(),
        }
    }

    /// Episode `episodes` of a run seeded `seed`, brought to where `actions` took it: the state
    /// a checkpoint saved mid-episode. An error if the episode ends before the last action
    /// (an environment that does not replay the same way from its seed).
    pub fn resume(
        env: &'e mut dyn Env,
        seed: u64,
        episodes: usize,
        actions: &[usize],
    ) -> Result<Self> {
        let mut play = Self::start(env, seed, episodes);
        for (i, &action) in actions.iter().enumerate() {
            let step = play.env.step(action);
            if step.done() {
                return Err(Error::Config(format!(
                    "cannot resume: {} ended its episode at step {} of the {} replayed",
                    play.env.spec().name,
                    i + 1,
                    actions.len()
                )));
            }
            play.observation = step.observation;
        }
        play.actions = actions.to_vec();
        Ok(play)
    }

    /// The actions of the current episode so far.
    pub fn episode_actions(&self) -> &[usize] {
        &self.actions
    }

    /// What the agent sees now.
    pub fn observation(&self) -> &Observation {
        &self.observation
    }

    /// Episodes finished so far (including those before `start`).
    pub fn episodes(&self) -> usize {
        self.episodes
    }

    /// Abandons the episode and starts the next one, as a reset of the environment between
    /// two steps would (e.g. after an evaluation on the same environment).
    pub fn restart(&mut self) {
        self.episodes += 1;
        self.actions.clear();
        self.observation = self.env.reset(episode_seed(self.seed, self.episodes));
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
            self.actions.clear();
            self.env.reset(episode_seed(self.seed, self.episodes))
        } else {
            self.actions.push(action);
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
        play.restart();
        assert_eq!(play.episodes(), ended + 1, "a restart counts as an episode");
    }

    #[test]
    fn a_resumed_episode_is_where_its_actions_took_it() {
        let mut env = make("acrobot").unwrap();
        let mut buffer = ReplayBuffer::new(env.spec().observation, 1_000).unwrap();
        let mut play = Interaction::start(env.as_mut(), 5, 2);
        for t in 0..40 {
            play.step(t % 3, &mut buffer).unwrap();
        }
        let (actions, now) = (play.episode_actions().to_vec(), play.observation().clone());
        assert_eq!(actions.len(), 40, "Acrobot runs 500 steps before it is cut");
        let mut other = make("acrobot").unwrap();
        let resumed = Interaction::resume(other.as_mut(), 5, 2, &actions).unwrap();
        assert_eq!(resumed.observation(), &now);
        assert_eq!(resumed.episode_actions(), &actions[..]);
        // Another episode's seed puts the pendulum elsewhere.
        let mut third = make("acrobot").unwrap();
        let elsewhere = Interaction::resume(third.as_mut(), 5, 3, &actions).unwrap();
        assert_ne!(elsewhere.observation(), &now);
    }
}
