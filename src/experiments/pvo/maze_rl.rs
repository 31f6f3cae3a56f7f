//! PVO step 2 on unseen mazes (§6.3.2, as Fig. 23 does on CoinRun): DQN with the sparse goal
//! reward, with the learned value as its bootstrap target (PVO value), or with the value as a
//! potential-based shaping reward (PVO shaping), each run on one unseen maze.

use super::maze_setting::maze_config;
use crate::Result;
use crate::dqn::{DqnConfig, DqnMonitor, DqnOutcome, NetworkConfig, TargetUpdate};
use crate::pvo::{PvoRlMethod, PvoRlSetup, pvo_dqn_lockstep, pvo_dqn_run};
use crate::rl::schedule::LinearSchedule;
use burn::prelude::*;
use perceptual_goals_envs::maze::{Maze, MazeConfig, MazeFamily, MazeSplit};
use perceptual_goals_envs::{Env, FixedReset};
use perceptual_goals_models::ValueNetwork;
use serde::{Deserialize, Serialize};

/// Where the RL runs play: unseen (validation- or test-split) mazes of one family and size,
/// drawn like the value network's training pictures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MazeRlConfig {
    pub family: MazeFamily,
    pub size: usize,
    /// Steps before an episode is cut.
    pub max_steps: usize,
    pub dqn: DqnConfig,
}

/// One unseen maze: level `index` of `split`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MazeLevel {
    pub split: MazeSplit,
    pub index: u64,
}

impl MazeRlConfig {
    /// Training on `split`'s levels plays for the sparse reward: +1 at the goal, nothing else.
    fn training_maze(&self, split: MazeSplit) -> MazeConfig {
        MazeConfig {
            max_steps: Some(self.max_steps),
            ..maze_config(self.size, self.family, split)
        }
    }

    /// Evaluation counts a step cost of 1 (the paper's negative step cost), so a greedy return
    /// is `1 - steps` when the goal is reached and `-max_steps` when it is not.
    fn evaluation_maze(&self, split: MazeSplit) -> MazeConfig {
        MazeConfig {
            step_reward: -1.0,
            ..self.training_maze(split)
        }
    }

    /// Whether an evaluation return means the greedy episode reached the goal.
    pub fn reached_goal(&self, eval_return: f64) -> bool {
        eval_return > -(self.max_steps as f64)
    }
}

/// DQN for one maze picture of one pixel a cell: a fully connected Q-network on the pixels
/// (a 25x25 picture is below the Nature CNN's 36 pixels), gamma 0.99 as PVO's values use, so
/// the shaping keeps the optimal policy, and a gradient step every env step (with one every
/// four, PVO value found the goal of unseen level 1 only at 9,000 steps; with one a step, at
/// 3,000).
pub fn maze_dqn(total_env_steps: usize) -> DqnConfig {
    DqnConfig {
        total_env_steps,
        network: NetworkConfig::Mlp { hidden: vec![256] },
        learning_rate: 5e-4,
        max_grad_norm: Some(10.0),
        batch_size: 32,
        buffer_capacity: 50_000,
        learning_starts: 500,
        gamma: 0.99,
        n_step: 1,
        train_freq: 1,
        gradient_steps: 1,
        target_update: TargetUpdate::Hard { every: 100 },
        double_dqn: true,
        huber_delta: 1.0,
        exploration: LinearSchedule {
            start: 1.0,
            end: 0.05,
            fraction: 0.3,
        },
        eval_every: 500,
        eval_episodes: 1,
        eval_exploration: 0.0,
        stop_at_return: None,
    }
}

/// Unseen maze `level` as a run learns on it, once its evaluation maze is known to build (so
/// that a bad configuration is an error here, not a panic in [`evaluation_env`]).
fn training_env(config: &MazeRlConfig, level: MazeLevel) -> Result<FixedReset<Maze>> {
    Maze::new(config.evaluation_maze(level.split))?;
    let training = Maze::new(config.training_maze(level.split))?;
    Ok(FixedReset::new(training, level.index))
}

/// Unseen maze `level` as a run is evaluated on it.
fn evaluation_env(config: &MazeRlConfig, level: MazeLevel) -> Box<dyn Env> {
    let maze = Maze::new(config.evaluation_maze(level.split)).expect("checked by training_env");
    Box::new(FixedReset::new(maze, level.index))
}

/// What a maze's goal pays, in the values' units.
fn maze_setup(method: PvoRlMethod, value: Option<&ValueNetwork>) -> PvoRlSetup<'_> {
    PvoRlSetup {
        method,
        value,
        goal_reward: perceptual_goals_envs::maze::GOAL_REWARD,
    }
}

/// One DQN run of `method` on unseen maze `level`; `value` is needed by PVO value and shaping.
pub fn maze_rl_run(
    config: &MazeRlConfig,
    method: PvoRlMethod,
    value: Option<&ValueNetwork>,
    level: MazeLevel,
    seed: u64,
    device: &Device,
    monitor: &mut dyn DqnMonitor,
) -> Result<DqnOutcome> {
    let mut env = training_env(config, level)?;
    pvo_dqn_run(
        &mut env,
        &|| evaluation_env(config, level),
        &config.dqn,
        maze_setup(method, value),
        seed,
        device,
        monitor,
    )
}

/// The DQN runs of `method` for each of `seeds` in lockstep, seed `s` on unseen maze
/// `levels[s]`: each seed's outcome is [`maze_rl_run`]'s, but for float rounding.
pub fn maze_rl_lockstep(
    config: &MazeRlConfig,
    method: PvoRlMethod,
    value: Option<&ValueNetwork>,
    levels: &[MazeLevel],
    seeds: &[u64],
    device: &Device,
) -> Result<Vec<DqnOutcome>> {
    let mut envs = levels
        .iter()
        .map(|&level| -> Result<Box<dyn Env>> { Ok(Box::new(training_env(config, level)?)) })
        .collect::<Result<Vec<_>>>()?;
    pvo_dqn_lockstep(
        &mut envs,
        &|s| evaluation_env(config, levels[s]),
        &config.dqn,
        maze_setup(method, value),
        seeds,
        device,
    )
}
