//! What DQN learned on a rooms maze with the standard reward: after training, the greedy action
//! (`^ v < >`, upper case in the goal room, `*` at the evaluation start) and the max Q-value on
//! every free cell. It showed that with the paper's first convolution on 45x45 pictures values
//! stop spreading a few cells out of the goal room, that a plain MLP on the pixels learns one
//! value everywhere, and how far the centred MLP's values spread at each gamma.
//!
//! ```text
//! SEED=0 CELL_PIXELS=1 cargo run --release --example rooms_dqn_probe -- DQN_KEYS.toml [LEVEL] [COLOUR]
//! ```
//!
//! The TOML file overrides the CDPR experiment's rooms DQN settings (an empty file keeps them);
//! the maze is test level LEVEL (default 1) with the goal COLOUR (default yellow): goal 2 of the
//! experiment, goal 1 being `0 green`. CELL_PIXELS (default 1, as the experiment's DQN sees it)
//! draws the maze larger, for the convolutional networks.

use perceptual_goals::cdpr::{GoalMaze, Start};
use perceptual_goals::config_file::with_overrides;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, EnvReward};
use perceptual_goals::envs::maze::MazeSplit;
use perceptual_goals::envs::rooms::{RoomColour, RoomsConfig};
use perceptual_goals::envs::{Env, Observation};
use perceptual_goals::experiments::cdpr::CdprExperiment;
use perceptual_goals::observations::stack;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let Some(keys) = args.get(1) else {
        anyhow::bail!("usage: rooms_dqn_probe DQN_KEYS.toml [LEVEL] [COLOUR]");
    };
    let config: DqnConfig = with_overrides(
        &CdprExperiment::quick().dqn,
        Some(std::path::Path::new(keys)),
    )?;
    let level: u64 = args.get(2).map_or(Ok(1), |v| v.parse())?;
    let colour: RoomColour = args.get(3).map_or(Ok(RoomColour::Yellow), |v| v.parse())?;
    let cell_pixels: usize = std::env::var("CELL_PIXELS").map_or(Ok(1), |v| v.parse())?;
    let rooms = RoomsConfig {
        cell_pixels,
        split: MazeSplit::Test,
        ..RoomsConfig::default()
    };
    let maze = |start| GoalMaze::new(rooms.clone(), level, &RoomColour::ALL, colour, start);
    let mut env = maze(Start::Anywhere)?;
    let device = DeviceChoice::Flex.device()?;
    let seed: u64 = std::env::var("SEED").map_or(Ok(0), |v| v.parse())?;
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
