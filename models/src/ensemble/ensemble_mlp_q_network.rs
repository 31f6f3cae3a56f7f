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
    use crate::{MlpQNetworkConfig, clip_member_gradients};
    use burn::grad_clipping::GradientClippingConfig;
    use burn::module::{ModuleVisitor, Param};
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    const MEMBERS: usize = 4;
    const BATCH: usize = 16;
    const STEPS: usize = 20;

    /// Every float parameter's values, in visiting order.
    #[derive(Default)]
    struct Values(Vec<Vec<f32>>);

    impl ModuleVisitor for Values {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0.push(
                param
                    .val()
                    .into_data()
                    .convert::<f32>()
                    .try_to_vec()
                    .unwrap(),
            );
        }
    }

    fn values(network: &MlpQNetwork) -> Vec<Vec<f32>> {
        let mut values = Values::default();
        network.visit(&mut values);
        values.0
    }

    /// The largest difference between two networks' parameters, relative to the parameter's
    /// size (with a floor of 1e-3, so values near zero compare absolutely).
    fn max_relative_difference(a: &MlpQNetwork, b: &MlpQNetwork) -> f32 {
        values(a)
            .iter()
            .flatten()
            .zip(values(b).iter().flatten())
            .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-3))
            .fold(0.0, f32::max)
    }

    /// Member `seed`'s network, drawn right after seeding as a separate training would be.
    fn network(seed: u64, device: &Device) -> MlpQNetwork {
        device.seed(seed);
        let network = MlpQNetworkConfig::new(3, 5)
            .with_hidden(vec![32, 32])
            .init(device);
        let _ = values(&network); // draw the lazily initialised weights now
        network
    }

    /// Member `s`'s batch at `step`: states, the actions taken and their TD targets.
    fn batch(s: usize, step: usize, device: &Device) -> (Tensor<2>, Tensor<2, Int>, Tensor<1>) {
        device.seed(1000 * s as u64 + step as u64);
        let states = Tensor::random([BATCH, 3], Distribution::Normal(0.0, 1.0), device);
        let actions = Tensor::<2>::random([BATCH, 1], Distribution::Uniform(0.0, 5.0), device)
            .int()
            .clamp(0, 4);
        let targets = Tensor::random([BATCH], Distribution::Normal(1.0, 2.0), device);
        (states, actions, targets)
    }

    /// The squared TD error of `q [batch, actions]` at `actions` against `targets`.
    fn td_loss(q: Tensor<2>, actions: Tensor<2, Int>, targets: Tensor<1>) -> Tensor<1> {
        let taken: Tensor<1> = q.gather(1, actions).squeeze_dim(1);
        (taken - targets).powf_scalar(2.0).mean()
    }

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

    /// Trains `MEMBERS` separate networks and one ensemble stacked from `ensemble_members` on
    /// the same batches for `STEPS` Adam steps; returns the largest relative difference of any
    /// loss and of any member's parameters against its separate network's.
    fn train_side_by_side(ensemble_members: &[u64], clipping: Clipping) -> (f32, f32) {
        #[allow(deprecated)]
        let device = Device::ndarray().autodiff();
        let mut separate: Vec<MlpQNetwork> =
            (0..MEMBERS as u64).map(|s| network(s, &device)).collect();
        let stacked: Vec<MlpQNetwork> = ensemble_members
            .iter()
            .map(|&s| network(s, &device))
            .collect();
        let mut ensemble = EnsembleMlpQNetwork::stack(&stacked);
        let clipped = (clipping != Clipping::None).then_some(GradientClippingConfig::Norm(CLIP));
        let mut optimizers: Vec<_> = (0..MEMBERS)
            .map(|_| AdamConfig::new().with_grad_clipping(clipped.clone()).init())
            .collect();
        let whole_tensors = clipping == Clipping::WholeTensors;
        let mut ensemble_optimizer = AdamConfig::new()
            .with_grad_clipping(whole_tensors.then_some(GradientClippingConfig::Norm(CLIP)))
            .init();
        let mut loss_difference = 0.0f32;
        for step in 0..STEPS {
            let batches: Vec<_> = (0..MEMBERS).map(|s| batch(s, step, &device)).collect();
            let mut separate_losses = Vec::new();
            for (s, (states, actions, targets)) in batches.iter().enumerate() {
                let net = separate[s].clone();
                let loss = td_loss(
                    net.forward(states.clone()),
                    actions.clone(),
                    targets.clone(),
                );
                separate_losses.push(loss.clone().into_scalar::<f32>());
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                separate[s] = optimizers[s].step(1e-3, net, grads);
            }
            let states = Tensor::stack(batches.iter().map(|b| b.0.clone()).collect(), 0);
            let q = ensemble.forward(states);
            let losses: Vec<Tensor<1>> = (0..MEMBERS)
                .map(|s| {
                    let q_s: Tensor<2> = q.clone().slice(s![s]).squeeze_dim(0);
                    td_loss(q_s, batches[s].1.clone(), batches[s].2.clone())
                })
                .collect();
            for (loss, separate_loss) in losses.iter().zip(&separate_losses) {
                let loss = loss.clone().into_scalar::<f32>();
                loss_difference = loss_difference
                    .max((loss - separate_loss).abs() / separate_loss.abs().max(1e-3));
            }
            // The members' losses summed: each member's gradient is its own loss's.
            let total = Tensor::cat(losses, 0).sum();
            let mut grads = GradientsParams::from_grads(total.backward(), &ensemble);
            if clipping == Clipping::PerMember {
                clip_member_gradients(&ensemble, &mut grads, CLIP, MEMBERS);
            }
            ensemble = ensemble_optimizer.step(1e-3, ensemble, grads);
        }
        let parameter_difference = (0..MEMBERS)
            .map(|s| max_relative_difference(&ensemble.member(s), &separate[s]))
            .fold(0.0, f32::max);
        (loss_difference, parameter_difference)
    }

    #[test]
    fn each_member_trains_exactly_as_its_separate_network_would() {
        for clipping in [Clipping::None, Clipping::PerMember] {
            let (losses, parameters) = train_side_by_side(&[0, 1, 2, 3], clipping);
            assert!(losses < 1e-5, "losses differ by {losses}");
            assert!(parameters < 1e-5, "parameters differ by {parameters}");
        }
    }

    #[test]
    fn clipping_the_ensembles_whole_tensors_would_mix_the_members() {
        let (_, parameters) = train_side_by_side(&[0, 1, 2, 3], Clipping::WholeTensors);
        assert!(
            parameters > 1e-3,
            "whole-tensor clipping went unnoticed: {parameters}"
        );
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        let (losses, parameters) = train_side_by_side(&[0, 2, 1, 3], Clipping::None);
        assert!(
            losses > 1e-3 && parameters > 1e-3,
            "swapped seeds went unnoticed: {losses}, {parameters}"
        );
    }

    #[test]
    fn a_member_comes_back_as_the_network_it_was_stacked_from() {
        #[allow(deprecated)]
        let device = Device::ndarray();
        let networks: Vec<_> = (0..3).map(|s| network(s, &device)).collect();
        let ensemble = EnsembleMlpQNetwork::stack(&networks);
        assert_eq!(ensemble.members(), 3);
        let states = Tensor::<2>::random([7, 3], Distribution::Normal(0.0, 1.0), &device);
        let together = ensemble.forward(Tensor::stack(vec![states.clone(); 3], 0));
        for (s, network) in networks.iter().enumerate() {
            assert_eq!(max_relative_difference(&ensemble.member(s), network), 0.0);
            let alone = network.forward(states.clone());
            let member: Tensor<2> = together.clone().slice(s![s]).squeeze_dim(0);
            let gap = (member - alone).abs().max().into_scalar::<f32>();
            assert!(gap < 1e-6, "member {s} computes other Q-values: {gap}");
        }
    }
}
