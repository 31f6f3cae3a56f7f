//! S BCO policies ([`BcoPolicy`]) for vector states as one module: the policy updates of S
//! seeds in one batched computation.

use super::ensemble_linear::EnsembleLinear;
use super::ensemble_state_embedding::EnsembleStateEmbedding;
use super::member_cross_entropy::member_cross_entropy;
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::{BcoPolicy, ObservationEncoder};
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`BcoPolicy`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleBcoPolicy {
    embedding: EnsembleStateEmbedding,
    fc1: EnsembleLinear,
    fc2: EnsembleLinear,
    output: EnsembleLinear,
    activation: LeakyRelu,
}

impl EnsembleBcoPolicy {
    /// The `policies` as members, in order, each initialised as its own seed's policy; all of
    /// one configuration, for vector states.
    pub fn stack(policies: &[BcoPolicy]) -> Self {
        Self {
            embedding: EnsembleStateEmbedding::stack_encoders(
                policies.iter().map(|p| &p.embedding),
            ),
            fc1: EnsembleLinear::stack_each(policies, |p| &p.fc1),
            fc2: EnsembleLinear::stack_each(policies, |p| &p.fc2),
            output: EnsembleLinear::stack_each(policies, |p| &p.output),
            activation: policies[0].activation.clone(),
        }
    }

    pub fn members(&self) -> usize {
        self.output.members()
    }

    /// Member `index` as the plain policy it stands for.
    pub fn member(&self, index: usize) -> BcoPolicy {
        BcoPolicy {
            embedding: ObservationEncoder::Vector(self.embedding.member(index)),
            fc1: self.fc1.member(index),
            fc2: self.fc2.member(index),
            output: self.output.member(index),
            activation: self.activation.clone(),
        }
    }

    /// Action logits `[members, batch, |A|]` for states `[members, batch, dim]`.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        let x = self.embedding.forward(states);
        let x = leaky_relu(&self.activation, self.fc1.forward(x));
        self.output.forward(self.fc2.forward(x))
    }

    /// Each member's mean cross-entropy `[members]` of its labels `[members, batch]`.
    pub fn loss(&self, states: Tensor<3>, actions: Tensor<2, Int>) -> Tensor<1> {
        member_cross_entropy(self.forward(states), actions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BcoNetworksConfig;
    use crate::ensemble::side_by_side::{
        SideBySide, assert_members_train_as_their_networks, assert_swapped_seeds_are_caught,
        autodiff_step, random_classes, random_states, stack_members,
    };
    use burn::optim::{AdamConfig, GradientsParams};

    /// BCO's policy updates on CartPole-sized labelled states: batch 32, TensorFlow's Adam at
    /// 2e-4.
    struct PolicySteps;

    impl SideBySide for PolicySteps {
        type Network = BcoPolicy;
        type Ensemble = EnsembleBcoPolicy;
        type Batch = (Tensor<2>, Tensor<1, Int>);

        fn network(&self, device: &Device) -> BcoPolicy {
            BcoNetworksConfig::new(4, 2).init_policy(device)
        }

        fn stack(&self, networks: &[BcoPolicy]) -> EnsembleBcoPolicy {
            EnsembleBcoPolicy::stack(networks)
        }

        fn member(&self, ensemble: &EnsembleBcoPolicy, index: usize) -> BcoPolicy {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            (random_states(32, 4, device), random_classes(32, 2, device))
        }

        fn network_step(
            &self,
            policy: &BcoPolicy,
            (states, actions): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            autodiff_step(policy.loss(states.clone(), actions.clone()), policy)
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleBcoPolicy,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let loss = ensemble.loss(
                stack_members(batches, |b| b.0.clone()),
                stack_members(batches, |b| b.1.clone()),
            );
            autodiff_step(loss, ensemble)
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
        assert_members_train_as_their_networks(&PolicySteps);
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        assert_swapped_seeds_are_caught(&PolicySteps);
    }
}
