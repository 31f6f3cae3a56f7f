//! PVO step 2 (§6.3.2): the learned values inside the foundation's DQN, as its two plug-ins.
//! Both compute values in batch on the device: the target from the sampled replay batch, the
//! shaping once per stored transition.

use super::network_values::input_space;
use crate::dqn::{BootstrapTarget, RewardSource};
use crate::replay::TransitionBatch;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::ObservationSpace;
use perceptual_goals_models::{ObservationBatch, QNetwork, ValueNetwork};

/// An inference copy of a value network, checked against the environment's images.
#[derive(Debug, Clone)]
struct Values {
    network: ValueNetwork,
}

impl Values {
    fn new(network: &ValueNetwork, space: ObservationSpace) -> Result<Self> {
        if space != input_space(network) {
            let (channels, height, width) = network.input_size();
            return Err(Error::Config(format!(
                "the value network takes {height}x{width}x{channels} images, the environment gives {space:?}"
            )));
        }
        Ok(Self {
            network: network.valid(),
        })
    }

    fn of(&self, observations: &ObservationBatch) -> Tensor<1> {
        match observations {
            ObservationBatch::Image(images) => self.network.forward(images.clone()),
            ObservationBatch::Vector(_) => unreachable!("checked to be images on construction"),
        }
    }
}

/// Eq. 35-36: `y = r + gamma * V(s')`, the learned value in place of `max_a Q_target(s', a)`.
#[derive(Debug, Clone)]
pub struct PvoValueTarget {
    values: Values,
}

impl PvoValueTarget {
    /// An error if `value` was built for other images than the environment's `space`.
    pub fn new(value: &ValueNetwork, space: ObservationSpace) -> Result<Self> {
        Ok(Self {
            values: Values::new(value, space)?,
        })
    }
}

impl BootstrapTarget for PvoValueTarget {
    fn next_state_values(
        &self,
        batch: &TransitionBatch,
        _online: &QNetwork,
        _target: &QNetwork,
    ) -> Tensor<1> {
        self.values.of(&batch.next_observations)
    }
}

/// Eq. 37: the potential-based shaping reward `r + gamma * V(s') - V(s)` (Ng et al. 1999), which
/// keeps the optimal policy of the task reward `r`.
#[derive(Debug, Clone)]
pub struct PvoShaping {
    values: Values,
    gamma: f64,
}

impl PvoShaping {
    /// `gamma` must be the DQN's discount for the shaping to leave the optimal policy unchanged.
    pub fn new(value: &ValueNetwork, space: ObservationSpace, gamma: f64) -> Result<Self> {
        super::check_gamma(gamma)?;
        Ok(Self {
            values: Values::new(value, space)?,
            gamma,
        })
    }
}

impl RewardSource for PvoShaping {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        let next = self.values.of(&batch.next_observations);
        let now = self.values.of(&batch.observations);
        batch.rewards.clone() + next.mul_scalar(self.gamma) - now
    }
}
