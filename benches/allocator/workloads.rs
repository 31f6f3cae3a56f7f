//! The training steps the allocator benches time under each allocator: a convolutional step
//! that allocates and frees tens of megabytes a call (the Nature CNN, batch 32), the
//! platformer's image ILPO step 1 (batch 32, and at its full batch of 100 two trainings side by
//! side on two threads, as the experiment runs its levels, where most blocks are above glibc's
//! mmap threshold), and CartPole's Q-network update, whose many small tensors stress the
//! allocator's speed on small blocks rather than its page faults.

use burn::module::Module;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use burn::tensor::Distribution;
use criterion::Criterion;
use perceptual_goals::train::HostAdam;
use perceptual_goals_models::{
    ConvEncoderConfig, LatentPolicyNetworkConfig, MlpQNetworkConfig, NatureCnnConfig,
};
use std::time::Duration;

/// `loss`'s gradient step on `net`, timed as `name` in `group` under `allocator`.
fn train_step<M: Module>(
    c: &mut Criterion,
    allocator: &str,
    name: &str,
    mut net: M,
    loss: impl Fn(&M) -> Tensor<1>,
) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(6));
    let mut optim = ModuleOptimizer::from(HostAdam::burn_defaults());
    group.bench_function(allocator, |b| {
        b.iter(|| {
            let grads = GradientsParams::from_grads(loss(&net).backward(), &net);
            net = optim.step(1e-4, net.clone(), grads);
        })
    });
    group.finish();
}

/// Every workload, timed as `allocator`.
pub fn all(c: &mut Criterion, allocator: &str) {
    let device = Device::flex().autodiff();
    device.seed(0);
    let images = Tensor::<4>::random([32, 3, 84, 84], Distribution::Default, &device);
    let q_targets = Tensor::<2>::random([32, 6], Distribution::Default, &device);
    train_step(
        c,
        allocator,
        "allocator_nature_cnn_batch32",
        NatureCnnConfig::new(6).init(&device),
        |net| {
            (net.forward(images.clone()) - q_targets.clone())
                .powf_scalar(2.0)
                .mean()
        },
    );

    let states =
        Tensor::<4>::random([32, 3, 64, 64], Distribution::Default, &device).flatten::<2>(1, 3);
    let next = states.clone() + 0.1;
    train_step(
        c,
        allocator,
        "allocator_ilpo_image_step1_batch32",
        LatentPolicyNetworkConfig::image(ConvEncoderConfig::ilpo(3, 64, 64), 5).init(&device),
        |net| {
            let losses = net.losses(states.clone(), next.clone());
            losses.min + losses.expectation
        },
    );

    side_by_side_ilpo_batch100(c, allocator, &device);

    let observations = Tensor::<2>::random([64, 4], Distribution::Normal(0.0, 1.0), &device);
    let taken = Tensor::<2>::random([64, 1], Distribution::Uniform(0.0, 2.0), &device)
        .int()
        .clamp(0, 1);
    let td_targets = Tensor::<2>::random([64, 1], Distribution::Normal(1.0, 1.0), &device);
    train_step(
        c,
        allocator,
        "allocator_cartpole_q_update_batch64",
        MlpQNetworkConfig::new(4, 2)
            .with_hidden(vec![256, 256])
            .init(&device),
        |net| {
            let q = net.forward(observations.clone()).gather(1, taken.clone());
            (q - td_targets.clone()).powf_scalar(2.0).mean()
        },
    );
}

/// Two image ILPO step-1 trainings at batch 100, one on each of two threads: a step of each.
fn side_by_side_ilpo_batch100(c: &mut Criterion, allocator: &str, device: &Device) {
    let mut group = c.benchmark_group("allocator_ilpo_image_step1_batch100_two_threads");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    let training = || {
        let states =
            Tensor::<4>::random([100, 3, 64, 64], Distribution::Default, device).flatten::<2>(1, 3);
        let net =
            LatentPolicyNetworkConfig::image(ConvEncoderConfig::ilpo(3, 64, 64), 5).init(device);
        (
            net,
            states,
            ModuleOptimizer::from(HostAdam::burn_defaults()),
        )
    };
    let mut trainings = [training(), training()];
    group.bench_function(allocator, |b| {
        b.iter(|| {
            std::thread::scope(|scope| {
                for (net, states, optim) in trainings.iter_mut() {
                    scope.spawn(move || {
                        let losses = net.losses(states.clone(), states.clone() + 0.1);
                        let loss = losses.min + losses.expectation;
                        let grads = GradientsParams::from_grads(loss.backward(), &*net);
                        *net = optim.step(1e-4, net.clone(), grads);
                    });
                }
            });
        })
    });
    group.finish();
}
