//! A first PVO measurement on mazes: values learned from A* demonstrations on mazes of sizes 4
//! to 20, scored by `value_spearman` on unseen 25x25 mazes (Fig. 20's setting).
//!
//! ```text
//! cargo run --release --example pvo_maze_values -- [empty|obstacles] STEPS LEARNING_RATE [EPISODES] [GAMMA]
//! ```
//! It also prints how well values follow time along the training demonstrations themselves,
//! which tells a network that cannot fit from one that fits but does not generalise.
//! Every maze is drawn on a 25x25-cell canvas at one pixel per cell, at a random place on it,
//! so one network sees all sizes and every part of the canvas. The value network is narrowed (filters 16-32-32-32-32) to fit a CPU.

use perceptual_goals::data::{Demonstrations, record_maze_episode};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{ExpertOptions, Maze, MazeConfig, MazeFamily, MazeSplit};
use perceptual_goals::learner::{Dashboard, TrainingPlan};
use perceptual_goals::pvo::{PvoConfig, train_value_network, value_map, video_values};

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
    let (family, steps, learning_rate, rest) = match args.as_slice() {
        [_, family, steps, learning_rate, rest @ ..] if rest.len() <= 2 => {
            (family, steps, learning_rate, rest)
        }
        _ => anyhow::bail!(
            "usage: pvo_maze_values empty|obstacles STEPS LEARNING_RATE [EPISODES] [GAMMA]"
        ),
    };
    let episode_count: u64 = rest.first().map_or(Ok(1000), |v| v.parse())?;
    let gamma: f64 = rest.get(1).map_or(Ok(0.99), |v| v.parse())?;
    let family = match family.as_str() {
        "empty" => MazeFamily::Empty,
        "obstacles" => MazeFamily::Obstacles,
        other => anyhow::bail!("unknown maze family {other}: empty or obstacles"),
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();

    // A* episodes (1000 by default), sizes 4..=20 in turn, on training levels.
    let mut mazes: Vec<Maze> = (4..=20)
        .map(|size| Maze::new(config(size, family, MazeSplit::Train)))
        .collect::<Result<_, _>>()?;
    let episodes = (0..episode_count)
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
        gamma,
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
    // Along the first 40 training demonstrations of 4 or more frames.
    let mut rhos = Vec::new();
    for episode in demos
        .episodes
        .iter()
        .filter(|e| e.observations.len() >= 4)
        .take(40)
    {
        let along = video_values(&value, &episode.observations, &device)?;
        rhos.push(along.spearman.unwrap_or(0.0));
    }
    let mean = rhos.iter().sum::<f64>() / rhos.len() as f64;
    println!("value_spearman against time along 40 training demonstrations: mean {mean:.3}");
    // Levels trained on (sizes 4..=20), to tell fitting from generalising.
    let mut rhos = Vec::new();
    for i in 0..20u64 {
        let maze = &mut mazes[i as usize % 17];
        maze.reset(i);
        rhos.push(value_map(maze, &value, &device)?.spearman.unwrap_or(0.0));
    }
    let mean = rhos.iter().sum::<f64>() / rhos.len() as f64;
    println!("value_spearman on 20 training mazes: mean {mean:.3}, per maze {rhos:.2?}");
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
