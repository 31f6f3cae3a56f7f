//! Whole DQN runs of S seeds on CartPole: one after the other with today's trainer beside one
//! lockstep run of the S seeds ([`LockstepDqn`]), environment steps, action selection,
//! updates and evaluations included, on Flex. What S seeds of a run cost against one.

use burn::prelude::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use perceptual_goals::dqn::{
    DqnConfig, DqnTrainer, EnvReward, LockstepDqn, MaxTargetQ, NetworkConfig, RewardSource,
};
use perceptual_goals::envs::{Env, make};
use std::time::Duration;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// CartPole's settings (4-256-256-2) cut to 3,000 env steps: 1,000 of warm-up, then 128
/// gradient steps every 256 env steps (896 in all), one 5-episode evaluation at the end.
fn config() -> DqnConfig {
    DqnConfig {
        total_env_steps: 3_000,
        network: NetworkConfig::Mlp {
            hidden: vec![256, 256],
        },
        eval_every: 3_000,
        eval_episodes: 5,
        stop_at_return: None,
        ..DqnConfig::cartpole()
    }
}

fn runs(c: &mut Criterion) {
    // The device `pgs` trains on by default.
    let device = Device::flex();
    let make_env = || make("cartpole").expect("a built-in environment");
    let spec = make_env().spec();
    let mut group = c.benchmark_group("dqn_cartpole_3000_steps_seeds");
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
                    DqnTrainer::new(config(), spec.clone(), seed, &device)
                        .expect("valid settings")
                        .run(
                            env.as_mut(),
                            &make_env,
                            &mut EnvReward,
                            &MaxTargetQ,
                            &mut (),
                        )
                        .expect("the run trains");
                }
            })
        });
        group.bench_function(format!("lockstep_s{seeds}"), |b| {
            b.iter(|| {
                let mut envs: Vec<Box<dyn Env>> = seed_list.iter().map(|_| make_env()).collect();
                let mut rewards: Vec<Box<dyn RewardSource>> =
                    seed_list.iter().map(|_| Box::new(EnvReward) as _).collect();
                LockstepDqn::new(config(), spec.clone(), &seed_list, &device)
                    .expect("valid settings")
                    .run(&mut envs, &|_| make_env(), &mut rewards, &MaxTargetQ)
                    .expect("the runs train")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, runs);
criterion_main!(benches);
