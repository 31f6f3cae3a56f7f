//! What DQN learned on a rooms maze with the standard reward: after training, the greedy action
//! (`^ v < >`, upper case in the goal room, `*` at the evaluation start) and the max Q-value on
//! every free cell. Part of the CDPR experiment (`pgs reproduce cdpr`, chapter 5's DQN on the
//! rooms mazes); see `docs/notes/diagnostics.md`. It showed that with the paper's first
//! convolution on 45x45 pictures values stop spreading a few cells out of the goal room, that a
//! plain MLP on the pixels learns one value everywhere, and how far the centred MLP's values
//! spread at each gamma.
//!
//! ```text
//! cargo run --release --example rooms_dqn_probe -- --seed 0
//! cargo run --release --example rooms_dqn_probe -- --config dqn.toml --level 0 --colour green --cell-pixels 3
//! ```
//!
//! `--config` overrides the CDPR experiment's rooms DQN settings (without it, or with an empty
//! file, they are kept); the maze is validation level `--level` with the goal `--colour`: goal 2
//! of the experiment's validation split by default, goal 1 being `--level 0 --colour green`. `--cell-pixels` (1, as the
//! experiment's DQN sees it) draws the maze larger, for the convolutional networks.

use clap::Parser;
use perceptual_goals::cdpr::{GoalMaze, Start};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, EnvReward};
use perceptual_goals::envs::maze::MazeSplit;
use perceptual_goals::envs::rooms::{RoomColour, RoomsConfig};
use perceptual_goals::envs::{Env, Observation};
use perceptual_goals::experiments::cdpr::CdprExperiment;
use perceptual_goals::io::config_file::with_overrides;
use perceptual_goals::rl::observations::stack;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Trains DQN on a rooms validation maze with the standard reward and prints its greedy policy.
#[derive(Parser)]
struct Args {
    /// TOML file of DQN keys laid over the CDPR experiment's rooms DQN settings.
    #[arg(long, value_name = "FILE")]
    config: Option<std::path::PathBuf>,
    /// The validation maze's level.
    #[arg(long, default_value_t = 1)]
    level: u64,
    /// The goal room's colour: green, blue or yellow.
    #[arg(long, default_value_t = RoomColour::Yellow)]
    colour: RoomColour,
    /// Pixels per maze cell in DQN's pictures.
    #[arg(long, default_value_t = 1)]
    cell_pixels: usize,
    /// DQN's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let config: DqnConfig = with_overrides(&CdprExperiment::quick().dqn, args.config.as_deref())?;
    let (level, colour, cell_pixels) = (args.level, args.colour, args.cell_pixels);
    let rooms = RoomsConfig {
        cell_pixels,
        split: MazeSplit::Validation,
        ..RoomsConfig::default()
    };
    let maze = |start| GoalMaze::new(rooms.clone(), level, &RoomColour::ALL, colour, start);
    let mut env = maze(Start::Anywhere)?;
    let device = DeviceChoice::Flex.device()?;
    let seed = args.seed;
    let mut trainer = DqnTrainer::new(config.clone(), env.spec(), seed, &device)?;
    let make_eval = || -> Box<dyn Env> { Box::new(maze(Start::Evaluation).unwrap()) };
    let outcome = trainer.run(
        &mut env,
        &make_eval,
        &mut EnvReward,
        config.bootstrap_target(),
        &mut (),
    )?;
    for p in &outcome.evaluations {
        println!(
            "{} {:.1} loss {:?}",
            p.env_steps, p.eval_return_mean, p.loss
        );
    }
    let q_net = trainer.online();
    let layout = env.maze().clone();
    let size = layout.size();
    let start = layout.evaluation_start(colour);
    let arrows = ['^', 'v', '<', '>'];
    for row in 0..size {
        let mut line = String::new();
        let mut values = String::new();
        for col in 0..size {
            let cell = perceptual_goals::envs::maze::Cell { row, col };
            if !layout.layout().is_free(cell) {
                line.push('#');
                values.push_str("   . ");
                continue;
            }
            let picture = layout.render(cell, cell_pixels);
            let obs = Observation::Image(perceptual_goals::envs::Frame::from_rgb(&picture));
            let batch = stack([&obs], env.spec().observation, &device).unwrap();
            let q: Vec<f32> = q_net.forward(batch).into_data().iter().collect();
            let (best, max) = q
                .iter()
                .enumerate()
                .fold((0, f32::MIN), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
            let room = layout.room_of(cell);
            let mark = if cell == start { '*' } else { arrows[best] };
            line.push(if room == Some(colour) && cell != start {
                mark.to_ascii_uppercase()
            } else {
                mark
            });
            values.push_str(&format!("{max:5.1}"));
        }
        println!("{line}   {values}");
    }
    Ok(())
}
