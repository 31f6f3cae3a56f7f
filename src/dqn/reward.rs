//! Where the learner's reward comes from.

use crate::rl::replay::TransitionBatch;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::Env;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Computes the reward of each transition the learner stores, in batch, on the batch's device.
/// The trainer asks once per transition, before its next gradient step, and keeps the answer in
/// the replay buffer (see [`crate::rl::replay::ReplayBuffer::label_pending`]), so n-step returns can
/// sum learned rewards and no reward is computed twice.
///
/// Rewards that are a function of `(s, s')` (CDPR, IFO, PVO shaping) implement this; rewards that
/// need an episode's history (motion-template PRF) are added by an env wrapper at step time and
/// arrive here through [`EnvReward`].
pub trait RewardSource {
    /// `[batch]` rewards, without autodiff.
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1>;
}

/// The reward the environment returned when the transition was stored.
pub struct EnvReward;

impl RewardSource for EnvReward {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        batch.rewards.clone()
    }
}

/// The environment's reward times a positive constant. The greedy policy is unchanged, while
/// the differences between actions' Q-values, which the network must resolve, grow with it.
pub struct ScaledReward(pub f64);

impl RewardSource for ScaledReward {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        batch.rewards.clone().mul_scalar(self.0)
    }
}

/// The environment's reward standardised, `(r - shift) / scale`, with the mean and spread a
/// uniformly random policy meets. In tasks whose episodes all last equally long (the robot
/// face's 10 steps) the shift adds the same to every return and the scale is positive, so the
/// greedy policy is unchanged; what changes is that rewards which differ by a few percent (the
/// motion PRF's two smiles, 0.773 and 0.817 a step with the earlier templates, 0.759 and 0.830
/// with the current ones) become differences the Q-network resolves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandardisedReward {
    pub shift: f64,
    pub scale: f64,
}

impl StandardisedReward {
    /// Measures the mean and spread of `env`'s reward over `steps` uniformly random actions
    /// (a new episode from seed `seed + k` whenever one ends). An error when they are not
    /// finite or the reward does not vary.
    pub fn of_random_walk(env: &mut dyn Env, steps: usize, seed: u64) -> Result<Self> {
        let actions = env.spec().num_actions();
        let mut rng = StdRng::seed_from_u64(seed);
        let mut episodes = 0;
        env.reset(seed);
        let mut rewards = Vec::with_capacity(steps);
        for _ in 0..steps {
            let step = env.step(rng.random_range(0..actions));
            rewards.push(step.reward);
            if step.done() {
                episodes += 1;
                env.reset(seed + episodes);
            }
        }
        let n = rewards.len().max(1) as f64;
        let shift = rewards.iter().sum::<f64>() / n;
        let scale = (rewards.iter().map(|r| (r - shift).powi(2)).sum::<f64>() / n).sqrt();
        if !(shift.is_finite() && scale.is_finite() && scale > 1e-9) {
            return Err(Error::Config(format!(
                "the reward of {} cannot be standardised: over {steps} random steps its mean is {shift} and its spread {scale}",
                env.spec().name
            )));
        }
        Ok(Self { shift, scale })
    }
}

impl RewardSource for StandardisedReward {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        batch
            .rewards
            .clone()
            .sub_scalar(self.shift)
            .div_scalar(self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::{CartPole, EnvSpec, Observation, ObservationSpace, RgbImage, Step};
    use perceptual_goals_models::ObservationBatch;

    /// Pays each action's index; episodes of three steps.
    struct PaysTheAction {
        elapsed: usize,
    }

    impl Env for PaysTheAction {
        fn spec(&self) -> EnvSpec {
            EnvSpec {
                name: "pays-the-action".into(),
                observation: ObservationSpace::Vector { dim: 1 },
                action_names: vec!["nothing".into(), "one".into()],
                max_episode_steps: Some(3),
                reward_threshold: None,
            }
        }
        fn reset(&mut self, _seed: u64) -> Observation {
            self.elapsed = 0;
            Observation::Vector(vec![0.0])
        }
        fn step(&mut self, action: usize) -> Step {
            self.elapsed += 1;
            Step {
                observation: Observation::Vector(vec![0.0]),
                reward: action as f64,
                terminated: self.elapsed == 3,
                truncated: false,
            }
        }
        fn render(&self) -> RgbImage {
            RgbImage::new(1, 1)
        }
    }

    #[test]
    fn a_random_walk_measures_the_rewards_mean_and_spread_and_the_batch_is_standardised() {
        let mut env = PaysTheAction { elapsed: 0 };
        let standardised = StandardisedReward::of_random_walk(&mut env, 4000, 7).unwrap();
        assert!((standardised.shift - 0.5).abs() < 0.03, "{standardised:?}");
        assert!((standardised.scale - 0.5).abs() < 0.01, "{standardised:?}");

        let device = crate::device::ndarray();
        let zeros = || ObservationBatch::Vector(Tensor::zeros([3, 1], &device));
        let batch = TransitionBatch {
            observations: zeros(),
            actions: Tensor::zeros([3], &device),
            rewards: Tensor::from_floats([0.0, 1.0, 2.0], &device),
            next_observations: zeros(),
            terminated: Tensor::zeros([3], &device),
            truncated: Tensor::zeros([3], &device),
        };
        let mut exact = StandardisedReward {
            shift: 0.5,
            scale: 0.5,
        };
        let expected = Tensor::<1>::from_floats([-1.0, 1.0, 3.0], &device);
        assert!(exact.rewards(&batch).all_close(expected, None, None));
    }

    #[test]
    fn a_reward_that_never_varies_cannot_be_standardised() {
        // CartPole pays 1 on every step.
        let error = StandardisedReward::of_random_walk(&mut CartPole::new(), 200, 0).unwrap_err();
        assert!(
            error.to_string().contains("cannot be standardised"),
            "{error}"
        );
    }
}
