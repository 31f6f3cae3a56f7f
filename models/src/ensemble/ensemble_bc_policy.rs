//! S behavioural-cloning policies ([`BcPolicy`]) trained side by side as one module: the BC
//! runs of S seeds in one batched computation.

use super::ensemble_linear::EnsembleLinear;
use super::ensemble_state_embedding::EnsembleStateEmbedding;
use super::member_cross_entropy::member_cross_entropy;
use crate::BcPolicy;
use crate::ensemble::member_leaky_relu::leaky_relu;
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`BcPolicy`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleBcPolicy {
    embedding: EnsembleStateEmbedding,
    head: EnsembleLinear,
    activation: LeakyRelu,
}

impl EnsembleBcPolicy {
    /// The `policies` as members, in order, each initialised as its own seed's policy; all of
    /// one configuration.
    pub fn stack(policies: &[BcPolicy]) -> Self {
        let embeddings: Vec<_> = policies.iter().map(|p| p.embedding.clone()).collect();
        Self {
            embedding: EnsembleStateEmbedding::stack(&embeddings),
            head: EnsembleLinear::stack_each(policies, |p| &p.head),
            activation: policies[0].activation.clone(),
        }
    }

    pub fn members(&self) -> usize {
        self.head.members()
    }

    /// Member `index` as the plain policy it stands for (for saving, evaluating or acting alone).
    pub fn member(&self, index: usize) -> BcPolicy {
        BcPolicy {
            embedding: self.embedding.member(index),
            head: self.head.member(index),
            activation: self.activation.clone(),
        }
    }

    /// Action logits `[members, batch, num_actions]` for states `[members, batch, input_dim]`.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        let e = leaky_relu(&self.activation, self.embedding.forward(states));
        self.head.forward(e)
    }

    /// Each member's mean cross-entropy `[members]` between its logits and its demonstrated
    /// actions `[members, batch]`.
    pub fn loss(&self, logits: Tensor<3>, actions: Tensor<2, Int>) -> Tensor<1> {
        member_cross_entropy(logits, actions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BcPolicyConfig;
    use crate::ensemble::side_by_side::{
        SideBySide, assert_members_train_as_their_networks, assert_swapped_seeds_are_caught,
        autodiff_step, random_classes, random_states, stack_members,
    };
    use burn::optim::{AdamConfig, GradientsParams};

    /// BC's steps on CartPole-sized pairs: batch 32, TensorFlow's Adam at 2e-4.
    struct BcSteps;

    impl SideBySide for BcSteps {
        type Network = BcPolicy;
        type Ensemble = EnsembleBcPolicy;
        type Batch = (Tensor<2>, Tensor<1, Int>);

        fn network(&self, device: &Device) -> BcPolicy {
            BcPolicyConfig::new(4, 2).init(device)
        }

        fn stack(&self, networks: &[BcPolicy]) -> EnsembleBcPolicy {
            EnsembleBcPolicy::stack(networks)
        }

        fn member(&self, ensemble: &EnsembleBcPolicy, index: usize) -> BcPolicy {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            (random_states(32, 4, device), random_classes(32, 2, device))
        }

        fn network_step(
            &self,
            policy: &BcPolicy,
            (states, actions): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            let loss = policy.loss(policy.forward(states.clone()), actions.clone());
            autodiff_step(loss, policy)
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleBcPolicy,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let states = stack_members(batches, |b| b.0.clone());
            let actions = stack_members(batches, |b| b.1.clone());
            autodiff_step(ensemble.loss(ensemble.forward(states), actions), ensemble)
        }

        fn optimizer(&self) -> AdamConfig {
            AdamConfig::new().with_epsilon(1e-8)
        }

        fn learning_rate(&self) -> f64 {
            2e-4
        }
    }

    #[test]
    fn each_member_trains_as_its_separate_policy() {
        assert_members_train_as_their_networks(&BcSteps);
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        assert_swapped_seeds_are_caught(&BcSteps);
    }
}
