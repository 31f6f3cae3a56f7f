//! S ILPO action remapping networks ([`ActionRemapNetwork`]) for vector states as one module:
//! the remappings of S seeds in one batched computation.

use super::ensemble_linear::EnsembleLinear;
use super::ensemble_state_embedding::EnsembleStateEmbedding;
use super::member_cross_entropy::{member_cross_entropy, member_weighted_cross_entropy};
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::imitation::one_hot::one_hot;
use crate::{ActionRemapNetwork, ObservationEncoder};
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`ActionRemapNetwork`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleActionRemapNetwork {
    embedding: EnsembleStateEmbedding,
    latent_encoder: EnsembleLinear,
    fc1: EnsembleLinear,
    fc2: EnsembleLinear,
    output: EnsembleLinear,
    activation: LeakyRelu,
    num_latents: usize,
    activate_second_hidden: bool,
}

impl EnsembleActionRemapNetwork {
    /// The `networks` as members, in order, each initialised as its own seed's network; all
    /// of one configuration, for vector states.
    pub fn stack(networks: &[ActionRemapNetwork]) -> Self {
        let first = &networks[0];
        Self {
            embedding: EnsembleStateEmbedding::stack_encoders(
                networks.iter().map(|n| &n.embedding),
            ),
            latent_encoder: EnsembleLinear::stack_each(networks, |n| &n.latent_encoder),
            fc1: EnsembleLinear::stack_each(networks, |n| &n.fc1),
            fc2: EnsembleLinear::stack_each(networks, |n| &n.fc2),
            output: EnsembleLinear::stack_each(networks, |n| &n.output),
            activation: first.activation.clone(),
            num_latents: first.num_latents,
            activate_second_hidden: first.activate_second_hidden,
        }
    }

    pub fn members(&self) -> usize {
        self.output.members()
    }

    /// Member `index` as the plain network it stands for.
    pub fn member(&self, index: usize) -> ActionRemapNetwork {
        ActionRemapNetwork {
            embedding: ObservationEncoder::Vector(self.embedding.member(index)),
            latent_encoder: self.latent_encoder.member(index),
            fc1: self.fc1.member(index),
            fc2: self.fc2.member(index),
            output: self.output.member(index),
            activation: self.activation.clone(),
            num_latents: self.num_latents,
            activate_second_hidden: self.activate_second_hidden,
        }
    }

    /// Action logits `[members, batch, |A|]` for states `[members, batch, dim]` and latents
    /// `[members, batch]`.
    pub fn forward(&self, states: Tensor<3>, latents: Tensor<2, Int>) -> Tensor<3> {
        let [members, batch] = latents.dims();
        let one_hot: Tensor<3> = one_hot(latents.reshape([members * batch]), self.num_latents)
            .reshape([members, batch, self.num_latents]);
        let codes = self.latent_encoder.forward(one_hot);
        let x = Tensor::cat(vec![codes, self.embedding.forward(states)], 2);
        let x = leaky_relu(&self.activation, x);
        let x = leaky_relu(&self.activation, self.fc1.forward(x));
        let x = self.fc2.forward(x);
        let x = if self.activate_second_hidden {
            leaky_relu(&self.activation, x)
        } else {
            x
        };
        self.output.forward(x)
    }

    /// Eq. 45 per member `[members]`: each member's cross-entropy of its actions taken.
    pub fn loss(
        &self,
        states: Tensor<3>,
        latents: Tensor<2, Int>,
        actions: Tensor<2, Int>,
    ) -> Tensor<1> {
        member_cross_entropy(self.forward(states, latents), actions)
    }

    /// Eq. 45 with a weight per transition (`[members, batch]`), normalised per member.
    pub fn weighted_loss(
        &self,
        states: Tensor<3>,
        latents: Tensor<2, Int>,
        actions: Tensor<2, Int>,
        weights: Tensor<2>,
    ) -> Tensor<1> {
        member_weighted_cross_entropy(self.forward(states, latents), actions, weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ActionRemapNetworkConfig;
    use crate::ensemble::side_by_side::{
        SideBySide, assert_members_train_as_their_networks, assert_swapped_seeds_are_caught,
        autodiff_step, random_classes, random_states, stack_members,
    };
    use burn::optim::{AdamConfig, GradientsParams};

    /// The remapping's steps on CartPole-sized transitions (|Z| = |A| = 2): batch 32,
    /// TensorFlow's Adam at 2e-3; with importance weights (and the dissertation code's second
    /// activation) or without.
    struct RemapSteps {
        weighted: bool,
    }

    impl SideBySide for RemapSteps {
        type Network = ActionRemapNetwork;
        type Ensemble = EnsembleActionRemapNetwork;
        /// States, their latents, the actions taken and the transitions' weights.
        type Batch = (Tensor<2>, Tensor<1, Int>, Tensor<1, Int>, Tensor<1>);

        fn network(&self, device: &Device) -> ActionRemapNetwork {
            ActionRemapNetworkConfig::new(4, 2, 2)
                .with_activate_second_hidden(self.weighted)
                .init(device)
        }

        fn stack(&self, networks: &[ActionRemapNetwork]) -> EnsembleActionRemapNetwork {
            EnsembleActionRemapNetwork::stack(networks)
        }

        fn member(
            &self,
            ensemble: &EnsembleActionRemapNetwork,
            index: usize,
        ) -> ActionRemapNetwork {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            let weights = random_classes(32, 2, device)
                .float()
                .mul_scalar(3.0)
                .add_scalar(1.25);
            (
                random_states(32, 4, device),
                random_classes(32, 2, device),
                random_classes(32, 2, device),
                weights,
            )
        }

        fn network_step(
            &self,
            network: &ActionRemapNetwork,
            (states, latents, actions, weights): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            let (states, latents, actions) = (states.clone(), latents.clone(), actions.clone());
            let loss = if self.weighted {
                network.weighted_loss(states, latents, actions, weights.clone())
            } else {
                network.loss(states, latents, actions)
            };
            autodiff_step(loss, network)
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleActionRemapNetwork,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let states = stack_members(batches, |b| b.0.clone());
            let latents = stack_members(batches, |b| b.1.clone());
            let actions = stack_members(batches, |b| b.2.clone());
            let loss = if self.weighted {
                let weights = stack_members(batches, |b| b.3.clone());
                ensemble.weighted_loss(states, latents, actions, weights)
            } else {
                ensemble.loss(states, latents, actions)
            };
            autodiff_step(loss, ensemble)
        }

        fn optimizer(&self) -> AdamConfig {
            AdamConfig::new().with_epsilon(1e-8)
        }

        fn learning_rate(&self) -> f64 {
            2e-3
        }
    }

    #[test]
    fn each_member_trains_as_its_separate_network() {
        for weighted in [false, true] {
            assert_members_train_as_their_networks(&RemapSteps { weighted });
        }
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        for weighted in [false, true] {
            assert_swapped_seeds_are_caught(&RemapSteps { weighted });
        }
    }
}
