//! PVO step 2 (§6.3.2): the learned values inside the foundation's DQN, as its two plug-ins.
//! Both compute values in batch on the device: the target from the sampled replay batch, the
//! shaping once per stored transition.

use super::network_values::{describe, input_space};
use crate::dqn::{BootstrapTarget, RewardSource};
use crate::rl::replay::TransitionBatch;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::ObservationSpace;
use perceptual_goals_models::{ObservationBatch, QNetwork, ValueNetwork};

/// An inference copy of a value network, checked against the environment's observations.
#[derive(Debug, Clone)]
struct Values {
    network: ValueNetwork,
}

impl Values {
    fn new(network: &ValueNetwork, space: ObservationSpace) -> Result<Self> {
        let takes = input_space(network);
        if space != takes {
            return Err(Error::Config(format!(
                "the value network takes {}, the environment gives {}",
                describe(takes),
                describe(space)
            )));
        }
        Ok(Self {
            network: network.valid(),
        })
    }

    /// Their values; the replay buffer holds the environment's observations, checked on
    /// construction to be what the network takes.
    fn of(&self, observations: &ObservationBatch) -> Tensor<1> {
        self.network.forward_observations(observations.clone())
    }
}

/// The spread of the targets `value` was trained on (its `value_scale`), checked to be positive.
pub fn value_spread(value: &ValueNetwork) -> Result<f64> {
    let spread = value.config().value_scale;
    if spread.is_finite() && spread > 0.0 {
        Ok(f64::from(spread))
    } else {
        Err(Error::Config(format!(
            "the value network's value_scale (its targets' spread) must be positive, got {spread}"
        )))
    }
}

/// Eq. 35-36: `y = r + gamma * V(s')`, the learned value in place of `max_a Q_target(s', a)`.
#[derive(Debug, Clone)]
pub struct PvoValueTarget {
    values: Values,
    scale: f64,
}

impl PvoValueTarget {
    /// An error if `value` was built for other observations than the environment's `space`.
    pub fn new(value: &ValueNetwork, space: ObservationSpace) -> Result<Self> {
        Ok(Self {
            values: Values::new(value, space)?,
            scale: 1.0,
        })
    }

    /// Bootstraps from `factor * V(s')`: `factor` is the goal's reward (`V = gamma^d` is the
    /// value of a goal worth 1) times the scale of the run's rewards, if they are scaled
    /// ([`crate::dqn::ScaledReward`]): the same task in other units.
    pub fn scaled(self, factor: f64) -> Self {
        Self {
            scale: factor,
            ..self
        }
    }
}

impl BootstrapTarget for PvoValueTarget {
    fn next_state_values(
        &self,
        batch: &TransitionBatch,
        _online: &QNetwork,
        _target: &QNetwork,
    ) -> Tensor<1> {
        self.values
            .of(&batch.next_observations)
            .mul_scalar(self.scale)
    }
}

/// Eq. 37: the potential-based shaping reward `r + gamma * Phi(s') - Phi(s)` (Ng et al. 1999),
/// which keeps the optimal policy of the task reward `r`. The potential is the value in units of
/// its training targets' spread, `Phi = V / spread` (times the goal's reward,
/// [`PvoShaping::scaled`]): with `V = gamma^d` a step towards the goal
/// changes `V` by about 1% while a 25x25 maze's values spread over about 7%, and at that raw
/// scale DQN's greedy policy lost the goal again after finding it.
///
/// A termination without task reward (a death) ends at potential 0. Its frame may look far
/// along the way to the goal, and keeping its value would pay the agent for dying there. The
/// goal keeps its value: with the goal as the only reward that adds the same bonus to every
/// policy's goal reward, which leaves the optimal policy as it was.
#[derive(Debug, Clone)]
pub struct PvoShaping {
    values: Values,
    gamma: f64,
    /// `factor / spread`: the spread is the targets' standard deviation the network was trained
    /// with, the factor that of [`PvoShaping::scaled`].
    potential_scale: f64,
}

impl PvoShaping {
    /// `gamma` must be the DQN's discount for the shaping to leave the optimal policy unchanged.
    pub fn new(value: &ValueNetwork, space: ObservationSpace, gamma: f64) -> Result<Self> {
        super::check_gamma(gamma)?;
        let spread = value_spread(value)?;
        Ok(Self {
            values: Values::new(value, space)?,
            gamma,
            potential_scale: 1.0 / spread,
        })
    }

    /// The potential times `factor`: the goal's reward, for a task whose goal is not worth 1
    /// (`V = gamma^d` is the value of a goal worth 1), so that the shaping is in the units of
    /// the task reward it is added to.
    pub fn scaled(self, factor: f64) -> Self {
        Self {
            potential_scale: self.potential_scale * factor,
            ..self
        }
    }
}

impl RewardSource for PvoShaping {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        let died = batch.terminated.clone() * batch.rewards.clone().lower_equal_elem(0.0).float();
        let next = self.values.of(&batch.next_observations) * (died.neg() + 1.0);
        let now = self.values.of(&batch.observations);
        let shaping = (next.mul_scalar(self.gamma) - now).mul_scalar(self.potential_scale);
        batch.rewards.clone() + shaping
    }
}
