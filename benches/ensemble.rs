//! What S seeds cost as one ensemble against S plain networks, on Flex: four updates as the
//! trainers take them (ILPO's step-1 gradient step, the remapping's gradient step, BCO's
//! inverse-model update and DQN's CartPole Q update), each for S = 1, 5 and 10 seeds, both as
//! S plain networks updated one after the other (S = 1 is today's training of one seed) and as
//! one ensemble of S members updated in one computation.

use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::train::HostAdam;
use perceptual_goals::train::adam::tensorflow_adam;
use perceptual_goals_models::{
    ActionRemapNetwork, ActionRemapNetworkConfig, BcoNetworksConfig, EnsembleActionRemapNetwork,
    EnsembleInverseDynamics, EnsembleLatentPolicyNetwork, EnsembleMlpQNetwork, InverseDynamics,
    LatentPolicyNetwork, LatentPolicyNetworkConfig, MlpQNetwork, MlpQNetworkConfig,
};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const SEEDS: [usize; 3] = [1, 5, 10];

/// One kind of update, for a plain network and for an ensemble of such networks.
trait Update {
    type Network: Module;
    type Ensemble: Module;
    /// One seed's batch.
    type Batch;
    /// S seeds' batches, stacked on a leading member dimension.
    type Batches;

    fn network(&self, device: &Device) -> Self::Network;
    fn stack(&self, networks: &[Self::Network]) -> Self::Ensemble;
    fn batch(&self, device: &Device) -> Self::Batch;
    fn batches(&self, members: usize, device: &Device) -> Self::Batches;
    fn optimizer(&self) -> ModuleOptimizer;
    fn learning_rate(&self) -> f64;
    fn gradients(&self, network: &Self::Network, batch: &Self::Batch) -> GradientsParams;
    fn ensemble_gradients(
        &self,
        ensemble: &Self::Ensemble,
        batches: &Self::Batches,
    ) -> GradientsParams;
}

/// The rows `plain_s{S}` (S networks, each with its optimizer and batch, one after the other)
/// and `ensemble_s{S}` (one ensemble of S members, one optimizer step) of group `name`.
fn rows<U: Update>(c: &mut Criterion, name: &str, update: U) {
    let device = Device::flex().autodiff();
    let lr = update.learning_rate();
    let mut group = c.benchmark_group(name);
    for members in SEEDS {
        let mut networks: Vec<U::Network> = (0..members).map(|_| update.network(&device)).collect();
        let mut optimizers: Vec<ModuleOptimizer> =
            (0..members).map(|_| update.optimizer()).collect();
        let batches: Vec<U::Batch> = (0..members).map(|_| update.batch(&device)).collect();
        group.bench_function(format!("plain_s{members}"), |b| {
            b.iter(|| {
                for ((network, optimizer), batch) in
                    networks.iter_mut().zip(&mut optimizers).zip(&batches)
                {
                    let grads = update.gradients(network, batch);
                    *network = optimizer.step(lr, network.clone(), grads);
                }
            })
        });
        let mut ensemble = update.stack(&networks);
        let mut optimizer = update.optimizer();
        let batches = update.batches(members, &device);
        group.bench_function(format!("ensemble_s{members}"), |b| {
            b.iter(|| {
                let grads = update.ensemble_gradients(&ensemble, &batches);
                ensemble = optimizer.step(lr, ensemble.clone(), grads);
            })
        });
    }
    group.finish();
}

fn normal<const D: usize>(shape: [usize; D], device: &Device) -> Tensor<D> {
    Tensor::random(shape, Distribution::Normal(0.0, 1.0), device)
}

/// Classes drawn uniformly from `0..classes`.
fn classes<const D: usize>(shape: [usize; D], classes: usize, device: &Device) -> Tensor<D, Int> {
    Tensor::<D>::random(shape, Distribution::Uniform(0.0, classes as f64), device)
        .int()
        .clamp(0, classes as i64 - 1)
}

/// ILPO step 1 on Acrobot-sized pairs (|Z| = 3, batch 32): hand-written gradients and
/// [`HostAdam`] with beta1 0.5, as `train_latent_policy` takes its steps.
struct StepOne;

impl Update for StepOne {
    type Network = LatentPolicyNetwork;
    type Ensemble = EnsembleLatentPolicyNetwork;
    type Batch = (Tensor<2>, Tensor<2>);
    type Batches = (Tensor<3>, Tensor<3>);

