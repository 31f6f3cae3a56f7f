//! The value of the next state that the TD target bootstraps from.

use super::lockstep::member_inputs;
use crate::rl::replay::TransitionBatch;
use burn::prelude::*;
use perceptual_goals_models::{EnsembleQNetwork, QNetwork};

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

    /// The values for S seeds' batches at once, for [`LockstepDqn`](super::LockstepDqn):
    /// member `s` of the inference ensembles `online` and `target` is seed `s`'s network. By
    /// default each seed's networks are taken out of the ensembles and asked alone; the
    /// Q-network targets answer with one batched forward pass instead.
    fn ensemble_next_state_values(
        &self,
        batches: &[TransitionBatch],
        online: &EnsembleQNetwork,
        target: &EnsembleQNetwork,
    ) -> Vec<Tensor<1>> {
        batches
            .iter()
            .enumerate()
            .map(|(s, batch)| self.next_state_values(batch, &online.member(s), &target.member(s)))
            .collect()
    }
}

/// Row `s` of `[members, batch]` values as seed `s`'s `[batch]` values.
fn members_rows(values: Tensor<2>) -> Vec<Tensor<1>> {
    let members = values.dims()[0];
    (0..members)
        .map(|s| values.clone().slice(s![s]).squeeze_dim(0))
        .collect()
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

    fn ensemble_next_state_values(
        &self,
        batches: &[TransitionBatch],
        _online: &EnsembleQNetwork,
        target: &EnsembleQNetwork,
    ) -> Vec<Tensor<1>> {
        let next = member_inputs(batches, |b| &b.next_observations);
        members_rows(target.forward(next).max_dim(2).squeeze_dim(2))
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

    fn ensemble_next_state_values(
        &self,
        batches: &[TransitionBatch],
        online: &EnsembleQNetwork,
        target: &EnsembleQNetwork,
    ) -> Vec<Tensor<1>> {
        let next = member_inputs(batches, |b| &b.next_observations);
        let best = online.forward(next.clone()).argmax(2);
        members_rows(target.forward(next).gather(2, best).squeeze_dim(2))
    }
}
