//! PVO speed: value-network gradient steps (batch 32) and batched inference (256 images), on
//! 25x25 maze pictures, on NdArray and Flex. Filters are the narrowed 16-32-32-32-32 the CPU
//! experiments use.

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use perceptual_goals_models::ValueNetworkConfig;

const FILTERS: [usize; 5] = [16, 32, 32, 32, 32];

fn images(device: &Device, n: usize) -> Tensor<4> {
    Tensor::random([n, 3, 25, 25], burn::tensor::Distribution::Default, device)
}

fn devices() -> [(&'static str, Device); 2] {
    [
        ("ndarray", perceptual_goals::device::ndarray()),
        ("flex", Device::flex()),
    ]
}

fn training_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("pvo_value_gradient_step_batch32");
    group.sample_size(10);
    for (name, device) in devices() {
        let device = device.autodiff();
        let mut net = ValueNetworkConfig::new(3, 25, 25)
            .with_filters(FILTERS)
            .try_init(&device)
            .unwrap();
        let mut optim = AdamConfig::new().init();
        let (x, y) = (images(&device, 32), Tensor::<1>::ones([32], &device));
        group.bench_function(name, |b| {
            b.iter(|| {
                let loss = (net.forward(x.clone()) - y.clone()).powf_scalar(2.0).mean();
                let grads = GradientsParams::from_grads(loss.backward(), &net);
                net = optim.step(2e-5, net.clone(), grads);
            })
        });
    }
    group.finish();
}

fn inference(c: &mut Criterion) {
    let mut group = c.benchmark_group("pvo_value_inference_batch256");
    group.sample_size(10).throughput(Throughput::Elements(256));
    for (name, device) in devices() {
        let net = ValueNetworkConfig::new(3, 25, 25)
            .with_filters(FILTERS)
            .try_init(&device)
            .unwrap();
        let x = images(&device, 256);
        group.bench_function(name, |b| b.iter(|| net.forward(x.clone()).into_data()));
    }
    group.finish();
}

criterion_group!(benches, training_step, inference);
criterion_main!(benches);
