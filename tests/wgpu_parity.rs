//! The same Q-network forward and backward on NdArray (CPU) and wgpu (GPU, or Mesa's lavapipe
//! software Vulkan without one) agree within tolerance.
//!
//! Needs the `wgpu` feature and a Vulkan driver, so it only runs when asked:
//! `cargo test --release --features wgpu --test wgpu_parity -- --ignored`.
#![cfg(feature = "wgpu")]

use burn::optim::{GradientsParams, SgdConfig};
use burn::prelude::*;
use perceptual_goals::device::{DeviceChoice, ndarray};
use perceptual_goals_models::{MlpQNetwork, MlpQNetworkConfig};

/// Q-values before and after one SGD step on `sum(Q)`, on `device`, from `initial` weights.
fn forward_backward(
    config: &MlpQNetworkConfig,
    initial: &MlpQNetwork,
    device: &Device,
) -> (Vec<f32>, Vec<f32>) {
    let device = device.clone().autodiff();
    // A fresh network on the device, loaded with the initial weights (records keep the device).
    let net = config
        .init(&device)
        .load_record(initial.clone().into_record());
    let x = Tensor::<2>::from_floats([[0.1, -0.2, 0.3, 0.05], [1.0, 0.5, -0.5, 2.0]], &device);
    let q = net.forward(x.clone());
    let before = q.clone().try_to_vec_as::<f32>().unwrap();
    let grads = GradientsParams::from_grads(q.sum().backward(), &net);
    let net = SgdConfig::new().init().step(0.1, net, grads);
    let after = net.forward(x).try_to_vec_as::<f32>().unwrap();
    (before, after)
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn q_network_agrees_on_ndarray_and_wgpu() {
    let cpu = ndarray();
    cpu.seed(3);
    let config = MlpQNetworkConfig::new(4, 3).with_hidden(vec![32, 32]);
    let initial = config.init(&cpu);
    let wgpu = DeviceChoice::Wgpu.device().unwrap();
    let (cpu_before, cpu_after) = forward_backward(&config, &initial, &cpu);
    let (gpu_before, gpu_after) = forward_backward(&config, &initial, &wgpu);
    let max_diff = |a: &[f32], b: &[f32]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    };
    assert!(
        max_diff(&cpu_before, &gpu_before) < 1e-4,
        "forward: {cpu_before:?} vs {gpu_before:?}"
    );
    assert!(
        max_diff(&cpu_after, &gpu_after) < 1e-4,
        "after a step: {cpu_after:?} vs {gpu_after:?}"
    );
    assert!(
        max_diff(&cpu_before, &cpu_after) > 1e-3,
        "the SGD step changed the outputs"
    );
}
