//! Perceptual values from observation (PVO, chapter 6) on grid mazes: learn a value network
//! from A* demonstrations (pictures only, no actions or rewards) on small training mazes, then
//! check on unseen mazes, of a training size and larger, that the values order the cells by
//! their distance to the goal (`value_spearman`, 1 is perfect).
//!
//! The network is the value-iteration planner (`PvoConfig::planner`): a free path of `d` moves
//! is worth `gamma^d` on any maze drawn on its canvas. The values it learns are what PVO plugs
//! into DQN (`PvoValueTarget`, `PvoShaping`). Runs in about 20 s on two cores:
//!
//! ```text
//! cargo run --release --example pvo_maze
//! ```

use burn::prelude::Device;
use perceptual_goals::data::{Demonstrations, record_maze_episode};
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{Cell, ExpertOptions, Maze, MazeConfig, MazeFamily, MazeSplit};
use perceptual_goals::models::ValuePlannerConfig;
use perceptual_goals::pvo::{PvoConfig, mean_spearman, train_value_network, value_map};
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> perceptual_goals::Result<()> {
    let device = Device::flex();
    // Obstacle mazes drawn one pixel per cell, as the planner reads them, each at a random
    // place on a 12x12-cell canvas, so that one network takes every size.
    let mazes = |size, split| MazeConfig {
        size,
        family: MazeFamily::Obstacles,
        split,
        cell_pixels: 1,
        canvas_cells: Some(12),
        place_randomly: true,
        ..MazeConfig::default()
    };
    // 250 A* demonstrations on training mazes of 4x4 to 8x8 in turn.
    let mut training = (4..=8)
        .map(|size| Maze::new(mazes(size, MazeSplit::Train)))
        .collect::<Result<Vec<_>, _>>()?;
    let episodes = (0..250)
        .map(|i| record_maze_episode(&mut training[i % 5], i as u64, ExpertOptions::OPTIMAL))
        .collect::<perceptual_goals::Result<Vec<_>>>()?;
    let demos = Demonstrations::new(episodes, Some("maze".into()), &|i| {
        format!("episode {i}").into()
    })?;
    println!("{} A* transitions on 4x4 to 8x8 mazes", demos.transitions());

    let config = PvoConfig {
        planner: Some(ValuePlannerConfig::new()),
        learning_rate: 1e-2,
        steps: 2_000,
        ..PvoConfig::default()
    };
    let plan = TrainingPlan {
        dir: std::env::temp_dir().join(format!("pvo-maze-{}", std::process::id())),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let value = train_value_network(&demos, &config, &plan, 0, &device)?;
    let _ = std::fs::remove_dir_all(&plan.dir);

    // Unseen (validation-split) levels: the value at every free cell against minus its
    // distance.
    for size in [8, 12] {
        let mut unseen = Maze::new(mazes(size, MazeSplit::Validation))?;
        let maps = (0..10)
            .map(|level| {
                unseen.reset(level);
                value_map(&mut unseen, &value, &device)
            })
            .collect::<perceptual_goals::Result<Vec<_>>>()?;
        println!(
            "value_spearman on 10 unseen {size}x{size} mazes: {:.3}",
            mean_spearman(&maps)
        );
        // The last of them: each free cell's value as a digit (9 the highest), G the goal.
        let map = maps.last().expect("ten maps");
        let free = map.values.iter().flatten();
        let low = free.clone().copied().fold(f32::MAX, f32::min);
        let high = free.copied().fold(f32::MIN, f32::max);
        for row in 0..size {
            let line: String = (0..size)
                .map(|col| match map.values[row * size + col] {
                    _ if map.goal == (Cell { row, col }) => 'G',
                    None => '#',
                    Some(v) => char::from(b'0' + (9.0 * (v - low) / (high - low).max(1e-9)) as u8),
                })
                .collect();
            println!("  {line}");
        }
    }
    Ok(())
}
