//! Every network of the crate computes the same training step on NdArray (CPU) and on wgpu (a
//! GPU, or Mesa's lavapipe software Vulkan without one): from the same initial weights and the
//! same inputs, the forward outputs, the loss, every parameter's gradient, the parameters after
//! one step of the crate's `HostAdam` and the outputs after that step agree within the
//! tolerances below.
//!
//! Needs the `wgpu` feature and a Vulkan driver, so it only runs when asked:
//! `cargo test --release --features wgpu --test wgpu_parity -- --ignored --nocapture`
//! (`scripts/wgpu-check.sh` runs it on lavapipe). With `PGS_WGPU_ADAPTER` set, the wgpu adapter
//! must name itself with that text (`llvmpipe` for lavapipe), and with `PGS_WGPU_API` set it must
//! run on that graphics API (`vulkan`), or every test fails.
//!
//! The CPU side runs the crate's own convolutions (the `fastest` route of `models/src/conv/`),
//! wgpu burn's, so the image networks also check one against the other.
#![cfg(feature = "wgpu")]

use burn::module::{ModuleVisitor, Param};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use perceptual_goals::device::{DeviceChoice, ndarray};
use perceptual_goals::train::HostAdam;
use perceptual_goals_models::{
    ActionRemapNetworkConfig, BcPolicyConfig, BcoNetworksConfig, CentredMlpQNetworkConfig,
    ContextTranslatorConfig, ConvEncoderConfig, EmbeddingTowerConfig, EnsembleMlpQNetwork,
    GoalPairs, LatentPolicyNetworkConfig, MlpQNetworkConfig, NatureCnnConfig, TwinTowersConfig,
    ValueMlpConfig, ValueNetworkConfig, ValuePlannerConfig,
};
use std::sync::OnceLock;

/// Forward outputs and losses, as the largest difference over the largest magnitude of the
/// NdArray tensor. f32 sums of a few thousand terms in another order (a GPU's reduction trees,
/// im2col against direct convolutions) differ by some 1e-6 of the terms' size; 1e-4 leaves a
/// wide margin while catching any wrong element, which is off by the order of the values.
const FORWARD_TOLERANCE: f32 = 1e-4;

/// Gradients, per parameter tensor, relative as the forward outputs: the backward pass adds a
/// second round of such sums (over the batch and the output positions), so ten times the
/// forward tolerance.
const GRADIENT_TOLERANCE: f32 = 1e-3;

/// The smallest scale a gradient tensor is measured against, as a fraction of the network's
/// largest gradient element. Some gradients are 0 in exact arithmetic and only rounding in f32:
/// a bias before a batch norm (the twin towers' convolutions and first dense layer) or before a
/// mean-centred spatial softmax (the PVO planner's goal and agent readers) shifts nothing the
/// loss sees. Others cancel: the ILPO prior's gradient is `p(z) (L_z - E[L])`, differences of
/// losses of about 28 that differ in the fourth digit. Both devices then give rounding noise of
/// some 1e-7 to 1e-6 of the network's largest gradient, in any order of summation, and the noise
/// is as large as the tensor itself. Against this floor, such a tensor passes where a wrong
/// element (off by the order of the gradients) still fails; tensors with gradients above 1% of
/// the largest are measured against their own scale.
const GRADIENT_FLOOR: f32 = 1e-2;

/// The epsilon of `HostAdam::burn_defaults()`.
const ADAM_EPSILON: f32 = 1e-5;

/// Parameters after one Adam step, in units of the learning rate, beyond what the gradients'
/// differences explain. Adam's first step moves a weight by `lr * g / (|g| + eps)`, whose slope
/// in `g` is at most `lr / eps` (eps = 1e-5): a gradient that differs by `d` between the devices
/// may move its weight differently by up to `lr * d / eps`, which for the rounding noise of
/// gradients that are 0 in exact arithmetic (see [`GRADIENT_FLOOR`]) is a good part of a step.
/// What is left over that bound is the optimizer's own difference; a weight moved the wrong way
/// or not at all gives 1 or 2.
const STEP_TOLERANCE: f32 = 1e-2;

