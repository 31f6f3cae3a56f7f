//! DQN gradient steps per second for the CartPole MLP (4-256-256-2, batch 64) on NdArray and Flex.

use burn::prelude::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, EnvReward, MaxTargetQ};
use perceptual_goals::envs::{Observation, make};
use perceptual_goals::rl::replay::Transition;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn trainer(device: &Device) -> DqnTrainer {
    let spec = make("cartpole").unwrap().spec();
    let mut trainer = DqnTrainer::new(DqnConfig::cartpole(), spec, 0, device).unwrap();
    for i in 0..1_000 {
        let s = Observation::Vector(vec![i as f32 * 1e-3, 0.0, 0.01, 0.0]);
        trainer
            .remember(Transition {
                observation: &s,
                action: i % 2,
                reward: 1.0,
                next_observation: &s,
                terminated: i % 50 == 49,
                truncated: false,
            })
            .unwrap();
    }
    trainer
}

fn gradient_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("dqn_gradient_step_mlp256_batch64");
    for (name, device) in [
        ("ndarray", perceptual_goals::device::ndarray()),
        ("flex", Device::flex()),
    ] {
        let mut trainer = trainer(&device);
        group.bench_function(name, |b| {
            b.iter(|| trainer.gradient_step(&mut EnvReward, &MaxTargetQ).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, gradient_steps);
criterion_main!(benches);
