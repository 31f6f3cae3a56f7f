//! S ILPO latent policy networks ([`LatentPolicyNetwork`]) for vector states as one module:
//! the step-1 trainings of S seeds in one batched computation, with the hand-written backward
//! pass (`gradients.rs`) the trainer takes its gradients from.

use super::ensemble_linear::EnsembleLinear;
use super::ensemble_state_embedding::EnsembleStateEmbedding;
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::imitation::latent_policy::Generator;
use crate::{
    LatentGenerator, LatentPolicyLosses, LatentPolicyNetwork, ObservationEncoder, StateEmbedding,
};
use burn::nn::LeakyRelu;
use burn::prelude::*;
use burn::tensor::activation::softmax;

mod gradients;

/// S generators `G(E_p(s), z)` ([`LatentGenerator`]), the first layer on the concatenation
/// computed in its two parts as the plain generator computes it.
#[derive(Module, Debug)]
struct EnsembleLatentGenerator {
    latent_encoder: EnsembleLinear,
    fc1_latent: EnsembleLinear,
    fc1_state: EnsembleLinear,
    fc2: EnsembleLinear,
    output: EnsembleLinear,
    activation: LeakyRelu,
}

/// The generators' activations on the way to their predictions, which the hand-written
/// backward pass reads.
struct EnsembleGeneratorPass {
    /// `FC_256(onehot z)` and its leaky ReLU, `[S, Z, h]`.
    latent_pre: Tensor<3>,
    latent_codes: Tensor<3>,
    /// The first layer on the concatenation before its leaky ReLU, `[S, B * Z, h]` (row
    /// `b * Z + z` of member `s` is its state `b` with latent `z`).
    first_pre: Tensor<3>,
    first: Tensor<3>,
    /// The second layer before and after its leaky ReLU, `[S, B * Z, 128]`.
    second_pre: Tensor<3>,
    second: Tensor<3>,
    /// Predicted differences `[S, B, Z, dim]`.
    deltas: Tensor<4>,
}

impl EnsembleLatentGenerator {
    fn stack(generators: &[&LatentGenerator]) -> Self {
        Self {
            latent_encoder: EnsembleLinear::stack_each(generators, |g| &g.latent_encoder),
            fc1_latent: EnsembleLinear::stack_each(generators, |g| &g.fc1_latent),
            fc1_state: EnsembleLinear::stack_each(generators, |g| &g.fc1_state),
            fc2: EnsembleLinear::stack_each(generators, |g| &g.fc2),
            output: EnsembleLinear::stack_each(generators, |g| &g.output),
            activation: generators[0].activation.clone(),
        }
    }

    fn member(&self, index: usize) -> LatentGenerator {
        LatentGenerator {
            latent_encoder: self.latent_encoder.member(index),
            fc1_latent: self.fc1_latent.member(index),
            fc1_state: self.fc1_state.member(index),
            fc2: self.fc2.member(index),
            output: self.output.member(index),
            activation: self.activation.clone(),
        }
    }

    /// From `lrelu(E_p(s))` `[S, B, width]`, every latent's prediction for every state.
    fn pass(&self, embedded: Tensor<3>) -> EnsembleGeneratorPass {
        let [members, batch, _] = embedded.dims();
        // The one-hot codes of all latents in order are an identity matrix.
        let latent_pre = self.latent_encoder.one_hot_outputs(); // [S, Z, h]
        let num_latents = latent_pre.dims()[1];
        let latent_codes = leaky_relu(&self.activation, latent_pre.clone());
        let codes = self.fc1_latent.forward(latent_codes.clone()); // [S, Z, h]
        let states = self.fc1_state.forward(embedded); // [S, B, h]
        let x: Tensor<4> = states.unsqueeze_dim::<4>(2) + codes.unsqueeze_dim::<4>(1); // [S, B, Z, h]
        let width = x.dims()[3];
        let first_pre = x.reshape([members, batch * num_latents, width]);
        let first = leaky_relu(&self.activation, first_pre.clone());
        let second_pre = self.fc2.forward(first.clone());
        let second = leaky_relu(&self.activation, second_pre.clone());
        let out = self.output.forward(second.clone());
        let dim = out.dims()[2];
        EnsembleGeneratorPass {
            latent_pre,
            latent_codes,
            first_pre,
            first,
            second_pre,
            second,
            deltas: out.reshape([members, batch, num_latents, dim]),
        }
    }
}

