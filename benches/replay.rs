//! Replay sampling straight into tensors: 32 and 256 transitions, vector states and 84x84x3 frames.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use perceptual_goals::envs::{Frame, Observation, ObservationSpace};
use perceptual_goals::rl::replay::{ReplayBuffer, Transition};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn filled(space: ObservationSpace, observation: &Observation, n: usize) -> ReplayBuffer {
    let mut buffer = ReplayBuffer::new(space, n).unwrap();
    for i in 0..n {
        buffer
            .push(Transition {
                observation,
                action: i % 2,
                reward: 1.0,
                next_observation: observation,
                terminated: i % 100 == 99,
                truncated: false,
            })
            .unwrap();
    }
    buffer
}

fn sampling(c: &mut Criterion) {
    let device = perceptual_goals::device::ndarray();
    let vector = Observation::Vector(vec![0.1; 4]);
    let frame = Observation::Image(Frame::new(84, 84, 3, vec![128; 84 * 84 * 3]).unwrap());
    let buffers = [
        ("vector4", filled(vector.space(), &vector, 10_000)),
        ("image84x84x3", filled(frame.space(), &frame, 2_000)),
    ];
    let mut group = c.benchmark_group("replay_sample");
    for (name, buffer) in &buffers {
        for batch in [32, 256] {
            let mut rng = StdRng::seed_from_u64(0);
            group.bench_with_input(BenchmarkId::new(*name, batch), &batch, |b, &batch| {
                b.iter(|| buffer.sample(batch, &mut rng, &device))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, sampling);
criterion_main!(benches);
