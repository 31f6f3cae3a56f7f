//! ILPO speed: step-1 gradient steps (latent policy network, Acrobot-sized states, batch 32) on
//! NdArray and Flex, the latency of one step-2 remapping update (label + gradient step), and
//! image step-1 gradient steps (A.4.2's network on platformer-sized pictures) on Flex.

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals_models::{
    ActionRemapNetworkConfig, ConvEncoderConfig, LatentPolicyNetworkConfig,
};

fn batch(device: &Device, rows: usize) -> (Tensor<2>, Tensor<2>) {
    let s = Tensor::<2>::random([rows, 6], burn::tensor::Distribution::Default, device);
    (s.clone(), s + 0.1)
}

fn step_one(c: &mut Criterion) {
    let mut group = c.benchmark_group("ilpo_step1_gradient_step_batch32");
    for (name, device) in [
        ("ndarray", perceptual_goals::device::ndarray()),
        ("flex", Device::flex()),
    ] {
        let device = device.autodiff();
        let mut net = LatentPolicyNetworkConfig::new(6, 3).init(&device);
        let mut optim = AdamConfig::new().with_beta_1(0.5).init();
        let (s, next) = batch(&device, 32);
        group.bench_function(name, |b| {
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
            let labels = latent.closest_latent(s.clone(), next.clone(), false);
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

criterion_group!(benches, step_one, remap_update, image_step_one);
criterion_main!(benches);
