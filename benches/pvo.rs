//! PVO speed: value-network gradient steps (batch 32) and batched inference (256 pictures), on
//! unseen 25x25 obstacle-maze pictures, on NdArray and Flex, for appendix A.3's network with
//! the narrowed filters 16-32-32-32-32 the CPU experiments use and for the value-iteration
//! planner (untrained, so its backups run until the values settle on each picture).

use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{Maze, MazeFamily, MazeSplit};
use perceptual_goals::experiments::pvo::maze_setting::{CANVAS_CELLS, maze_config};
use perceptual_goals::rl::observations::stack;
use perceptual_goals_models::{ObservationBatch, ValueNetworkConfig, ValuePlannerConfig};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const FILTERS: [usize; 5] = [16, 32, 32, 32, 32];

/// The start pictures of the first `n` unseen 25x25 obstacle mazes.
fn maze_pictures(device: &Device, n: usize) -> Tensor<4> {
    let config = maze_config(CANVAS_CELLS, MazeFamily::Obstacles, MazeSplit::Validation);
    let mut maze = Maze::new(config).unwrap();
    let pictures: Vec<_> = (0..n as u64).map(|level| maze.reset(level)).collect();
    match stack(&pictures, maze.spec().observation, device) {
        Some(ObservationBatch::Image(images)) => images,
        _ => unreachable!("maze observations are pictures"),
    }
}

fn networks() -> [(&'static str, ValueNetworkConfig); 2] {
    let a3 = ValueNetworkConfig::new(3, CANVAS_CELLS, CANVAS_CELLS);
    [
        ("a3_narrow", a3.clone().with_filters(FILTERS)),
        ("planner", a3.with_planner(Some(ValuePlannerConfig::new()))),
    ]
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
    for (network, config) in networks() {
        for (name, device) in devices() {
            let device = device.autodiff();
            let mut net = config.try_init(&device).unwrap();
            let mut optim = AdamConfig::new().init();
            let (x, y) = (maze_pictures(&device, 32), Tensor::<1>::ones([32], &device));
            group.bench_function(format!("{network}/{name}"), |b| {
                b.iter(|| {
                    let loss = (net.forward(x.clone()) - y.clone()).powf_scalar(2.0).mean();
                    let grads = GradientsParams::from_grads(loss.backward(), &net);
                    net = optim.step(2e-5, net.clone(), grads);
                })
            });
        }
    }
    group.finish();
}

fn inference(c: &mut Criterion) {
    let mut group = c.benchmark_group("pvo_value_inference_batch256");
    group.sample_size(10).throughput(Throughput::Elements(256));
    for (network, config) in networks() {
        for (name, device) in devices() {
            let net = config.try_init(&device).unwrap();
            let x = maze_pictures(&device, 256);
            group.bench_function(format!("{network}/{name}"), |b| {
                b.iter(|| net.forward(x.clone()).into_data())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, training_step, inference);
criterion_main!(benches);
