//! S centred Q-networks ([`CentredMlpQNetwork`]) trained side by side as one module. The
//! members' pixels sit side by side as the channels of one batch norm, so each member's pixels
//! are centred by their own batch statistics and running averages, exactly as alone.

use super::ensemble_mlp_q_network::EnsembleMlpQNetwork;
use crate::{CentredMlpQNetwork, MlpQNetwork};
use burn::module::{Param, RunningState};
use burn::nn::BatchNorm;
use burn::prelude::*;

/// Member `s` computes exactly what the [`CentredMlpQNetwork`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleCentredMlpQNetwork {
    /// `members * input_dim` channels, member by member.
    centring: BatchNorm,
    head: EnsembleMlpQNetwork,
}

impl EnsembleCentredMlpQNetwork {
    /// The `networks` as members, in order; all must share one shape.
    pub fn stack(networks: &[CentredMlpQNetwork]) -> Self {
        assert!(
            !networks.is_empty(),
            "an ensemble needs at least one member"
        );
        let side_by_side = |part: &dyn Fn(&BatchNorm) -> Tensor<1>| {
            Tensor::cat(networks.iter().map(|n| part(&n.centring)).collect(), 0).detach()
        };
        let first = &networks[0].centring;
        let centring = BatchNorm {
            gamma: Param::from_tensor(side_by_side(&|norm| norm.gamma.val())),
            beta: Param::from_tensor(side_by_side(&|norm| norm.beta.val())),
            training: first.training.clone(),
            running_mean: RunningState::new(side_by_side(&|norm| norm.running_mean.value())),
            running_var: RunningState::new(side_by_side(&|norm| norm.running_var.value())),
            momentum: first.momentum,
            epsilon: first.epsilon,
        };
        let heads: Vec<MlpQNetwork> = networks.iter().map(|n| n.head.clone()).collect();
        Self {
            centring,
            head: EnsembleMlpQNetwork::stack(&heads),
        }
    }

    pub fn members(&self) -> usize {
        self.head.members()
    }

    /// Member `index` as the plain network it stands for.
    pub fn member(&self, index: usize) -> CentredMlpQNetwork {
        let width = self.centring.gamma.dims()[0] / self.members();
        let own = |values: Tensor<1>| values.slice(index * width..(index + 1) * width).detach();
        let norm = &self.centring;
        CentredMlpQNetwork {
            centring: BatchNorm {
                gamma: Param::from_tensor(own(norm.gamma.val())),
                beta: Param::from_tensor(own(norm.beta.val())),
                training: norm.training.clone(),
                running_mean: RunningState::new(own(norm.running_mean.value())),
                running_var: RunningState::new(own(norm.running_var.value())),
                momentum: norm.momentum,
                epsilon: norm.epsilon,
            },
            head: self.head.member(index),
        }
    }

