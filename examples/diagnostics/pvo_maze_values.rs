//! A PVO measurement on mazes: values learned from A* demonstrations on mazes of sizes 4 to
//! 20, scored by `value_spearman` on unseen 10x10, 20x20 and 25x25 mazes (Fig. 20's setting).
//! Part of the PVO experiment (`pgs reproduce pvo`, chapter 6's values); see
//! `docs/notes/diagnostics.md`.
//!
//! ```text
//! cargo run --release --example pvo_maze_values -- --family obstacles --steps 2000 --learning-rate 1e-2 --planner --shift --symmetry --seed 0
//! cargo run --release --example pvo_maze_values -- --family obstacles --steps 15000 --learning-rate 1e-3 --shift --symmetry --kernels 5,3,3,2,1
//! ```
//! Every maze is drawn on a 25x25-cell canvas at one pixel per cell, at a random place on it,
//! so one network sees all sizes and every part of the canvas. By default the value network is
//! narrowed (filters 16-32-32-32-32) to fit a CPU. It also prints how well values follow time along the
//! training demonstrations themselves, and over the whole of the training mazes, which tells a
//! network that cannot fit from one that memorises the demonstrated paths.

use clap::{Parser, ValueEnum};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::maze::{ExpertOptions, MazeFamily, MazeSplit};
use perceptual_goals::envs::{Env, Observation, maze::Maze};
use perceptual_goals::experiments::pvo::heat_map::heat_map;
use perceptual_goals::experiments::pvo::maze_setting::{
    CANVAS_CELLS, TRAINING_SIZES, maze_config, maze_demonstrations, unseen_value_maps,
};
use perceptual_goals::pvo::{
    PvoConfig, SYMMETRIES, apply_symmetry, mean_spearman, train_value_network, value_map,
    value_map_with, values_of, video_values,
};
use perceptual_goals::stats::rank_correlation::spearman;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Trains a PVO value network on A* maze demonstrations and scores it on unseen mazes.
#[derive(Parser)]
struct Args {
    /// The maze family.
    #[arg(long, value_enum)]
    family: Family,
    /// Gradient steps of the value network.
    #[arg(long)]
    steps: usize,
    /// Adam's learning rate.
    #[arg(long)]
    learning_rate: f64,
    /// A* demonstration episodes, on mazes of sizes 4 to 20 in turn.
    #[arg(long, default_value_t = 1000)]
    episodes: usize,
    /// The targets' discount: a state `d` steps from the goal is worth `gamma^d`.
    #[arg(long, default_value_t = 0.99)]
    gamma: f64,
    /// The five kernel sides of appendix A.3's network.
    #[arg(long, value_parser = five, default_value = "16,8,4,2,1")]
    kernels: [usize; 5],
    /// The five filter counts of appendix A.3's network (A.3's own: 64,128,256,256,256).
    #[arg(long, value_parser = five, default_value = "16,32,32,32,32")]
    filters: [usize; 5],
    /// Move each sampled picture's maze to a random place on the canvas.
    #[arg(long)]
    shift: bool,
    /// Show each sampled picture under one of the square's eight symmetries.
    #[arg(long)]
    symmetry: bool,
    /// Seed of the training.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Use the value-iteration planner instead of A.3's network.
    #[arg(long)]
    planner: bool,
    /// The planner's most value-iteration backups (unset: the planner's default).
    #[arg(long, requires = "planner")]
    iterations: Option<usize>,
    /// Also score the value averaged over each picture's eight symmetries.
    #[arg(long)]
    tta: bool,
    /// Save each unseen maze's heat map there as a PNG.
    #[arg(long, value_name = "DIR")]
    heatmaps: Option<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Family {
    Empty,
    Obstacles,
}

/// Five comma-separated numbers, e.g. `5,3,3,2,1`.
fn five(text: &str) -> Result<[usize; 5], String> {
    let numbers = text
        .split(',')
        .map(|n| n.trim().parse::<usize>().map_err(|e| format!("{n:?}: {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    numbers
        .try_into()
        .map_err(|numbers: Vec<usize>| format!("five numbers, got {}", numbers.len()))
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let family = match args.family {
        Family::Empty => MazeFamily::Empty,
        Family::Obstacles => MazeFamily::Obstacles,
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();
    let demos = maze_demonstrations(family, args.episodes, ExpertOptions::OPTIMAL)?;
    let pvo = PvoConfig {
        steps: args.steps,
        learning_rate: args.learning_rate,
        filters: args.filters,
        gamma: args.gamma,
        kernels: args.kernels,
        shift_augmentation: args.shift,
        symmetry_augmentation: args.symmetry,
        planner: args.planner.then(|| {
            perceptual_goals::models::ValuePlannerConfig::new().with_max_iterations(args.iterations)
        }),
        ..PvoConfig::default()
    };
    let seed = args.seed;
    let scratch = std::env::temp_dir().join(format!("pvo-maze-{}", std::process::id()));
    let plan = TrainingPlan {
        dir: scratch.clone(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let value = train_value_network(&demos, &pvo, &plan, seed, &device)?;
    if let Some(planner) = value.planner() {
        describe_planner(planner, &device);
    }
    let _ = std::fs::remove_dir_all(scratch);
    println!(
        "{family:?}: {} demonstration transitions, {} steps at lr {}, trained in {:.0} s",
        demos.transitions(),
        pvo.steps,
        pvo.learning_rate,
        started.elapsed().as_secs_f64()
    );

    let along: Vec<f64> = demos
        .episodes
        .iter()
        .filter(|e| e.observations.len() >= 4)
        .take(40)
        .map(|e| {
            Ok(video_values(&value, &e.observations, &device)?
                .spearman
                .unwrap_or(0.0))
        })
        .collect::<perceptual_goals::Result<_>>()?;
    let mean = perceptual_goals::stats::statistics::mean(&along);
    println!("value_spearman against time along 40 training demonstrations: {mean:.3}");

    // The first 20 training levels, as the demonstrations drew them (sizes in turn).
    let sizes: Vec<usize> = TRAINING_SIZES.collect();
    let trained = (0..20u64)
        .map(|level| {
            let size = sizes[level as usize % sizes.len()];
            let mut maze = Maze::new(maze_config(size, family, MazeSplit::Train))?;
            maze.reset(level);
            value_map(&mut maze, &value, &device)
        })
        .collect::<perceptual_goals::Result<Vec<_>>>()?;
    println!(
        "value_spearman over every cell of 20 training mazes: {:.3}",
        mean_spearman(&trained)
    );
    for size in [10, 20, CANVAS_CELLS] {
        let maps = unseen_value_maps(&value, family, size, MazeSplit::Validation, 20, &device)?;
        if let Some(dir) = &args.heatmaps {
            std::fs::create_dir_all(dir)?;
            for (level, map) in maps.iter().enumerate() {
                heat_map(map).save(format!("{dir}/{size}x{size}-level{level}.png"))?;
            }
        }
        let rhos: Vec<f64> = maps.iter().map(|m| m.spearman.unwrap_or(0.0)).collect();
        println!(
            "value_spearman on 20 unseen {size}x{size} mazes: mean {:.3}, per maze {rhos:.2?}",
            mean_spearman(&maps)
        );
        let (manhattan, per_maze) = manhattan_spearman(family, size)?;
        println!(
            "  a value that ignores obstacles (minus the Manhattan distance) would score \
             {manhattan:.3}, per maze {per_maze:.2?}"
        );
        if args.tta {
            println!(
                "  averaged over the picture's 8 symmetries: {:.3}",
                symmetrised_spearman(&value, family, size, &device)?
            );
        }
    }
    Ok(())
}

/// The mean `value_spearman` on the same 20 unseen mazes of the value averaged over the eight
/// mirrorings and transpositions of each picture (the ones symmetry augmentation trains on).
fn symmetrised_spearman(
    value: &perceptual_goals::models::ValueNetwork,
    family: MazeFamily,
    size: usize,
    device: &burn::prelude::Device,
) -> anyhow::Result<f64> {
    use burn::module::Module;
    let mut maze = Maze::new(maze_config(size, family, MazeSplit::Validation))?;
    let value = value.valid();
    let symmetrised = |pictures: &[Observation]| -> perceptual_goals::Result<Vec<f32>> {
        let mut sum = vec![0.0; pictures.len()];
        for symmetry in 0..SYMMETRIES {
            let shown: Vec<Observation> = pictures
                .iter()
                .map(|picture| match picture {
                    Observation::Image(frame) => {
                        Observation::Image(apply_symmetry(frame, symmetry))
                    }
                    other => other.clone(),
                })
                .collect();
            for (total, v) in sum.iter_mut().zip(values_of(&value, &shown, device)?) {
                *total += v / f32::from(SYMMETRIES);
            }
        }
        Ok(sum)
    };
    let maps = (0..20u64)
        .map(|level| {
            maze.reset(level);
            value_map_with(&mut maze, symmetrised)
        })
        .collect::<perceptual_goals::Result<Vec<_>>>()?;
    Ok(mean_spearman(&maps))
}

/// The `value_spearman` of minus the Manhattan distance to the goal over the same 20 unseen
/// mazes, their mean and each maze's: the reference a value blind to obstacles reaches.
fn manhattan_spearman(family: MazeFamily, size: usize) -> anyhow::Result<(f64, Vec<f64>)> {
    let mut maze = Maze::new(maze_config(size, family, MazeSplit::Validation))?;
    let rhos = (0..20u64)
        .map(|level| {
            maze.reset(level);
            let layout = maze.layout();
            let distances = maze.shortest_path_lengths_to_goal();
            let (manhattan, path): (Vec<f64>, Vec<f64>) = layout
                .free_cells()
                .map(|cell| {
                    let path = distances[layout.index(cell)].unwrap_or(0) as f64;
                    (-(cell.manhattan_distance(maze.goal()) as f64), -path)
                })
                .unzip();
            spearman(&manhattan, &path).unwrap_or(0.0)
        })
        .collect::<Vec<_>>();
    Ok((perceptual_goals::stats::statistics::mean(&rhos), rhos))
}

/// What a trained planner makes of each colour the maze draws.
fn describe_planner(
    planner: &perceptual_goals::models::ValuePlanner,
    device: &burn::prelude::Device,
) {
    use burn::prelude::*;
    use perceptual_goals::envs::maze::{AGENT_COLOR, GOAL_COLOR, OBSTACLE_COLOR};
    let colours = [
        ("free", [0u8, 0, 0]),
        ("obstacle", OBSTACLE_COLOR.0),
        ("agent", AGENT_COLOR.0),
        ("goal", GOAL_COLOR.0),
    ];
    // One picture holding every colour once, so the agent attention compares them.
    let pixels: Vec<f32> = (0..3)
        .flat_map(|channel| {
            colours
                .iter()
                .map(move |(_, rgb)| f32::from(rgb[channel]) / 255.0)
        })
        .collect();
    let image = Tensor::<4>::from_data(TensorData::new(pixels, [1, 3, 1, colours.len()]), device);
    let seen = planner.perceive(image);
    let row = |t: Tensor<4>| -> Vec<f32> { t.into_data().iter().collect() };
    let (free, goal, agent) = (row(seen.free), row(seen.goal), row(seen.agent));
    for (i, (name, _)) in colours.iter().enumerate() {
        println!(
            "  {name:>8}: free {:.3}, goal {:.3}, agent attention {:.3}",
            free[i], goal[i], agent[i]
        );
    }
}
