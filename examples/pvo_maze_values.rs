//! A first PVO measurement on mazes: values learned from A* demonstrations on mazes of sizes 4
//! to 20, scored by `value_spearman` on unseen 25x25 mazes (Fig. 20's setting).
//!
//! ```text
//! cargo run --release --example pvo_maze_values -- [empty|obstacles] STEPS LEARNING_RATE
//! ```
//! Every maze is drawn on a 25x25-cell canvas at one pixel per cell, at a random place on it,
//! so one network sees all sizes and every part of the canvas. The value network is narrowed (filters 16-32-32-32-32) to fit a CPU.

use perceptual_goals::data::{Demonstrations, record_maze_episode};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{ExpertOptions, Maze, MazeConfig, MazeFamily, MazeSplit};
use perceptual_goals::learner::{Dashboard, TrainingPlan};
use perceptual_goals::pvo::{PvoConfig, train_value_network, value_map};

const CANVAS: usize = 25;

fn config(size: usize, family: MazeFamily, split: MazeSplit) -> MazeConfig {
    MazeConfig {
        size,
        family,
        split,
        cell_pixels: 1,
        canvas_cells: Some(CANVAS),
        place_randomly: true,
        ..MazeConfig::default()
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, family, steps, learning_rate] = args.as_slice() else {
        anyhow::bail!("usage: pvo_maze_values empty|obstacles STEPS LEARNING_RATE");
    };
    let family = match family.as_str() {
        "empty" => MazeFamily::Empty,
        "obstacles" => MazeFamily::Obstacles,
        other => anyhow::bail!("unknown maze family {other}: empty or obstacles"),
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();

    // 1000 A* episodes, sizes 4..=20 in turn, on training levels.
    let mut mazes: Vec<Maze> = (4..=20)
        .map(|size| Maze::new(config(size, family, MazeSplit::Train)))
        .collect::<Result<_, _>>()?;
    let episodes = (0..1000u64)
        .map(|i| {
            let maze = &mut mazes[i as usize % 17];
            record_maze_episode(maze, i, ExpertOptions::OPTIMAL)
        })
        .collect::<perceptual_goals::Result<Vec<_>>>()?;
    let demos = Demonstrations::new(episodes, Some("maze".into()), &|i| {
        format!("episode {i}").into()
    })?;
    let pvo = PvoConfig {
        steps: steps.parse()?,
        learning_rate: learning_rate.parse()?,
        filters: [16, 32, 32, 32, 32],
        ..PvoConfig::default()
    };
    let scratch = std::env::temp_dir().join(format!("pvo-maze-{}", std::process::id()));
    let plan = TrainingPlan {
        dir: scratch.clone(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let value = train_value_network(&demos, &pvo, &plan, 0, &device)?;
    let _ = std::fs::remove_dir_all(scratch);
    let trained = started.elapsed().as_secs_f64();

    println!(
        "{family:?}: {} demonstration transitions, {} steps at lr {}, trained in {trained:.0} s",
        demos.transitions(),
        pvo.steps,
        pvo.learning_rate
    );
    // Unseen levels of a training size, then of the unseen size.
    for size in [10, CANVAS] {
        let mut test = Maze::new(config(size, family, MazeSplit::Test))?;
        let mut rhos = Vec::new();
        for level in 0..20 {
            test.reset(level);
            rhos.push(
                value_map(&mut test, &value, &device)?
                    .spearman
                    .unwrap_or(0.0),
            );
        }
        let mean = rhos.iter().sum::<f64>() / rhos.len() as f64;
        println!(
            "value_spearman on 20 unseen {size}x{size} mazes: mean {mean:.3}, per maze {rhos:.2?}"
        );
    }
    Ok(())
}
