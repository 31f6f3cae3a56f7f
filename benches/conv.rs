//! Convolution training steps on Flex: forward pass, backward pass and Adam step (the crate's
//! one-pass `HostAdam` with burn's settings, as DQN trains) of the image
//! networks, each with burn's own convolutions (`burn`, what `PGS_CONV=burn` picks), with the
//! default (`fastest`: the backend extension of `models/src/conv/conv_gemm.rs`) and with the
//! differentiable `select` and `matmul` route (`matmul`, `PGS_CONV=matmul`). The networks: the Nature CNN on 84x84x3
//! pictures, the platformer's image ILPO step-1 network (64x64, |Z| = 5), appendix A.3's value
//! network at full width on 25x25 mazes and appendix A.2's twin towers on 45x45 rooms pictures,
//! every one at batch 32. `benches/peers/torch_steps.py` times the same steps in PyTorch.

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use perceptual_goals::train::HostAdam;
use perceptual_goals_models::{
    ConvEncoderConfig, ConvImplementation, EmbeddingTowerConfig, GoalPairs,
    LatentPolicyNetworkConfig, NatureCnnConfig, TwinTowersConfig, ValueNetworkConfig,
    set_conv_implementation,
};
use std::time::Duration;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const BATCH: usize = 32;

/// Every implementation, each timed on every network.
const ALL: &[(&str, ConvImplementation)] = &[
    ("burn", ConvImplementation::Burn),
    ("fastest", ConvImplementation::Fastest),
    ("matmul", ConvImplementation::MatrixProducts),
];

fn device() -> Device {
    let device = Device::flex().autodiff();
    device.seed(0);
    device
}

fn pictures(shape: [usize; 4], device: &Device) -> Tensor<4> {
    Tensor::random(shape, Distribution::Default, device)
}

fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    group
}

/// Times `loss`'s gradient step on `build()`'s network with each of `implementations`.
fn train_steps<M: Module>(
    group: &mut BenchmarkGroup<WallTime>,
    implementations: &[(&str, ConvImplementation)],
    build: impl Fn() -> M,
    loss: impl Fn(&M) -> Tensor<1>,
) {
    for &(name, implementation) in implementations {
        set_conv_implementation(implementation);
        let mut net = build();
        // burn's Adam settings in one pass over host memory, as the DQN trainer takes them.
        let mut optim = ModuleOptimizer::from(HostAdam::burn_defaults());
        group.bench_function(name, |b| {
            b.iter(|| {
                let grads = GradientsParams::from_grads(loss(&net).backward(), &net);
                net = optim.step(1e-4, net.clone(), grads);
            })
        });
    }
}

/// The Nature CNN's Q-values regressed on fixed targets (6 actions).
fn nature_cnn(c: &mut Criterion) {
    let mut group = group(c, "conv_train_step_nature_cnn_84x84x3_batch32");
    let device = device();
    let images = pictures([BATCH, 3, 84, 84], &device);
    let targets = Tensor::<2>::random([BATCH, 6], Distribution::Default, &device);
    train_steps(
        &mut group,
        ALL,
        || NatureCnnConfig::new(6).init(&device),
        |net| {
            (net.forward(images.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean()
        },
    );
    group.finish();
}

/// ILPO step 1 on the platformer's 64x64 pictures: both losses of eq. 42.
fn ilpo_image_step_one(c: &mut Criterion) {
    let mut group = group(c, "conv_train_step_ilpo_image_64x64_z5_batch32");
    let device = device();
    let states = pictures([BATCH, 3, 64, 64], &device).flatten::<2>(1, 3);
    let next = states.clone() + 0.1;
    train_steps(
        &mut group,
        ALL,
        || LatentPolicyNetworkConfig::image(ConvEncoderConfig::ilpo(3, 64, 64), 5).init(&device),
        |net| {
            let losses = net.losses(states.clone(), next.clone());
            losses.min + losses.expectation
        },
    );
    group.finish();
}

/// Appendix A.3's value network at full width (filters 64-128-256-256-256) on 25x25 mazes.
fn value_network(c: &mut Criterion) {
    let mut group = group(c, "conv_train_step_a3_value_full_width_25x25_batch32");
    let device = device();
    let images = pictures([BATCH, 3, 25, 25], &device);
    let targets = Tensor::<1>::ones([BATCH], &device);
    train_steps(
        &mut group,
        ALL,
        || {
            ValueNetworkConfig::new(3, 25, 25)
                .try_init(&device)
                .unwrap()
        },
        |net| {
            (net.forward(images.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean()
        },
    );
    group.finish();
}

/// Appendix A.2's twin towers on 45x45 pictures: the hinge loss of eq. 29 on 32 pairs of pairs.
fn twin_towers(c: &mut Criterion) {
    let mut group = group(c, "conv_train_step_a2_towers_45x45_batch32");
    let device = device();
    let pairs = GoalPairs {
        states_i: pictures([BATCH, 3, 45, 45], &device),
        goals_i: pictures([BATCH, 3, 45, 45], &device),
        states_j: pictures([BATCH, 3, 45, 45], &device),
        goals_j: pictures([BATCH, 3, 45, 45], &device),
    };
    train_steps(
        &mut group,
        ALL,
        || {
            TwinTowersConfig::new(EmbeddingTowerConfig::new(3, 45, 45))
                .try_init(&device)
                .unwrap()
        },
        |towers| towers.hinge_loss(pairs.clone()),
    );
    group.finish();
}

criterion_group!(
    benches,
    nature_cnn,
    ilpo_image_step_one,
    value_network,
    twin_towers
);
criterion_main!(benches);
