//! ILPO speed: a whole step-1 epoch as `pgs reproduce ilpo --quick` trains it (50,000
//! Acrobot transitions, batch 32, through burn's Learner) on Flex; step-1 gradient steps
//! (Acrobot-sized latent policy network, batch 32) as step 1 takes them (hand-written gradients
//! and [`HostAdam`]) on NdArray and Flex, and with autodiff and burn's Adam (how step 1 took them
//! before) on Flex; the latency of one step-2 remapping update (label + gradient step); and
//! image step-1 gradient steps (A.4.2's network on platformer-sized pictures) on Flex.

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::data::record_demonstrations;
use perceptual_goals::envs::make;
use perceptual_goals::experiments::ilpo::IlpoExperiment;
use perceptual_goals::imitation::ilpo::train_latent_policy;
use perceptual_goals::rl::policy::RandomPolicy;
use perceptual_goals::train::HostAdam;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use perceptual_goals_models::{
    ActionRemapNetworkConfig, ConvEncoderConfig, LatentDistance, LatentPolicyNetworkConfig,
};
use rand::SeedableRng;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn batch(device: &Device, rows: usize) -> (Tensor<2>, Tensor<2>) {
    let s = Tensor::<2>::random([rows, 6], burn::tensor::Distribution::Default, device);
    (s.clone(), s + 0.1)
}

/// One epoch of step 1 with the quick run's settings on 50,000 transitions of a random policy
/// on Acrobot (500-step episodes): 1,563 batches of 32 (with `validation_share` 0).
fn step_one_epoch(c: &mut Criterion) {
    let mut group = c.benchmark_group("ilpo_step1_epoch_acrobot_50k_batch32");
    group.sample_size(10);
    let mut env = make("acrobot").unwrap();
    let mut random = RandomPolicy {
        num_actions: 3,
        rng: rand::rngs::StdRng::seed_from_u64(0),
    };
    let demos = record_demonstrations(env.as_mut(), &mut random, 1, 50_000, 0.0, 0)
        .unwrap()
        .without_actions();
    let config = perceptual_goals::imitation::ilpo::IlpoConfig {
        epochs: 1,
        validation_share: 0.0,
        ..IlpoExperiment::quick().ilpo
    };
    let dir = tempfile::tempdir().unwrap();
    let plan = TrainingPlan {
        dir: dir.path().to_path_buf(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let device = Device::flex();
    group.bench_function("flex", |b| {
        b.iter(|| train_latent_policy(&demos, 3, &config, &plan, 0, &device).unwrap())
    });
    group.finish();
}

fn step_one(c: &mut Criterion) {
    let mut group = c.benchmark_group("ilpo_step1_gradient_step_batch32");
    for (name, device) in [
        ("ndarray", perceptual_goals::device::ndarray()),
        ("flex", Device::flex()),
    ] {
        let device = device.autodiff();
        let mut net = LatentPolicyNetworkConfig::new(6, 3).init(&device);
        let mut optim = ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8));
        let (s, next) = batch(&device, 32);
        group.bench_function(name, |b| {
            b.iter(|| {
                let (_, grads) = net.losses_and_gradients(s.clone(), next.clone()).unwrap();
                net = optim.step(2e-4, net.clone(), grads);
            })
        });
    }
    let device = Device::flex().autodiff();
    let mut net = LatentPolicyNetworkConfig::new(6, 3).init(&device);
    let mut optim = AdamConfig::new().with_beta_1(0.5).with_epsilon(1e-8).init();
    let (s, next) = batch(&device, 32);
    group.bench_function("flex_autodiff_burn_adam", |b| {
        b.iter(|| {
            let losses = net.losses(s.clone(), next.clone());
            let grads =
                GradientsParams::from_grads((losses.min + losses.expectation).backward(), &net);
            net = optim.step(2e-4, net.clone(), grads);
        })
    });
    group.finish();
}

fn remap_update(c: &mut Criterion) {
    let device = Device::flex().autodiff();
    let latent = LatentPolicyNetworkConfig::new(6, 3).init(&device).valid();
    let mut remap = ActionRemapNetworkConfig::new(6, 3, 3).init(&device);
    let mut optim = AdamConfig::new().init();
    let inner = device.clone().inner();
    let (s, next) = batch(&inner, 32);
    let actions = Tensor::<1, Int>::zeros([32], &inner);
    c.bench_function("ilpo_remap_update_batch32_flex", |b| {
        b.iter(|| {
            let labels = latent.closest_latent(s.clone(), next.clone(), LatentDistance::State);
            let loss = remap.loss(
                s.clone().autodiff(),
                labels.autodiff(),
                actions.clone().autodiff(),
            );
            let grads = GradientsParams::from_grads(loss.backward(), &remap);
            remap = optim.step(2e-3, remap.clone(), grads);
        })
    });
}

/// One step-1 gradient step of the image network, |Z| = 5, batch 32, for 32x32 and 64x64
/// pictures (NdArray's transposed convolutions are some 40 times slower, so Flex only).
fn image_step_one(c: &mut Criterion) {
    let mut group = c.benchmark_group("ilpo_image_step1_gradient_step_z5_batch32_flex");
    group.sample_size(10);
    let device = Device::flex().autodiff();
    for side in [32usize, 64] {
        let encoder = ConvEncoderConfig::ilpo(3, side, side);
        let mut net = LatentPolicyNetworkConfig::image(encoder, 5).init(&device);
        let mut optim = AdamConfig::new().with_beta_1(0.5).init();
        let s = Tensor::<2>::random(
            [32, 3 * side * side],
            burn::tensor::Distribution::Default,
            &device,
        );
        let next = s.clone() + 0.1;
        group.bench_function(format!("{side}x{side}"), |b| {
            b.iter(|| {
                let losses = net.losses(s.clone(), next.clone());
                let grads =
                    GradientsParams::from_grads((losses.min + losses.expectation).backward(), &net);
                net = optim.step(2e-4, net.clone(), grads);
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    step_one_epoch,
    step_one,
    remap_update,
    image_step_one
);
criterion_main!(benches);