/// Outputs after the Adam step, relative as before it: the step's differences above pass
/// through the layers once more.
const AFTER_STEP_TOLERANCE: f32 = 1e-3;

/// The learning rate of the Adam step: large enough to change the outputs visibly.
const LEARNING_RATE: f64 = 1e-3;

/// `n` fixed values in (-1, 1), different for each `salt`: the same inputs on every device.
fn values(n: usize, salt: usize) -> Vec<f32> {
    (0..n)
        .map(|i| {
            let x = (i as f64 * 12.9898 + salt as f64 * 78.233).sin() * 43_758.545_3;
            x.fract() as f32
        })
        .collect()
}

/// A `shape` tensor of [`values`] on `device`.
fn input<const D: usize>(shape: [usize; D], salt: usize, device: &Device) -> Tensor<D> {
    let n = shape.iter().product();
    Tensor::from_data(TensorData::new(values(n, salt), shape), device)
}

/// Pictures in [0, 1).
fn pictures(shape: [usize; 4], salt: usize, device: &Device) -> Tensor<4> {
    input(shape, salt, device).abs()
}

/// Flat pictures in [0, 1), as the image networks of imitation take them.
fn flat_pictures(batch: usize, [c, h, w]: [usize; 3], salt: usize, device: &Device) -> Tensor<2> {
    pictures([batch, c, h, w], salt, device).flatten(1, 3)
}

fn actions(device: &Device) -> Tensor<1, Int> {
    Tensor::from_ints([0, 2, 1, 2], device)
}

fn host(tensor: Tensor<1>) -> Vec<f32> {
    tensor.try_to_vec_as::<f32>().unwrap()
}

/// Every float parameter's values (or, with `grads`, its gradient; empty where it has none), in
/// the module's order.
fn tensors<M: Module>(module: &M, grads: Option<&GradientsParams>) -> Vec<Vec<f32>> {
    parameters(module, grads)
        .into_iter()
        .map(|(_, v)| v)
        .collect()
}

/// [`tensors`] with each parameter's path in the module (`encoder.conv1.weight`).
fn parameters<M: Module>(module: &M, grads: Option<&GradientsParams>) -> Vec<(String, Vec<f32>)> {
    struct Collect<'a> {
        grads: Option<&'a GradientsParams>,
        path: Vec<String>,
        found: Vec<(String, Vec<f32>)>,
    }
    impl ModuleVisitor for Collect<'_> {
        fn enter_module(&mut self, name: &str, _container_type: &str) {
            self.path.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.path.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let tensor = match self.grads {
                Some(grads) => grads.get::<D>(param.id),
                None => Some(param.val()),
            };
            let values = tensor
                .map(|t| host(t.flatten(0, D - 1)))
                .unwrap_or_default();
            self.found.push((self.path.join("."), values));
        }
    }
    let mut collect = Collect {
        grads,
        path: Vec::new(),
        found: Vec::new(),
    };
    module.visit(&mut collect);
    collect.found
}

