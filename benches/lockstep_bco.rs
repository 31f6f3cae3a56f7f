//! Whole BCO runs of S seeds on CartPole: one after the other with `train_bco` beside one
//! lockstep run of the S seeds (`train_bco_lockstep`), interaction, labelling, updates and
//! evaluations included, on Flex. What S seeds of a run cost against one.

use burn::prelude::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::data::{Demonstrations, record_demonstrations};
use perceptual_goals::envs::{Env, make};
use perceptual_goals::imitation::bco::{BcoConfig, train_bco};
use perceptual_goals::imitation::bco_lockstep::train_bco_lockstep;
use perceptual_goals::rl::policy::RandomPolicy;
use perceptual_goals::train::learner::StepProgress;
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::time::Duration;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The ILPO experiment's BCO settings (batch 32, 50 env steps per iteration) cut to 4
/// iterations of 300 gradient steps for each network: 2,400 gradient steps per seed.
fn config() -> BcoConfig {
    BcoConfig {
        env_steps: 200,
        gradient_steps: 300,
        eval_episodes: 2,
        ..BcoConfig::default()
    }
}

/// 50,000 observation-only CartPole transitions, the ILPO experiment's demonstration count.
fn demonstrations() -> Demonstrations {
    let mut env = make("cartpole").expect("a built-in environment");
    let mut policy = RandomPolicy {
        num_actions: 2,
        rng: StdRng::seed_from_u64(0),
    };
    let mut demos = record_demonstrations(env.as_mut(), &mut policy, 1, 50_000, 0.0, 0)
        .expect("random demonstrations");
    for episode in &mut demos.episodes {
        episode.actions = None;
    }
    demos
}

fn runs(c: &mut Criterion) {
    // The device `pgs` trains on by default.
    let device = Device::flex();
    let make_env = || make("cartpole").expect("a built-in environment");
    let demos = demonstrations();
    let mut group = c.benchmark_group("bco_cartpole_2400_steps_seeds");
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
                    train_bco(
                        &demos,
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
                let progress = &mut StepProgress::silent();
                train_bco_lockstep(
                    &demos,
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