/// Member `s` computes exactly what the [`LatentPolicyNetwork`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleLatentPolicyNetwork {
    embedding: EnsembleStateEmbedding,
    generator: EnsembleLatentGenerator,
    prior: EnsembleLinear,
    activation: LeakyRelu,
    num_latents: usize,
    state_dim: usize,
}

/// What every member predicts for its batch of states.
#[derive(Debug, Clone)]
pub struct EnsembleLatentPrediction {
    /// `G(s, z)`: predicted `s' - s`, `[members, batch, |Z|, dim]`.
    pub deltas: Tensor<4>,
    /// Logits of `pi(z|s)`, `[members, batch, |Z|]`.
    pub prior_logits: Tensor<3>,
}

impl EnsembleLatentPolicyNetwork {
    /// The `networks` as members, in order, each initialised as its own seed's network; all
    /// of one configuration, for vector states.
    pub fn stack(networks: &[LatentPolicyNetwork]) -> Self {
        let generators: Vec<&LatentGenerator> = networks
            .iter()
            .map(|n| match &n.generator {
                Generator::Vector(generator) => generator,
                Generator::Image(_) => {
                    panic!("ensembles take networks of vector states, not pictures")
                }
            })
            .collect();
        let first = &networks[0];
        Self {
            embedding: EnsembleStateEmbedding::stack_encoders(
                networks.iter().map(|n| &n.embedding),
            ),
            generator: EnsembleLatentGenerator::stack(&generators),
            prior: EnsembleLinear::stack_each(networks, |n| &n.prior),
            activation: first.activation.clone(),
            num_latents: first.num_latents,
            state_dim: first.state_dim,
        }
    }

    pub fn members(&self) -> usize {
        self.prior.members()
    }

    /// Member `index` as the plain network it stands for (for saving, labelling or acting
    /// alone).
    pub fn member(&self, index: usize) -> LatentPolicyNetwork {
        let embedding: StateEmbedding = self.embedding.member(index);
        LatentPolicyNetwork {
            embedding: ObservationEncoder::Vector(embedding),
            generator: Generator::Vector(self.generator.member(index)),
            prior: self.prior.member(index),
            activation: self.activation.clone(),
            num_latents: self.num_latents,
            state_dim: self.state_dim,
        }
    }

    /// Generator outputs and prior logits for states `[members, batch, dim]`.
    pub fn forward(&self, states: Tensor<3>) -> EnsembleLatentPrediction {
        let embedded = leaky_relu(&self.activation, self.embedding.forward(states));
        EnsembleLatentPrediction {
            deltas: self.generator.pass(embedded.clone()).deltas,
            prior_logits: self.prior.forward(embedded),
        }
    }

