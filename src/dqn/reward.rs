//! Where the learner's reward comes from.

use crate::replay::TransitionBatch;
use burn::prelude::*;

/// Computes the reward of each transition the learner stores, in batch, on the batch's device.
/// The trainer asks once per transition, before its next gradient step, and keeps the answer in
/// the replay buffer (see [`crate::replay::ReplayBuffer::label_pending`]), so n-step returns can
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