fn max_abs(a: &[f32]) -> f32 {
    a.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn max_difference(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "tensors of different sizes");
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The largest difference over the largest magnitude of `reference` (the NdArray tensor); 0
/// where both are 0.
fn relative(reference: &[f32], other: &[f32]) -> f32 {
    let difference = max_difference(reference, other);
    let scale = max_abs(reference).max(max_abs(other));
    if scale == 0.0 {
        0.0
    } else {
        difference / scale
    }
}

/// The largest gradient difference over all parameter tensors, each relative to the larger of
/// its own largest element and [`GRADIENT_FLOOR`] of the network's largest (NdArray's or
/// wgpu's), with the index of the tensor where it is.
fn gradient_difference(cpu: &[Vec<f32>], gpu: &[Vec<f32>]) -> (f32, usize) {
    assert_eq!(cpu.len(), gpu.len(), "parameter counts");
    let largest = cpu
        .iter()
        .chain(gpu)
        .map(|g| max_abs(g))
        .fold(0.0, f32::max);
    let floor = GRADIENT_FLOOR * largest;
    cpu.iter()
        .zip(gpu)
        .map(|(a, b)| {
            let scale = max_abs(a).max(max_abs(b)).max(floor);
            if scale == 0.0 {
                0.0
            } else {
                max_difference(a, b) / scale
            }
        })
        .enumerate()
        .fold(
            (0.0, 0),
            |worst, (i, d)| if d > worst.0 { (d, i) } else { worst },
        )
}

/// The largest difference of the parameters after the Adam step, in units of the learning rate,
/// less what the gradients' difference explains (see [`STEP_TOLERANCE`]); and the largest raw
/// difference, in the same units.
fn step_difference(
    cpu_stepped: &[Vec<f32>],
    gpu_stepped: &[Vec<f32>],
    cpu_grads: &[Vec<f32>],
    gpu_grads: &[Vec<f32>],
) -> (f32, f32) {
    let lr = LEARNING_RATE as f32;
    let (mut unexplained, mut raw) = (0.0f32, 0.0f32);
    for (i, (a, b)) in cpu_stepped.iter().zip(gpu_stepped).enumerate() {
        assert_eq!(a.len(), b.len(), "tensors of different sizes");
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            let moved = (x - y).abs() / lr;
            let explained = match (cpu_grads[i].get(j), gpu_grads[i].get(j)) {
                (Some(g), Some(h)) => (g - h).abs() / ADAM_EPSILON,
                _ => 0.0,
            };
            raw = raw.max(moved);
            unexplained = unexplained.max(moved - explained);
        }
    }
    (unexplained, raw)
}

/// One training step's values on one device.
struct Step {
    outputs: Vec<f32>,
    loss: Vec<f32>,
    loaded: Vec<Vec<f32>>,
    gradients: Vec<Vec<f32>>,
    stepped: Vec<Vec<f32>>,
    outputs_after: Vec<f32>,
}

/// `run`'s outputs and loss, the gradients and one `HostAdam` step of `build(device)`'s network
/// loaded with `initial`'s weights.
fn step<M: Module>(
    initial: &M,
    build: &impl Fn(&Device) -> M,
    run: &impl Fn(&M, &Device) -> (Tensor<1>, Tensor<1>),
    device: &Device,
) -> Step {
    let device = device.clone().autodiff();
    // A fresh network on the device, loaded with the initial weights (records keep the device).
    let net = build(&device).load_record(initial.clone().into_record());
    let loaded = tensors(&net, None);
    let (outputs, loss) = run(&net, &device);
    let (outputs, loss_values) = (host(outputs), host(loss.clone()));
    let grads = GradientsParams::from_grads(loss.backward(), &net);
    let gradients = tensors(&net, Some(&grads));
    // burn's Adam settings as the trainers take them.
    let mut optim = ModuleOptimizer::from(HostAdam::burn_defaults());
    let net = optim.step(LEARNING_RATE, net, grads);
    let stepped = tensors(&net, None);
    let outputs_after = host(run(&net, &device).0);
    Step {
        outputs,
        loss: loss_values,
        loaded,
        gradients,
        stepped,
        outputs_after,
    }
}

/// The wgpu device the crate's `--device wgpu` runs on (`Device::wgpu` on the default adapter,
/// the graphics API wgpu settles on), initialised once for all the tests of the process. Prints
/// the adapter wgpu picked; with `PGS_WGPU_ADAPTER` set its name must contain that text, and with
/// `PGS_WGPU_API` set (`vulkan`, `gl`, ...) it must run on that graphics API, so that Mesa's
/// llvmpipe on OpenGL does not pass for lavapipe on Vulkan: both name themselves `llvmpipe`.
fn wgpu() -> Device {
    static DEVICE: OnceLock<Device> = OnceLock::new();
    DEVICE
        .get_or_init(|| {
            let (device, setup) = Device::wgpu_options()
                .init_with_setup()
                .expect("no wgpu device");
            assert!(
                device == DeviceChoice::Wgpu.device().unwrap(),
                "the device initialised is not the crate's wgpu device"
            );
            let info = setup.adapter.get_info();
            let api = format!("{:?}", info.backend);
            println!(
                "wgpu adapter: {} ({api}, {:?}; driver {} {})",
                info.name, info.device_type, info.driver, info.driver_info
            );
            if let Ok(expected) = std::env::var("PGS_WGPU_ADAPTER") {
                assert!(
                    info.name.to_lowercase().contains(&expected.to_lowercase()),
                    "the wgpu adapter is {:?}, not {expected:?}",
                    info.name
                );
            }
            if let Ok(expected) = std::env::var("PGS_WGPU_API") {
                assert!(
                    api.eq_ignore_ascii_case(&expected),
                    "wgpu runs on {api}, not {expected}"
                );
            }
            device
        })
        .clone()
}

