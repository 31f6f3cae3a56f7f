//! Environment steps per second (CartPole-v1, Acrobot-v1, 10x10 mazes with their images, the
//! easy and hard platformers with their 64-pixel views), cycling through the actions, resets
//! (level generation) included.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use perceptual_goals::envs::make;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn env_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("env_steps");
    const STEPS: u64 = 1_000;
    group.throughput(Throughput::Elements(STEPS));
    for name in [
        "cartpole",
        "acrobot",
        "maze",
        "maze-obstacles",
        "platformer-easy",
        "platformer-hard",
    ] {
        let mut env = make(name).unwrap();
        let actions = env.spec().num_actions();
        let mut episode = 0;
        env.reset(episode);
        group.bench_function(name, |b| {
            b.iter(|| {
                for i in 0..STEPS as usize {
                    if env.step(i % actions).done() {
                        episode += 1;
                        env.reset(episode);
                    }
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, env_steps);
criterion_main!(benches);
