//! Policies that act in an environment: greedy on a network's outputs, or uniformly random.

use crate::rl::observations::stack;
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{BcPolicy, ObservationBatch, QNetwork};
use rand::RngExt;
use rand::rngs::StdRng;

/// Picks one action per observation; batched so vectorised evaluation runs one forward pass.
pub trait Policy {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize>;
}

/// Index of the largest entry of each row.
pub fn argmax_rows(values: Tensor<2>) -> Vec<usize> {
    values
        .argmax(1)
        .into_data()
        .iter::<i64>()
        .map(|a| a as usize)
        .collect()
}

/// A network mapping an observation batch to per-action scores (Q-values or logits).
pub trait ActionScorer {
    fn scores(&self, observations: ObservationBatch) -> Tensor<2>;
}

impl ActionScorer for QNetwork {
    fn scores(&self, observations: ObservationBatch) -> Tensor<2> {
        self.forward(observations)
    }
}

impl ActionScorer for BcPolicy {
    fn scores(&self, observations: ObservationBatch) -> Tensor<2> {
        match observations {
            ObservationBatch::Vector(x) => self.forward(x),
            ObservationBatch::Image(_) => panic!("the BC policy takes vector observations"),
        }
    }
}

/// Acts greedily on a network's scores. Holds an inference copy (`valid()`): no autodiff.
pub struct Greedy<N> {
    network: N,
    space: ObservationSpace,
    device: Device,
}

impl<N: ActionScorer + Module> Greedy<N> {
    pub fn new(network: &N, space: ObservationSpace, device: &Device) -> Self {
        let device = device.clone().inner();
        Self {
            network: network.valid().to_device(&device),
            space,
            device,
        }
    }
}

impl<N: ActionScorer> Policy for Greedy<N> {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let batch = stack(observations.iter().copied(), self.space, &self.device)
            .expect("observations match the environment's space");
        argmax_rows(self.network.scores(batch))
    }
}

/// An error unless each `(name, share)` of random actions lies in [0, 1]; `owner` names the
/// method in the message ("BCO's exploration must be in [0, 1], got 1.5").
pub fn check_random_action_shares(owner: &str, shares: &[(&str, f64)]) -> crate::Result<()> {
    match shares
        .iter()
        .find(|(_, share)| !(0.0..=1.0).contains(share))
    {
        Some((name, share)) => Err(crate::Error::Config(format!(
            "{owner}'s {name} must be in [0, 1], got {share}"
        ))),
        None => Ok(()),
    }
}

/// Another policy's action, or with probability `epsilon` a uniformly random one: the
/// dissertation's evaluations on the platformer take 10% random actions.
pub struct EpsilonGreedy<'p> {
    pub policy: &'p mut dyn Policy,
    pub epsilon: f64,
    pub num_actions: usize,
    pub rng: StdRng,
}

impl Policy for EpsilonGreedy<'_> {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let mut actions = self.policy.act(observations);
        for action in &mut actions {
            if self.rng.random_bool(self.epsilon) {
                *action = self.rng.random_range(0..self.num_actions);
            }
        }
        actions
    }
}

/// One epsilon-greedy choice: with probability `epsilon` a uniformly random action, otherwise
/// `greedy()` (called only then). The draws are those of [`EpsilonGreedy`]: a Bernoulli draw,
/// then, when exploring, a uniform one.
pub fn epsilon_greedy_action<R: RngExt + ?Sized>(
    rng: &mut R,
    epsilon: f64,
    num_actions: usize,
    greedy: impl FnOnce() -> usize,
) -> usize {
    if rng.random_bool(epsilon) {
        rng.random_range(0..num_actions)
    } else {
        greedy()
    }
}

/// `p(action | s)` under [`EpsilonGreedy`] over a policy that plays `greedy` in `s`: the random
/// action may be the greedy one too.
pub fn epsilon_greedy_probability(
    action: usize,
    greedy: usize,
    epsilon: f64,
    num_actions: usize,
) -> f64 {
    epsilon / num_actions as f64 + (1.0 - epsilon) * f64::from(action == greedy)
}

/// Uniformly random actions.
pub struct RandomPolicy {
    pub num_actions: usize,
    pub rng: StdRng,
}

impl Policy for RandomPolicy {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        observations
            .iter()
            .map(|_| self.rng.random_range(0..self.num_actions))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_action_shares_outside_zero_to_one_are_named() {
        assert!(check_random_action_shares("BCO", &[("exploration", 0.0), ("x", 1.0)]).is_ok());
        let err = check_random_action_shares("BCO", &[("exploration", 0.2), ("eval", 1.5)])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("BCO's eval must be in [0, 1], got 1.5"),
            "{err}"
        );
    }
}