    /// Each member's losses of eq. 38 and 41 (`[members]` each) for its `(s, s')` pairs, by
    /// autodiff's graph (as the trainer's validation computes them).
    pub fn losses(&self, states: Tensor<3>, next_states: Tensor<3>) -> LatentPolicyLosses {
        let members = states.dims()[0];
        let prediction = self.forward(states.clone());
        let delta = (next_states - states).unsqueeze_dim::<4>(2); // [S, B, 1, D]
        let errors: Tensor<3> = (delta.clone() - prediction.deltas.clone())
            .powf_scalar(2.0)
            .sum_dim(3)
            .squeeze_dim(3); // [S, B, Z]
        let min = errors.min_dim(2).mean_dim(1).reshape([members]);
        let probs = softmax(prediction.prior_logits, 2).unsqueeze_dim::<4>(3); // [S, B, Z, 1]
        let expected = (probs * prediction.deltas.detach()).sum_dim(2); // [S, B, 1, D]
        let expectation = (delta - expected)
            .powf_scalar(2.0)
            .sum_dim(3)
            .mean_dim(1)
            .reshape([members]);
        LatentPolicyLosses { min, expectation }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LatentPolicyNetworkConfig;
    use crate::ensemble::side_by_side::{
        SideBySide, assert_members_train_as_their_networks, assert_swapped_seeds_are_caught,
        autodiff_step, random_states, stack_members,
    };
    use burn::optim::{AdamConfig, GradientsParams};

    /// Step 1's updates on `(s, s')` pairs of `dim` values with `latents` latents: batch 32,
    /// Adam with beta1 0.5 at 2e-4 (the trainer's `HostAdam`, whose arithmetic is burn's
    /// Adam's); gradients by the hand-written backward pass, as the trainer takes them, or by
    /// autodiff through `losses`.
    struct StepOne {
        dim: usize,
        latents: usize,
        hand_written: bool,
    }

    /// CartPole's sizes, as the trainer takes its gradients.
    const CARTPOLE: StepOne = StepOne {
        dim: 4,
        latents: 2,
        hand_written: true,
    };

    impl SideBySide for StepOne {
        type Network = LatentPolicyNetwork;
        type Ensemble = EnsembleLatentPolicyNetwork;
        type Batch = (Tensor<2>, Tensor<2>);

        fn network(&self, device: &Device) -> LatentPolicyNetwork {
            LatentPolicyNetworkConfig::new(self.dim, self.latents).init(device)
        }

        fn stack(&self, networks: &[LatentPolicyNetwork]) -> EnsembleLatentPolicyNetwork {
            EnsembleLatentPolicyNetwork::stack(networks)
        }

        fn member(
            &self,
            ensemble: &EnsembleLatentPolicyNetwork,
            index: usize,
        ) -> LatentPolicyNetwork {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            let states = random_states(32, self.dim, device);
            let next = states.clone() + random_states(32, self.dim, device).mul_scalar(0.1);
            (states, next)
        }

        fn network_step(
            &self,
            network: &LatentPolicyNetwork,
            (states, next): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            if self.hand_written {
                let (losses, grads) = network
                    .losses_and_gradients(states.clone(), next.clone())
                    .expect("a vector network");
                (losses.min + losses.expectation, grads)
            } else {
                let losses = network.losses(states.clone(), next.clone());
                autodiff_step(losses.min + losses.expectation, network)
            }
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleLatentPolicyNetwork,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let states = stack_members(batches, |b| b.0.clone());
            let next = stack_members(batches, |b| b.1.clone());
            if self.hand_written {
                let (losses, grads) = ensemble.losses_and_gradients(states, next);
                (losses.min + losses.expectation, grads)
            } else {
                let losses = ensemble.losses(states, next);
                autodiff_step(losses.min + losses.expectation, ensemble)
            }
        }

        fn optimizer(&self) -> AdamConfig {
            AdamConfig::new().with_beta_1(0.5).with_epsilon(1e-8)
        }

        fn learning_rate(&self) -> f64 {
            2e-4
        }
    }

    #[test]
    fn hand_written_gradients_train_each_member_as_its_separate_network() {
        assert_members_train_as_their_networks(&CARTPOLE);
        // Acrobot's sizes, and a single latent (whose one-hot codes are a column of ones).
        for latents in [3, 1] {
            assert_members_train_as_their_networks(&StepOne {
                dim: 6,
                latents,
                ..CARTPOLE
            });
        }
    }

    #[test]
    fn autodiff_through_the_losses_trains_each_member_as_its_separate_network() {
        assert_members_train_as_their_networks(&StepOne {
            hand_written: false,
            ..CARTPOLE
        });
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        for hand_written in [true, false] {
            assert_swapped_seeds_are_caught(&StepOne {
                hand_written,
                ..CARTPOLE
            });
        }
    }
}
