//! One Q-network update for S seeds: today's plain network (one seed a call) beside an
//! ensemble of S members updated as one computation, on CartPole's MLP (4-256-256-2, batch 64)
//! with the DQN trainer's optimizer (host Adam). What S seeds cost against one.

use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::train::HostAdam;
use perceptual_goals_models::{EnsembleMlpQNetwork, MlpQNetwork, MlpQNetworkConfig};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const BATCH: usize = 64;
const LEARNING_RATE: f64 = 2.3e-3;

fn network(device: &Device) -> MlpQNetwork {
    MlpQNetworkConfig::new(4, 2)
        .with_hidden(vec![256, 256])
        .init(device)
}

/// A batch's taken actions `[.., batch, 1]` and TD targets.
fn actions<const D: usize>(shape: [usize; D], device: &Device) -> Tensor<D, Int> {
    Tensor::<D>::random(shape, Distribution::Uniform(0.0, 2.0), device)
        .int()
        .clamp(0, 1)
}

fn updates(c: &mut Criterion) {
    let device = Device::flex().autodiff();
    let mut group = c.benchmark_group("q_update_mlp256_batch64_seeds");
    let (states, taken, targets) = (
        Tensor::<2>::random([BATCH, 4], Distribution::Normal(0.0, 1.0), &device),
        actions([BATCH, 1], &device),
        Tensor::<2>::random([BATCH, 1], Distribution::Normal(1.0, 1.0), &device),
    );
    let mut plain = network(&device);
    let mut optimizer = ModuleOptimizer::from(HostAdam::burn_defaults());
    group.bench_function("plain_s1", |b| {
        b.iter(|| {
            let q = plain.forward(states.clone()).gather(1, taken.clone());
            let loss = (q - targets.clone()).powf_scalar(2.0).mean();
            let grads = GradientsParams::from_grads(loss.backward(), &plain);
            plain = optimizer.step(LEARNING_RATE, plain.clone(), grads);
        })
    });
    for members in [1, 5, 10] {
        let mut ensemble =
            EnsembleMlpQNetwork::stack(&(0..members).map(|_| network(&device)).collect::<Vec<_>>());
        let mut optimizer = ModuleOptimizer::from(HostAdam::burn_defaults());
        let states =
            Tensor::<3>::random([members, BATCH, 4], Distribution::Normal(0.0, 1.0), &device);
        let taken = actions([members, BATCH, 1], &device);
        let targets =
            Tensor::<3>::random([members, BATCH, 1], Distribution::Normal(1.0, 1.0), &device);
        group.bench_function(format!("ensemble_s{members}"), |b| {
            b.iter(|| {
                let q = ensemble.forward(states.clone()).gather(2, taken.clone());
                // Each member's mean loss, summed: every member gets its own gradient.
                let loss = (q - targets.clone()).powf_scalar(2.0).mean_dim(1).sum();
                let grads = GradientsParams::from_grads(loss.backward(), &ensemble);
                ensemble = optimizer.step(LEARNING_RATE, ensemble.clone(), grads);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, updates);
criterion_main!(benches);
