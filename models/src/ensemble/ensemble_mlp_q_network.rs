//! S Q-networks for vector states ([`MlpQNetwork`]) trained side by side as one module: the
//! DQN runs of S seeds in one batched computation.

use super::ensemble_linear::EnsembleLinear;
use crate::MlpQNetwork;
use burn::nn::Relu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`MlpQNetwork`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleMlpQNetwork {
    hidden: Vec<EnsembleLinear>,
    output: EnsembleLinear,
    activation: Relu,
}

impl EnsembleMlpQNetwork {
    /// The `networks` as members, in order, each initialised as its own seed's network (e.g.
    /// built and drawn one after the other with their seeds); all must share one shape.
    pub fn stack(networks: &[MlpQNetwork]) -> Self {
        assert!(
            !networks.is_empty(),
            "an ensemble needs at least one member"
        );
        let depth = networks[0].hidden.len();
        assert!(
            networks.iter().all(|n| n.hidden.len() == depth),
            "ensemble members must have the same layers"
        );
        let hidden = (0..depth)
            .map(|layer| {
                let layers: Vec<_> = networks.iter().map(|n| n.hidden[layer].clone()).collect();
                EnsembleLinear::stack(&layers)
            })
            .collect();
        let outputs: Vec<_> = networks.iter().map(|n| n.output.clone()).collect();
        Self {
            hidden,
            output: EnsembleLinear::stack(&outputs),
            activation: Relu::new(),
        }
    }

    pub fn members(&self) -> usize {
        self.output.members()
    }

    /// Member `index` as the plain network it stands for (for saving, evaluating or acting
    /// alone).
    pub fn member(&self, index: usize) -> MlpQNetwork {
        MlpQNetwork {
            hidden: self.hidden.iter().map(|l| l.member(index)).collect(),
            output: self.output.member(index),
            activation: Relu::new(),
        }
    }

