//! A learned cross-domain reward as the foundation DQN's reward plug-in: every stored
//! transition is rewarded by the state it arrives in, in batch on the device.

use super::GoalReward;
use crate::dqn::RewardSource;
use crate::observations::stack;
use crate::replay::TransitionBatch;
use crate::{Error, Result};
use burn::prelude::*;
use image::RgbImage;
use perceptual_goals_envs::Env;
use perceptual_goals_models::ObservationBatch;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// `r = (R(s', Ĝ) - shift) / scale` for one goal picture `Ĝ`, encoded once. A learned reward has
/// no set scale (a CDPR's dot products run to tens, an IFO's distances to hundreds), so
/// [`GoalRewardSource::standardised`] can map it to zero mean and unit spread over states the
/// agent reaches by chance, as DQN's tuned steps expect rewards of about one. In episodes that
/// end only by a time limit, as in the rooms mazes, neither the shift nor the positive scale
/// changes which policy is best.
pub struct GoalRewardSource<R: GoalReward> {
    reward: R,
    goal: Tensor<2>,
    shift: f32,
    scale: f32,
}

impl<R: GoalReward> GoalRewardSource<R> {
    /// `context` is the agent's maze at its start (see [`GoalReward::encode_goal`]); an error if
    /// a picture is not the size the reward takes. Rewards are the raw `R(s', Ĝ)`.
    pub fn new(reward: R, goal: &RgbImage, context: &RgbImage, device: &Device) -> Result<Self> {
        let goal = reward.encode_goal(goal, context, device)?;
        Ok(Self {
            reward,
            goal,
            shift: 0.0,
            scale: 1.0,
        })
    }

    /// Rewards standardised by their mean and standard deviation over `states`
    /// (`[n, 3, height, width]`, e.g. a random walk's); an error if the reward is the same, or
    /// not finite, on all of them.
    pub fn standardised(mut self, states: Tensor<4>) -> Result<Self> {
        let raw = self.reward.rewards(states, &self.goal);
        let mean = raw.clone().mean().into_scalar::<f32>();
        let spread = (raw - mean)
            .powf_scalar(2.0)
            .mean()
            .sqrt()
            .into_scalar::<f32>();
        if !(spread.is_finite() && spread > 1e-6) {
            return Err(Error::Model(format!(
                "the learned reward cannot be standardised: its spread over the calibration states is {spread}"
            )));
        }
        self.shift = mean;
        self.scale = spread;
        Ok(self)
    }

    /// The reward of `states` as the learner gets it.
    fn of(&self, states: Tensor<4>) -> Tensor<1> {
        (self.reward.rewards(states, &self.goal) - self.shift) / self.scale
    }
}

/// The pictures of `steps` uniformly random moves in `env` (a new episode from seed
/// `seed + k` whenever one ends), as `[steps, 3, height, width]`: the states an agent reaches by
/// chance, to standardise a learned reward on. An error if `env` does not show RGB pictures.
pub fn random_walk_pictures(
    env: &mut dyn Env,
    steps: usize,
    seed: u64,
    device: &Device,
) -> Result<Tensor<4>> {
    let spec = env.spec();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut episodes = 0;
    env.reset(seed);
    let mut seen = Vec::with_capacity(steps);
    for _ in 0..steps {
        let step = env.step(rng.random_range(0..spec.num_actions()));
        if step.done() {
            episodes += 1;
            env.reset(seed.wrapping_add(episodes));
        }
        seen.push(step.observation);
    }
    match stack(&seen, spec.observation, device) {
        Some(ObservationBatch::Image(pictures)) if pictures.dims()[1] == 3 => Ok(pictures),
        _ => Err(Error::Config(format!(
            "{} does not show RGB pictures ({:?})",
            spec.name, spec.observation
        ))),
    }
}

impl<R: GoalReward> RewardSource for GoalRewardSource<R> {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        match &batch.next_observations {
            ObservationBatch::Image(states) => self.of(states.clone()),
            ObservationBatch::Vector(_) => {
                unreachable!("the rooms experiments store image observations")
            }
        }
    }
}