    fn network(&self, device: &Device) -> LatentPolicyNetwork {
        LatentPolicyNetworkConfig::new(6, 3).init(device)
    }

    fn stack(&self, networks: &[LatentPolicyNetwork]) -> EnsembleLatentPolicyNetwork {
        EnsembleLatentPolicyNetwork::stack(networks)
    }

    fn batch(&self, device: &Device) -> Self::Batch {
        let states = normal([32, 6], device);
        (states.clone(), states + 0.1)
    }

    fn batches(&self, members: usize, device: &Device) -> Self::Batches {
        let states = normal([members, 32, 6], device);
        (states.clone(), states + 0.1)
    }

    fn optimizer(&self) -> ModuleOptimizer {
        ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8))
    }

    fn learning_rate(&self) -> f64 {
        2e-4
    }

    fn gradients(&self, network: &LatentPolicyNetwork, (s, next): &Self::Batch) -> GradientsParams {
        let (_, grads) = network
            .losses_and_gradients(s.clone(), next.clone())
            .expect("a vector network");
        grads
    }

    fn ensemble_gradients(
        &self,
        ensemble: &EnsembleLatentPolicyNetwork,
        (s, next): &Self::Batches,
    ) -> GradientsParams {
        ensemble.losses_and_gradients(s.clone(), next.clone()).1
    }
}

/// ILPO step 2's remapping on Acrobot-sized labelled transitions (|Z| = |A| = 3, batch 32):
/// the importance-weighted cross-entropy, autodiff and TensorFlow's Adam at 2e-3, as
/// `train_step` of the remapping takes it (the labels given, not computed).
struct RemapStep;

impl Update for RemapStep {
    type Network = ActionRemapNetwork;
    type Ensemble = EnsembleActionRemapNetwork;
    /// States, latents, actions and weights.
    type Batch = (Tensor<2>, Tensor<1, Int>, Tensor<1, Int>, Tensor<1>);
    type Batches = (Tensor<3>, Tensor<2, Int>, Tensor<2, Int>, Tensor<2>);

    fn network(&self, device: &Device) -> ActionRemapNetwork {
        ActionRemapNetworkConfig::new(6, 3, 3).init(device)
    }

    fn stack(&self, networks: &[ActionRemapNetwork]) -> EnsembleActionRemapNetwork {
        EnsembleActionRemapNetwork::stack(networks)
    }

    fn batch(&self, device: &Device) -> Self::Batch {
        (
            normal([32, 6], device),
            classes([32], 3, device),
            classes([32], 3, device),
            Tensor::ones([32], device).mul_scalar(3.0),
        )
    }

    fn batches(&self, members: usize, device: &Device) -> Self::Batches {
        (
            normal([members, 32, 6], device),
            classes([members, 32], 3, device),
            classes([members, 32], 3, device),
            Tensor::ones([members, 32], device).mul_scalar(3.0),
        )
    }

    fn optimizer(&self) -> ModuleOptimizer {
        tensorflow_adam().init()
    }

    fn learning_rate(&self) -> f64 {
        2e-3
    }

    fn gradients(
        &self,
        network: &ActionRemapNetwork,
        (s, z, a, w): &Self::Batch,
    ) -> GradientsParams {
        let loss = network.weighted_loss(s.clone(), z.clone(), a.clone(), w.clone());
        GradientsParams::from_grads(loss.backward(), network)
    }

    fn ensemble_gradients(
        &self,
        ensemble: &EnsembleActionRemapNetwork,
        (s, z, a, w): &Self::Batches,
    ) -> GradientsParams {
        let loss = ensemble.weighted_loss(s.clone(), z.clone(), a.clone(), w.clone());
        GradientsParams::from_grads(loss.sum().backward(), ensemble)
    }
}

/// BCO's inverse-model update on CartPole-sized transitions (batch 32): autodiff and
/// TensorFlow's Adam at 2e-4, as `train_bco` takes it.
struct InverseStep;

impl Update for InverseStep {
    type Network = InverseDynamics;
    type Ensemble = EnsembleInverseDynamics;
    type Batch = (Tensor<2>, Tensor<2>, Tensor<1, Int>);
    type Batches = (Tensor<3>, Tensor<3>, Tensor<2, Int>);

    fn network(&self, device: &Device) -> InverseDynamics {
        BcoNetworksConfig::new(4, 2).init_inverse(device)
    }