    /// `[members, batch, input_dim]` states to `[members, batch, num_actions]` Q-values:
    /// member `s` reads `states[s]`. Every member's batch has the same size.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        let [members, batch, width] = states.dims();
        let side_by_side = states.swap_dims(0, 1).reshape([batch, members * width]);
        let centred: Tensor<3> = self
            .centring
            .forward(side_by_side)
            .reshape([batch, members, width]);
        self.head.forward(centred.swap_dims(0, 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CentredMlpQNetworkConfig;
    use burn::module::ModuleVisitor;
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    const MEMBERS: usize = 3;
    const BATCH: usize = 8;
    const PIXELS: usize = 6;

    /// Every float parameter and running statistic's values, in visiting order.
    fn values(network: &CentredMlpQNetwork) -> Vec<f32> {
        struct Values(Vec<f32>);
        impl ModuleVisitor for Values {
            fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
                self.0
                    .extend(param.val().into_data().try_into_vec::<f32>().unwrap());
            }
        }
        let mut values = Values(Vec::new());
        network.visit(&mut values);
        values
            .0
            .into_iter()
            .chain(
                network
                    .centring
                    .running_mean
                    .value()
                    .into_data()
                    .try_into_vec::<f32>()
                    .unwrap(),
            )
            .collect()
    }

    fn network(seed: u64, device: &Device) -> CentredMlpQNetwork {
        device.seed(seed);
        let network = CentredMlpQNetworkConfig::new(3, PIXELS)
            .with_hidden(vec![16])
            .init(device);
        let _ = values(&network);
        network
    }

    /// Member `s`'s pixels at `step`: columns of different means and spreads.
    fn states(s: usize, step: usize, device: &Device) -> Tensor<2> {
        device.seed(100 * s as u64 + step as u64);
        let noise = Tensor::<2>::random([BATCH, PIXELS], Distribution::Normal(0.0, 1.0), device);
        noise * (s as f32 + 1.0) + 2.0
    }

    /// Trains separate networks of seeds 0..MEMBERS and an ensemble stacked from
    /// `ensemble_seeds` for 20 Adam steps on the same batches: the largest relative difference
    /// of any member's parameters and running means from its separate network's.
    fn train_side_by_side(ensemble_seeds: &[u64]) -> f32 {
        #[allow(deprecated)]
        let device = Device::ndarray().autodiff();
        let mut separate: Vec<_> = (0..MEMBERS as u64).map(|s| network(s, &device)).collect();
        let stacked: Vec<_> = ensemble_seeds
            .iter()
            .map(|&s| network(s, &device))
            .collect();
        let mut ensemble = EnsembleCentredMlpQNetwork::stack(&stacked);
        let mut optimizers: Vec<_> = (0..MEMBERS).map(|_| AdamConfig::new().init()).collect();
        let mut ensemble_optimizer = AdamConfig::new().init();
        for step in 0..20 {
            let batches: Vec<Tensor<2>> = (0..MEMBERS).map(|s| states(s, step, &device)).collect();
            for (s, batch) in batches.iter().enumerate() {
                let net = separate[s].clone();
                let loss = net.forward(batch.clone()).powf_scalar(2.0).mean();
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                separate[s] = optimizers[s].step(1e-2, net, grads);
            }
            let q = ensemble.forward(Tensor::stack(batches, 0));
            let loss = q.powf_scalar(2.0).mean_dim(2).mean_dim(1).sum();
            let grads = GradientsParams::from_grads(loss.backward(), &ensemble);
            ensemble = ensemble_optimizer.step(1e-2, ensemble, grads);
        }
        (0..MEMBERS)
            .map(|s| {
                values(&ensemble.member(s))
                    .iter()
                    .zip(values(&separate[s]))
                    .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-3))
                    .fold(0.0, f32::max)
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn each_member_is_centred_and_trained_exactly_as_its_separate_network() {
        let difference = train_side_by_side(&[0, 1, 2]);
        assert!(difference < 1e-5, "members differ by {difference}");
    }

    #[test]
    fn a_member_stacked_from_another_seed_is_caught() {
        let difference = train_side_by_side(&[0, 2, 1]);
        assert!(
            difference > 1e-3,
            "swapped seeds went unnoticed: {difference}"
        );
    }

    #[test]
    #[allow(deprecated)]
    fn inference_uses_each_members_running_statistics() {
        let device = Device::ndarray();
        let networks: Vec<_> = (0..MEMBERS as u64).map(|s| network(s, &device)).collect();
        let ensemble = EnsembleCentredMlpQNetwork::stack(&networks);
        let batches: Vec<Tensor<2>> = (0..MEMBERS).map(|s| states(s, 0, &device)).collect();
        let q = ensemble.forward(Tensor::stack(batches.clone(), 0));
        for (s, batch) in batches.into_iter().enumerate() {
            let alone = networks[s].forward(batch);
            let together: Tensor<2> = q.clone().slice(s![s]).squeeze_dim(0);
            let difference = (alone - together).abs().max().into_scalar::<f32>();
            assert!(difference < 1e-5, "member {s} differs by {difference}");
        }
    }
}
