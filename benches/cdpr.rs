//! CDPR speed: batched reward inference (256 agent states of 45x45 rooms pictures against one
//! encoded goal) with appendix A.2's towers on NdArray and Flex; the hinge-loss gradient step of
//! training (batch 32); IFO's translator step (batch 32); and a speech goal's spectrogram.

use burn::optim::momentum::MomentumConfig;
use burn::optim::{AdamConfig, GradientsParams, SgdConfig};
use burn::prelude::*;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use perceptual_goals::envs::goals::SpeechCommands;
use perceptual_goals::envs::rooms::RoomColour;
use perceptual_goals_models::{
    ContextTranslatorConfig, EmbeddingTowerConfig, GoalPairs, TwinTowersConfig,
};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The experiments' picture side: 15 cells of 3 pixels.
const SIDE: usize = 45;

fn pictures(device: &Device, n: usize) -> Tensor<4> {
    Tensor::random(
        [n, 3, SIDE, SIDE],
        burn::tensor::Distribution::Default,
        device,
    )
}

fn devices() -> [(&'static str, Device); 2] {
    [
        ("ndarray", perceptual_goals::device::ndarray()),
        ("flex", Device::flex()),
    ]
}

fn towers() -> TwinTowersConfig {
    TwinTowersConfig::new(EmbeddingTowerConfig::new(3, SIDE, SIDE))
}

fn reward_inference(c: &mut Criterion) {
    let mut group = c.benchmark_group("cdpr_reward_inference_batch256");
    group.sample_size(10).throughput(Throughput::Elements(256));
    for (name, device) in devices() {
        let towers = towers().try_init(&device).unwrap();
        let goal = towers.embed_goals(pictures(&device, 1));
        let states = pictures(&device, 256);
        group.bench_function(name, |b| {
            b.iter(|| {
                towers
                    .rewards_for_goal(states.clone(), goal.clone())
                    .into_data()
            })
        });
    }
    group.finish();
}

fn training_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("cdpr_hinge_gradient_step_batch32");
    group.sample_size(10);
    for (name, device) in devices() {
        let device = device.autodiff();
        let mut towers = towers().try_init(&device).unwrap();
        let mut optim = SgdConfig::new()
            .with_momentum(Some(MomentumConfig::new().with_momentum(0.9)))
            .init();
        let pairs = GoalPairs {
            states_i: pictures(&device, 32),
            goals_i: pictures(&device, 32),
            states_j: pictures(&device, 32),
            goals_j: pictures(&device, 32),
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let loss = towers.hinge_loss(pairs.clone());
                let grads = GradientsParams::from_grads(loss.backward(), &towers);
                towers = optim.step(1e-3, towers.clone(), grads);
            })
        });
    }
    group.finish();
}

/// IFO's baseline translator (the other training of the CDPR experiment): its three losses'
/// gradient step on a batch of 32 (source, context, target) pictures.
fn ifo_training_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("ifo_translation_gradient_step_batch32");
    group.sample_size(10);
    for (name, device) in devices() {
        let device = device.autodiff();
        let mut translator = ContextTranslatorConfig::new(3, SIDE, SIDE)
            .try_init(&device)
            .unwrap();
        let mut optim = AdamConfig::new().init();
        let [sources, contexts, targets] = [0; 3].map(|_| pictures(&device, 32));
        group.bench_function(name, |b| {
            b.iter(|| {
                let loss = translator
                    .losses(sources.clone(), contexts.clone(), targets.clone())
                    .total();
                let grads = GradientsParams::from_grads(loss.backward(), &translator);
                translator = optim.step(1e-3, translator.clone(), grads);
            })
        });
    }
    group.finish();
}

fn goal_pictures(c: &mut Criterion) {
    let mut group = c.benchmark_group("cdpr_goal_picture");
    group.sample_size(20);
    let speech = SpeechCommands::embedded();
    let mut seed = 0;
    group.bench_function("speech_spectrogram", |b| {
        b.iter(|| {
            seed += 1;
            speech.spectrogram(RoomColour::Blue, seed, SIDE)
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    reward_inference,
    training_step,
    ifo_training_step,
    goal_pictures
);
criterion_main!(benches);