/// Asserts that `build`'s network, initialised on NdArray from `seed`, computes the same
/// outputs, loss, gradients, Adam step and outputs after it on NdArray and wgpu; prints the
/// largest differences. `run` gives the flattened outputs and the loss.
fn compare<M: Module>(
    name: &str,
    seed: u64,
    build: impl Fn(&Device) -> M,
    run: impl Fn(&M, &Device) -> (Tensor<1>, Tensor<1>),
) {
    let cpu_device = ndarray();
    cpu_device.seed(seed);
    let initial = build(&cpu_device);
    let cpu = step(&initial, &build, &run, &cpu_device);
    let gpu = step(&initial, &build, &run, &wgpu());

    let worst = |a: &[Vec<f32>], b: &[Vec<f32>], measure: fn(&[f32], &[f32]) -> f32| {
        assert_eq!(a.len(), b.len(), "{name}: parameter counts");
        a.iter()
            .zip(b)
            .map(|(x, y)| measure(x, y))
            .fold(0.0, f32::max)
    };
    let loaded = worst(&cpu.loaded, &gpu.loaded, max_difference);
    let outputs = relative(&cpu.outputs, &gpu.outputs);
    let loss = relative(&cpu.loss, &gpu.loss);
    let (gradients, worst_gradient) = gradient_difference(&cpu.gradients, &gpu.gradients);
    let (steps, raw_steps) =
        step_difference(&cpu.stepped, &gpu.stepped, &cpu.gradients, &gpu.gradients);
    let lr = LEARNING_RATE as f32;
    let after = relative(&cpu.outputs_after, &gpu.outputs_after);
    let moved = worst(&cpu.loaded, &cpu.stepped, max_difference) / lr;
    let count: usize = cpu.loaded.iter().map(Vec::len).sum();
    println!(
        "{name}: {count} parameters, loss {:.6}; max relative difference: outputs {outputs:.2e}, \
         loss {loss:.2e}, gradients {gradients:.2e}, outputs after the Adam step {after:.2e}; \
         parameters after it {raw_steps:.2e} lr ({steps:.2e} lr beyond the gradients' share)",
        cpu.loss[0]
    );
    assert_eq!(loaded, 0.0, "{name}: the initial weights did not load");
    assert!(
        gradients.is_finite() && cpu.gradients.iter().any(|g| max_abs(g) > 0.0),
        "{name}: no gradient"
    );
    assert!(moved > 0.5, "{name}: the Adam step moved no weight");
    assert!(
        outputs < FORWARD_TOLERANCE,
        "{name}: outputs differ by {outputs:e}"
    );
    assert!(
        loss < FORWARD_TOLERANCE,
        "{name}: losses differ by {loss:e}"
    );
    assert!(
        gradients < GRADIENT_TOLERANCE,
        "{name}: gradients differ by {gradients:e}, at parameter {}",
        parameters(&initial, None)[worst_gradient].0
    );
    assert!(
        steps < STEP_TOLERANCE,
        "{name}: parameters after the Adam step differ by {steps:e} lr beyond the gradients' share"
    );
    assert!(
        after < AFTER_STEP_TOLERANCE,
        "{name}: outputs after the Adam step differ by {after:e}"
    );
}

