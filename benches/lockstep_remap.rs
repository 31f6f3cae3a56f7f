//! Whole ILPO remapping runs (step 2) of S seeds on CartPole: one after the other with
//! `remap_actions` beside one lockstep run of the S seeds (`remap_actions_lockstep`), env
//! steps, labelling, updates and evaluations included, on Flex. What S seeds cost against one.

use burn::prelude::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::envs::{Env, ObservationSpace, make};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, latent_network, remap_actions, remap_actions_lockstep,
};
use perceptual_goals::train::learner::StepProgress;
use std::time::Duration;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The ILPO experiment's remapping settings cut to 300 env steps, 5-episode evaluations every
/// 100 steps.
fn config() -> IlpoConfig {
    IlpoConfig {
        remap_env_steps: 300,
        eval_every: 100,
        eval_episodes: 5,
        ..IlpoConfig::default()
    }
}

fn runs(c: &mut Criterion) {
    // The device `pgs` trains on by default.
    let device = Device::flex();
    let make_env = || make("cartpole").expect("a built-in environment");
    // An untrained latent policy network: the remapping costs the same for any weights.
    let latent = latent_network(ObservationSpace::Vector { dim: 4 }, 2, &config())
        .expect("a valid network")
        .init(&device);
    let mut group = c.benchmark_group("remap_cartpole_300_steps_seeds");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    for seeds in [1usize, 5, 10] {
        let seed_list: Vec<u64> = (0..seeds as u64).collect();
        group.bench_function(format!("plain_s{seeds}"), |b| {
            b.iter(|| {
                for &seed in &seed_list {
                    let mut env = make_env();
                    let progress = &mut StepProgress::silent();
                    remap_actions(
                        &latent,
                        env.as_mut(),
                        &make_env,
                        &config(),
                        seed,
                        &device,
                        progress,
                    )
                    .expect("the run trains");
                }
            })
        });
        group.bench_function(format!("lockstep_s{seeds}"), |b| {
            b.iter(|| {
                let mut envs: Vec<Box<dyn Env>> = seed_list.iter().map(|_| make_env()).collect();
                let latents = vec![&latent; seeds];
                let progress = &mut StepProgress::silent();
                remap_actions_lockstep(
                    &latents,
                    &mut envs,
                    &make_env,
                    &config(),
                    &seed_list,
                    &device,
                    progress,
                )
                .expect("the runs train")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, runs);
criterion_main!(benches);