    fn stack(&self, networks: &[InverseDynamics]) -> EnsembleInverseDynamics {
        EnsembleInverseDynamics::stack(networks)
    }

    fn batch(&self, device: &Device) -> Self::Batch {
        let states = normal([32, 4], device);
        (states.clone(), states + 0.1, classes([32], 2, device))
    }

    fn batches(&self, members: usize, device: &Device) -> Self::Batches {
        let states = normal([members, 32, 4], device);
        (
            states.clone(),
            states + 0.1,
            classes([members, 32], 2, device),
        )
    }

    fn optimizer(&self) -> ModuleOptimizer {
        tensorflow_adam().init()
    }

    fn learning_rate(&self) -> f64 {
        2e-4
    }

    fn gradients(&self, model: &InverseDynamics, (s, next, a): &Self::Batch) -> GradientsParams {
        let loss = model.loss(s.clone(), next.clone(), a.clone());
        GradientsParams::from_grads(loss.backward(), model)
    }

    fn ensemble_gradients(
        &self,
        ensemble: &EnsembleInverseDynamics,
        (s, next, a): &Self::Batches,
    ) -> GradientsParams {
        let loss = ensemble.loss(s.clone(), next.clone(), a.clone());
        GradientsParams::from_grads(loss.sum().backward(), ensemble)
    }
}

/// DQN's Q update on CartPole's MLP (4-256-256-2, batch 64): the squared TD error on given
/// targets and [`HostAdam`] with burn's defaults at 2.3e-3, as the DQN trainer takes it.
struct QStep;

impl Update for QStep {
    type Network = MlpQNetwork;
    type Ensemble = EnsembleMlpQNetwork;
    /// States, actions taken `[.., 1]` and TD targets `[.., 1]`.
    type Batch = (Tensor<2>, Tensor<2, Int>, Tensor<2>);
    type Batches = (Tensor<3>, Tensor<3, Int>, Tensor<3>);

    fn network(&self, device: &Device) -> MlpQNetwork {
        MlpQNetworkConfig::new(4, 2)
            .with_hidden(vec![256, 256])
            .init(device)
    }

    fn stack(&self, networks: &[MlpQNetwork]) -> EnsembleMlpQNetwork {
        EnsembleMlpQNetwork::stack(networks)
    }

    fn batch(&self, device: &Device) -> Self::Batch {
        (
            normal([64, 4], device),
            classes([64, 1], 2, device),
            normal([64, 1], device),
        )
    }

    fn batches(&self, members: usize, device: &Device) -> Self::Batches {
        (
            normal([members, 64, 4], device),
            classes([members, 64, 1], 2, device),
            normal([members, 64, 1], device),
        )
    }

    fn optimizer(&self) -> ModuleOptimizer {
        ModuleOptimizer::from(HostAdam::burn_defaults())
    }

    fn learning_rate(&self) -> f64 {
        2.3e-3
    }

    fn gradients(&self, network: &MlpQNetwork, (s, a, y): &Self::Batch) -> GradientsParams {
        let q = network.forward(s.clone()).gather(1, a.clone());
        let loss = (q - y.clone()).powf_scalar(2.0).mean();
        GradientsParams::from_grads(loss.backward(), network)
    }

    fn ensemble_gradients(
        &self,
        ensemble: &EnsembleMlpQNetwork,
        (s, a, y): &Self::Batches,
    ) -> GradientsParams {
        let q = ensemble.forward(s.clone()).gather(2, a.clone());
        // Each member's mean loss, summed: every member gets the gradient of its own.
        let loss = (q - y.clone()).powf_scalar(2.0).mean_dim(1).sum();
        GradientsParams::from_grads(loss.backward(), ensemble)
    }
}

fn updates(c: &mut Criterion) {
    rows(
        c,
        "ensemble_ilpo_step1_gradient_step_acrobot_z3_batch32",
        StepOne,
    );
    rows(
        c,
        "ensemble_ilpo_remap_gradient_step_acrobot_batch32",
        RemapStep,
    );
    rows(
        c,
        "ensemble_bco_inverse_update_cartpole_batch32",
        InverseStep,
    );
    rows(c, "ensemble_dqn_q_update_cartpole_mlp256_batch64", QStep);
}

criterion_group!(benches, updates);
criterion_main!(benches);