    /// `[members, batch, input_dim]` states to `[members, batch, num_actions]` Q-values:
    /// member `s` reads `states[s]`.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        let x = self
            .hidden
            .iter()
            .fold(states, |x, layer| self.activation.forward(layer.forward(x)));
        self.output.forward(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::side_by_side::{
        SideBySide, assert_members_train_as_their_networks, assert_swapped_seeds_are_caught,
        autodiff_step, parameter_difference, seeded, train_side_by_side,
    };
    use crate::{MlpQNetworkConfig, clip_member_gradients};
    use burn::grad_clipping::GradientClippingConfig;
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    const BATCH: usize = 16;

    /// How the ensemble's gradients are clipped when the separate networks' are clipped to a
    /// norm of `CLIP` by burn.
    #[derive(Clone, Copy, PartialEq)]
    enum Clipping {
        /// Neither is clipped.
        None,
        /// Each member's slice by its own norm ([`clip_member_gradients`]).
        PerMember,
        /// The ensemble's whole tensors, as burn's clipping would.
        WholeTensors,
    }

    /// Small enough that the TD errors' gradients are clipped at every step.
    const CLIP: f32 = 0.05;

    /// DQN's squared TD error on random transitions, with Adam, clipped as `.0` says.
    struct TdUpdates(Clipping);

    /// The squared TD error of `q [batch, actions]` at `actions` against `targets`.
    fn td_loss(q: Tensor<2>, actions: Tensor<2, Int>, targets: Tensor<1>) -> Tensor<1> {
        let taken: Tensor<1> = q.gather(1, actions).squeeze_dim(1);
        (taken - targets).powf_scalar(2.0).mean()
    }

    impl SideBySide for TdUpdates {
        type Network = MlpQNetwork;
        type Ensemble = EnsembleMlpQNetwork;
        /// States, the actions taken and their TD targets.
        type Batch = (Tensor<2>, Tensor<2, Int>, Tensor<1>);

        fn network(&self, device: &Device) -> MlpQNetwork {
            MlpQNetworkConfig::new(3, 5)
                .with_hidden(vec![32, 32])
                .init(device)
        }

        fn stack(&self, networks: &[MlpQNetwork]) -> EnsembleMlpQNetwork {
            EnsembleMlpQNetwork::stack(networks)
        }

        fn member(&self, ensemble: &EnsembleMlpQNetwork, index: usize) -> MlpQNetwork {
            ensemble.member(index)
        }

        fn batch(&self, device: &Device) -> Self::Batch {
            let states = Tensor::random([BATCH, 3], Distribution::Normal(0.0, 1.0), device);
            let actions = Tensor::<2>::random([BATCH, 1], Distribution::Uniform(0.0, 5.0), device)
                .int()
                .clamp(0, 4);
            let targets = Tensor::random([BATCH], Distribution::Normal(1.0, 2.0), device);
            (states, actions, targets)
        }

        fn network_step(
            &self,
            network: &MlpQNetwork,
            (states, actions, targets): &Self::Batch,
        ) -> (Tensor<1>, GradientsParams) {
            let q = network.forward(states.clone());
            autodiff_step(td_loss(q, actions.clone(), targets.clone()), network)
        }

        fn ensemble_step(
            &self,
            ensemble: &EnsembleMlpQNetwork,
            batches: &[Self::Batch],
        ) -> (Tensor<1>, GradientsParams) {
            let states = Tensor::stack(batches.iter().map(|b| b.0.clone()).collect(), 0);
            let q = ensemble.forward(states);
            let losses: Vec<Tensor<1>> = batches
                .iter()
                .enumerate()
                .map(|(s, (_, actions, targets))| {
                    let q_s: Tensor<2> = q.clone().slice(s![s]).squeeze_dim(0);
                    td_loss(q_s, actions.clone(), targets.clone())
                })
                .collect();
            // The members' losses summed: each member's gradient is its own loss's.
            autodiff_step(Tensor::cat(losses, 0), ensemble)
        }

        fn optimizer(&self) -> AdamConfig {
            let clipped = (self.0 != Clipping::None).then_some(GradientClippingConfig::Norm(CLIP));
            AdamConfig::new().with_grad_clipping(clipped)
        }

        fn ensemble_optimizer(&self) -> AdamConfig {
            let whole_tensors = self.0 == Clipping::WholeTensors;
            AdamConfig::new()
                .with_grad_clipping(whole_tensors.then_some(GradientClippingConfig::Norm(CLIP)))
        }

        fn before_ensemble_step(
            &self,
            ensemble: &EnsembleMlpQNetwork,
            grads: &mut GradientsParams,
        ) {
            if self.0 == Clipping::PerMember {
                clip_member_gradients(ensemble, grads, CLIP, ensemble.members());
            }
        }

        fn learning_rate(&self) -> f64 {
            1e-3
        }
    }

    #[test]
    fn each_member_trains_exactly_as_its_separate_network_would() {
        for clipping in [Clipping::None, Clipping::PerMember] {
            assert_members_train_as_their_networks(&TdUpdates(clipping));
        }
    }

    #[test]
    fn clipping_the_ensembles_whole_tensors_would_mix_the_members() {
        let differences = train_side_by_side(&TdUpdates(Clipping::WholeTensors), &[0, 1, 2, 3]);
        assert!(
            differences.parameters > 1e-3,
            "whole-tensor clipping went unnoticed: {differences:?}"
        );
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        for clipping in [Clipping::None, Clipping::PerMember] {
            assert_swapped_seeds_are_caught(&TdUpdates(clipping));
        }
    }

    #[test]
    fn a_member_comes_back_as_the_network_it_was_stacked_from() {
        #[allow(deprecated)]
        let device = Device::ndarray();
        let case = TdUpdates(Clipping::None);
        let networks: Vec<_> = (0..3)
            .map(|s| seeded(case.network(&device), s, &device))
            .collect();
        let ensemble = EnsembleMlpQNetwork::stack(&networks);
        assert_eq!(ensemble.members(), 3);
        let states = Tensor::<2>::random([7, 3], Distribution::Normal(0.0, 1.0), &device);
        let together = ensemble.forward(Tensor::stack(vec![states.clone(); 3], 0));
        for (s, network) in networks.iter().enumerate() {
            assert_eq!(parameter_difference(&ensemble.member(s), network), 0.0);
            let alone = network.forward(states.clone());
            let member: Tensor<2> = together.clone().slice(s![s]).squeeze_dim(0);
            let gap = (member - alone).abs().max().into_scalar::<f32>();
            assert!(gap < 1e-6, "member {s} computes other Q-values: {gap}");
        }
    }
}
