//! S BCO inverse dynamics models ([`InverseDynamics`]) for vector states as one module: the
//! inverse-model updates of S seeds in one batched computation.

use super::ensemble_linear::EnsembleLinear;
use super::ensemble_state_embedding::EnsembleStateEmbedding;
use super::member_cross_entropy::member_cross_entropy;
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::{InverseDynamics, ObservationEncoder};
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`InverseDynamics`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleInverseDynamics {
    embedding: EnsembleStateEmbedding,
    output: EnsembleLinear,
    activation: LeakyRelu,
}

impl EnsembleInverseDynamics {
    /// The `models` as members, in order, each initialised as its own seed's model; all of
    /// one configuration, for vector states.
    pub fn stack(models: &[InverseDynamics]) -> Self {
        Self {
            embedding: EnsembleStateEmbedding::stack_encoders(models.iter().map(|m| &m.embedding)),
            output: EnsembleLinear::stack_each(models, |m| &m.output),
            activation: models[0].activation.clone(),
        }
    }

    pub fn members(&self) -> usize {
        self.output.members()
    }

    /// Member `index` as the plain model it stands for.
    pub fn member(&self, index: usize) -> InverseDynamics {
        InverseDynamics {
            embedding: ObservationEncoder::Vector(self.embedding.member(index)),
            output: self.output.member(index),
            activation: self.activation.clone(),
        }
    }

    /// Action logits `[members, batch, |A|]` for the transitions `s -> s'`
    /// (`[members, batch, dim]` each).
    pub fn forward(&self, states: Tensor<3>, next_states: Tensor<3>) -> Tensor<3> {
        let x = Tensor::cat(
            vec![
                self.embedding.forward(states),
                self.embedding.forward(next_states),
            ],
            2,
        );
        self.output.forward(leaky_relu(&self.activation, x))
    }

    /// Each member's mean cross-entropy `[members]` of the actions taken `[members, batch]`.
    pub fn loss(
        &self,
        states: Tensor<3>,
        next_states: Tensor<3>,
        actions: Tensor<2, Int>,
    ) -> Tensor<1> {
        member_cross_entropy(self.forward(states, next_states), actions)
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

    /// BCO's inverse-model updates on CartPole-sized transitions: batch 32, TensorFlow's Adam
    /// at 2e-4.
    struct InverseSteps;

    impl SideBySide for InverseSteps {
        type Network = InverseDynamics;
        type Ensemble = EnsembleInverseDynamics;
        type Batch = (Tensor<2>, Tensor<2>, Tensor<1, Int>);

        fn network(&self, device: &Device) -> InverseDynamics {
            BcoNetworksConfig::new(4, 2).init_inverse(device)
        }

        fn stack(&self, networks: &[InverseDynamics]) -> EnsembleInverseDynamics {
            EnsembleInverseDynamics::stack(networks)
        }

        fn member(&self, ensemble: &EnsembleInverseDynamics, index: usize) -> InverseDynamics {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            let states = random_states(32, 4, device);
            let next = states.clone() + random_states(32, 4, device).mul_scalar(0.1);
            (states, next, random_classes(32, 2, device))
        }

        fn network_step(
            &self,
            model: &InverseDynamics,
            (states, next, actions): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            let loss = model.loss(states.clone(), next.clone(), actions.clone());
            autodiff_step(loss, model)
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleInverseDynamics,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let loss = ensemble.loss(
                stack_members(batches, |b| b.0.clone()),
                stack_members(batches, |b| b.1.clone()),
                stack_members(batches, |b| b.2.clone()),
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
    fn each_member_trains_as_its_separate_model() {
        assert_members_train_as_their_networks(&InverseSteps);
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        assert_swapped_seeds_are_caught(&InverseSteps);
    }
}
