//! The value of the next state that the TD target bootstraps from.

use crate::rl::replay::TransitionBatch;
use burn::prelude::*;
use perceptual_goals_models::QNetwork;

/// Estimates `V(s')` for each sampled transition (before masking by termination).
///
/// DQN uses `max_a Q_target(s', a)`; Double DQN evaluates the online argmax with the target
/// network; PVO replaces it with a value network learned from observation.
pub trait BootstrapTarget {
    /// `[batch]` next-state values, without autodiff. `online` and `target` are inference copies.
    fn next_state_values(
        &self,
        batch: &TransitionBatch,
        online: &QNetwork,
        target: &QNetwork,
    ) -> Tensor<1>;
}

/// `max_a Q_target(s', a)` (Mnih et al. 2015).
pub struct MaxTargetQ;

impl BootstrapTarget for MaxTargetQ {
    fn next_state_values(
        &self,
        batch: &TransitionBatch,
        _online: &QNetwork,
        target: &QNetwork,
    ) -> Tensor<1> {
        target
            .forward(batch.next_observations.clone())
            .max_dim(1)
            .squeeze_dim(1)
    }
}

/// `Q_target(s', argmax_a Q_online(s', a))` (van Hasselt et al. 2016): decouples selecting the
/// action from evaluating it, which curbs the overestimation of the max.
pub struct DoubleQ;

impl BootstrapTarget for DoubleQ {
    fn next_state_values(
        &self,
        batch: &TransitionBatch,
        online: &QNetwork,
        target: &QNetwork,
    ) -> Tensor<1> {
        let best = online.forward(batch.next_observations.clone()).argmax(1);
        target
            .forward(batch.next_observations.clone())
            .gather(1, best)
            .squeeze_dim(1)
    }
}