/// Mean squared error of `outputs` against fixed targets, with the flat outputs.
fn regression<const D: usize>(outputs: Tensor<D>, salt: usize) -> (Tensor<1>, Tensor<1>) {
    let outputs = outputs.flatten::<1>(0, D - 1);
    let targets = input([outputs.dims()[0]], salt, &outputs.device());
    let loss = (outputs.clone() - targets).powf_scalar(2.0).mean();
    (outputs, loss)
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn nature_cnn() {
    // The smallest pictures the Nature CNN takes; 4 actions.
    let config = NatureCnnConfig::new(4).with_height(36).with_width(36);
    compare(
        "Nature CNN (36x36x3, batch 2)",
        1,
        |d| config.init(d),
        |net, d| regression(net.forward(pictures([2, 3, 36, 36], 1, d)), 2),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn conv_encoder() {
    let config = ConvEncoderConfig::ilpo(3, 16, 16);
    compare(
        "conv encoder (ILPO's, 16x16x3, batch 2)",
        2,
        |d| config.init(d),
        |net, d| regression(net.forward(flat_pictures(2, [3, 16, 16], 3, d)), 4),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn twin_towers() {
    let config = TwinTowersConfig::new(EmbeddingTowerConfig::new(3, 24, 24));
    compare(
        "CDPR twin towers (24x24x3, hinge loss on 2 pairs of pairs)",
        3,
        |d| config.try_init(d).unwrap(),
        |towers, d| {
            let pairs = GoalPairs {
                states_i: pictures([2, 3, 24, 24], 5, d),
                goals_i: pictures([2, 3, 24, 24], 6, d),
                states_j: pictures([2, 3, 24, 24], 7, d),
                goals_j: pictures([2, 3, 24, 24], 8, d),
            };
            let rewards = towers.reward(pairs.states_i.clone(), pairs.goals_i.clone());
            (rewards, towers.hinge_loss(pairs))
        },
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn pvo_value_network() {
    // Appendix A.3's widths on 13x13 mazes.
    let config = ValueNetworkConfig::new(3, 13, 13);
    compare(
        "PVO value network (A.3 full width, 13x13x3, batch 2)",
        4,
        |d| config.try_init(d).unwrap(),
        |net, d| regression(net.forward(pictures([2, 3, 13, 13], 9, d)), 10),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn pvo_value_mlp() {
    let config = ValueMlpConfig::new(6);
    compare(
        "PVO value MLP (6 inputs, 64-64, batch 4)",
        5,
        |d| config.try_init(d).unwrap(),
        |net, d| regression(net.forward(input([4, 6], 11, d)), 12),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn ilpo_image_latent_policy() {
    let config = LatentPolicyNetworkConfig::image(ConvEncoderConfig::ilpo(3, 16, 16), 3);
    compare(
        "ILPO image latent policy (conv encoder and transposed-convolution generator, 16x16x3, |Z| = 3, batch 2)",
        6,
        |d| config.init(d),
        |net, d| {
            let states = flat_pictures(2, [3, 16, 16], 13, d);
            let next = states.clone() + input([2, 3 * 16 * 16], 14, d) * 0.1;
            let prediction = net.forward(states.clone());
            let outputs = Tensor::cat(
                vec![
                    prediction.deltas.flatten::<1>(0, 2),
                    prediction.prior_logits.flatten::<1>(0, 1),
                ],
                0,
            );
            let losses = net.losses(states, next);
            (outputs, losses.min + losses.expectation)
        },
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn ilpo_vector_latent_policy() {
    let config = LatentPolicyNetworkConfig::new(6, 3);
    compare(
        "ILPO vector latent policy (6 inputs, |Z| = 3, batch 4)",
        7,
        |d| config.init(d),
        |net, d| {
            let states = input([4, 6], 15, d);
            let next = states.clone() + input([4, 6], 16, d) * 0.1;
            let prediction = net.forward(states.clone());
            let outputs = Tensor::cat(
                vec![
                    prediction.deltas.flatten::<1>(0, 2),
                    prediction.prior_logits.flatten::<1>(0, 1),
                ],
                0,
            );
            let losses = net.losses(states, next);
            (outputs, losses.min + losses.expectation)
        },
    );
}

/// The vector latent policy's training step takes its gradients from a hand-written backward
/// pass (`LatentPolicyNetwork::losses_and_gradients`), not autodiff (the network lives on an
/// autodiff device, as in the trainer, whose optimizer steps it): the same losses, gradients and
/// `HostAdam` step on both devices.
#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn ilpo_vector_hand_written_gradients() {
    let name = "ILPO vector latent policy, hand-written backward pass (6 inputs, |Z| = 3, batch 4)";
    let config = LatentPolicyNetworkConfig::new(6, 3);
    let cpu_device = ndarray();
    cpu_device.seed(7);
    let initial = config.init(&cpu_device);
    let run = |device: &Device| {
        let device = &device.clone().autodiff();
        let net = config
            .init(device)
            .load_record(initial.clone().into_record());
        let states = input([4, 6], 15, device);
        let next = states.clone() + input([4, 6], 16, device) * 0.1;
        let (losses, grads) = net
            .losses_and_gradients(states.clone(), next.clone())
            .unwrap();
        let loss = host(Tensor::cat(vec![losses.min, losses.expectation], 0));
        let gradients = tensors(&net, Some(&grads));
        let mut optim = ModuleOptimizer::from(HostAdam::burn_defaults());
        let net = optim.step(LEARNING_RATE, net, grads);
        let (losses, _) = net.losses_and_gradients(states, next).unwrap();
        let loss_after = host(Tensor::cat(vec![losses.min, losses.expectation], 0));
        (loss, gradients, tensors(&net, None), loss_after)
    };
    let (cpu_loss, cpu_grads, cpu_stepped, cpu_after) = run(&cpu_device);
    let (gpu_loss, gpu_grads, gpu_stepped, gpu_after) = run(&wgpu());
    let loss = relative(&cpu_loss, &gpu_loss);
    let (gradients, _) = gradient_difference(&cpu_grads, &gpu_grads);
    let (steps, raw_steps) = step_difference(&cpu_stepped, &gpu_stepped, &cpu_grads, &gpu_grads);
    let after = relative(&cpu_after, &gpu_after);
    println!(
        "{name}: max relative difference: losses {loss:.2e}, gradients {gradients:.2e}, losses \
         after the Adam step {after:.2e}; parameters after it {raw_steps:.2e} lr ({steps:.2e} lr \
         beyond the gradients' share)"
    );
    assert!(
        cpu_grads.iter().all(|g| max_abs(g) > 0.0),
        "{name}: a parameter without gradient"
    );
    assert!(
        loss < FORWARD_TOLERANCE,
        "{name}: losses differ by {loss:e}"
    );
    assert!(
        gradients < GRADIENT_TOLERANCE,
        "{name}: gradients differ by {gradients:e}"
    );
    assert!(
        steps < STEP_TOLERANCE,
        "{name}: parameters after the Adam step differ by {steps:e} lr beyond the gradients' share"
    );
    assert!(
        after < AFTER_STEP_TOLERANCE,
        "{name}: losses after the Adam step differ by {after:e}"
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn centred_q_network() {
    let config = CentredMlpQNetworkConfig::new(3, 12).with_hidden(vec![32]);
    compare(
        "centred MLP Q-network (batch norm, 12 inputs, 32, 3 actions, batch 4)",
        14,
        |d| config.init(d),
        |net, d| regression(net.forward(input([4, 12], 26, d)), 27),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn ensemble_q_network() {
    let config = MlpQNetworkConfig::new(4, 3).with_hidden(vec![32, 32]);
    compare(
        "ensemble of 3 MLP Q-networks (4 inputs, 32-32, 3 actions, batch 4)",
        15,
        |d| EnsembleMlpQNetwork::stack(&[config.init(d), config.init(d), config.init(d)]),
        |net, d| regression(net.forward(input([3, 4, 4], 28, d)), 29),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn pvo_value_planner() {
    // Seven backups: fewer than the first convergence check, so both devices run as many.
    let config = ValueNetworkConfig::new(3, 7, 7)
        .with_planner(Some(ValuePlannerConfig::new().with_max_iterations(Some(7))));
    compare(
        "PVO value planner (7x7x3, 7 backups, batch 2)",
        16,
        |d| config.try_init(d).unwrap(),
        |net, d| regression(net.forward(pictures([2, 3, 7, 7], 30, d)), 31),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn ifo_context_translator() {
    let config = ContextTranslatorConfig::new(3, 16, 16);
    compare(
        "IFO context translator (16x16x3, decoded translations, batch 2)",
        17,
        |d| config.try_init(d).unwrap(),
        |net, d| {
            let (sources, contexts, targets) = (
                pictures([2, 3, 16, 16], 32, d),
                pictures([2, 3, 16, 16], 33, d),
                pictures([2, 3, 16, 16], 34, d),
            );
            let decoded = net.decode(net.translate(sources.clone(), contexts.clone()));
            let loss = net.losses(sources, contexts, targets).total();
            (decoded.flatten::<1>(0, 3), loss)
        },
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn q_network() {
    let config = MlpQNetworkConfig::new(4, 3).with_hidden(vec![32, 32]);
    compare(
        "MLP Q-network (4 inputs, 32-32, 3 actions, batch 4)",
        8,
        |d| config.init(d),
        |net, d| regression(net.forward(input([4, 4], 17, d)), 18),
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn bc_policy() {
    let config = BcPolicyConfig::new(6, 3);
    compare(
        "BC policy (6 inputs, 3 actions, cross-entropy, batch 4)",
        9,
        |d| config.init(d),
        |net, d| {
            let logits = net.forward(input([4, 6], 19, d));
            let loss = net.loss(logits.clone(), actions(d));
            (logits.flatten::<1>(0, 1), loss)
        },
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn bco_networks() {
    let config = BcoNetworksConfig::new(6, 3);
    compare(
        "BCO inverse dynamics (6 inputs, 3 actions, batch 4)",
        10,
        |d| config.init_inverse(d),
        |net, d| {
            let (states, next) = (input([4, 6], 20, d), input([4, 6], 21, d));
            let logits = net.forward(states.clone(), next.clone());
            (
                logits.flatten::<1>(0, 1),
                net.loss(states, next, actions(d)),
            )
        },
    );
    compare(
        "BCO policy (6 inputs, 3 actions, batch 4)",
        11,
        |d| config.init_policy(d),
        |net, d| {
            let states = input([4, 6], 22, d);
            let logits = net.forward(states.clone());
            (logits.flatten::<1>(0, 1), net.loss(states, actions(d)))
        },
    );
    let image = BcoNetworksConfig::image(3, 16, 16, 3);
    compare(
        "BCO inverse dynamics on pictures (16x16x3, batch 4)",
        12,
        |d| image.init_inverse(d),
        |net, d| {
            let states = flat_pictures(4, [3, 16, 16], 23, d);
            let next = flat_pictures(4, [3, 16, 16], 24, d);
            let logits = net.forward(states.clone(), next.clone());
            (
                logits.flatten::<1>(0, 1),
                net.loss(states, next, actions(d)),
            )
        },
    );
}

#[test]
#[ignore = "needs a Vulkan driver (a GPU's, or Mesa's lavapipe): run with --ignored"]
fn action_remap() {
    let config = ActionRemapNetworkConfig::new(6, 3, 3);
    compare(
        "ILPO action remap (6 inputs, |Z| = 3, 3 actions, batch 4)",
        13,
        |d| config.init(d),
        |net, d| {
            let states = input([4, 6], 25, d);
            let latents = Tensor::<1, Int>::from_ints([2, 0, 1, 1], d);
            let logits = net.forward(states.clone(), latents.clone());
            (
                logits.flatten::<1>(0, 1),
                net.loss(states, latents, actions(d)),
            )
        },
    );
    let image = ActionRemapNetworkConfig::image(ConvEncoderConfig::ilpo(3, 16, 16), 3, 3);
    compare(
        "ILPO action remap on pictures (16x16x3, |Z| = 3, 3 actions, batch 4)",
        18,
        |d| image.init(d),
        |net, d| {
            let states = flat_pictures(4, [3, 16, 16], 35, d);
            let latents = Tensor::<1, Int>::from_ints([2, 0, 1, 1], d);
            let logits = net.forward(states.clone(), latents.clone());
            (
                logits.flatten::<1>(0, 1),
                net.loss(states, latents, actions(d)),
            )
        },
    );
}
