//! PVO step 2 as DQN (§6.3.2): the sparse task reward, the learned value as the bootstrap
//! target (PVO value), or the value as a potential-based shaping reward (PVO shaping), in any
//! environment whose observations the value network takes (images or vectors).

use super::{PvoShaping, PvoValueTarget, value_spread};
use crate::Result;
use crate::dqn::{DqnConfig, DqnMonitor, DqnOutcome, DqnTrainer, EnvReward, ScaledReward};
use burn::prelude::*;
use perceptual_goals_envs::Env;
use perceptual_goals_models::ValueNetwork;
use serde::{Deserialize, Serialize};

/// The three DQN variants Fig. 23 compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PvoRlMethod {
    /// The sparse goal reward and DQN's own bootstrap target.
    Sparse,
    /// `y = r + gamma * V(s')` (eq. 35-36).
    Value,
    /// The reward `r + gamma * V(s') - V(s)` (eq. 37).
    Shaping,
}

impl PvoRlMethod {
    pub const ALL: [PvoRlMethod; 3] = [Self::Sparse, Self::Value, Self::Shaping];

    pub fn name(self) -> &'static str {
        match self {
            Self::Sparse => "sparse",
            Self::Value => "value",
            Self::Shaping => "shaping",
        }
    }
}

/// Which variant a PVO DQN run is, and what it needs to be it.
#[derive(Debug, Clone, Copy)]
pub struct PvoRlSetup<'a> {
    pub method: PvoRlMethod,
    /// The learned values, needed by PVO value and shaping.
    pub value: Option<&'a ValueNetwork>,
    /// What reaching the goal pays in the environment (the maze's 1, the platformer's coin
    /// 10): the values `gamma^d` are those of a goal worth 1, and both PVO methods multiply
    /// them by it to be in the units of the task's returns.
    pub goal_reward: f64,
}

/// One DQN run of `setup`'s method in `env`, evaluated on fresh `make_eval_env()` episodes.
pub fn pvo_dqn_run(
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    dqn: &DqnConfig,
    setup: PvoRlSetup,
    seed: u64,
    device: &Device,
    monitor: &mut dyn DqnMonitor,
) -> Result<DqnOutcome> {
    let PvoRlSetup {
        method,
        value,
        goal_reward,
    } = setup;
    if !(goal_reward.is_finite() && goal_reward > 0.0) {
        return Err(crate::Error::Config(format!(
            "PVO needs the goal's reward to be positive, got {goal_reward}"
        )));
    }
    let space = env.spec().observation;
    let needs_value = || {
        value.ok_or_else(|| {
            crate::Error::Config(format!("PVO {} needs a value network", method.name()))
        })
    };
    let mut trainer = DqnTrainer::new(dqn.clone(), env.spec(), seed, device)?;
    match method {
        PvoRlMethod::Sparse => trainer.run(
            env,
            make_eval_env,
            &mut EnvReward,
            dqn.bootstrap_target(),
            monitor,
        ),
        PvoRlMethod::Value => {
            // In units of the values' spread, as the shaping is: at the raw scale neighbouring
            // maze cells' targets differ by about 1%, and (with a gradient step every four env
            // steps) one seed in three ended its run off the goal.
            let value = needs_value()?;
            let units = 1.0 / value_spread(value)?;
            let target = PvoValueTarget::new(value, space)?.scaled(units * goal_reward);
            let mut rewards = ScaledReward(units);
            trainer.run(env, make_eval_env, &mut rewards, &target, monitor)
        }
        PvoRlMethod::Shaping => {
            let mut shaping =
                PvoShaping::new(needs_value()?, space, dqn.gamma)?.scaled(goal_reward);
            trainer.run(
                env,
                make_eval_env,
                &mut shaping,
                dqn.bootstrap_target(),
                monitor,
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::maze::{Maze, MazeConfig};

    #[test]
    fn a_goal_reward_that_is_not_positive_is_an_error() {
        let device = crate::device::ndarray();
        let mut env = Maze::new(MazeConfig::default()).unwrap();
        let make_eval = || -> Box<dyn Env> { Box::new(Maze::new(MazeConfig::default()).unwrap()) };
        for goal_reward in [0.0, -1.0, f64::NAN] {
            let error = pvo_dqn_run(
                &mut env,
                &make_eval,
                &crate::dqn::DqnConfig {
                    total_env_steps: 10,
                    ..crate::dqn::DqnConfig::generic()
                },
                PvoRlSetup {
                    method: PvoRlMethod::Sparse,
                    value: None,
                    goal_reward,
                },
                0,
                &device,
                &mut (),
            )
            .unwrap_err()
            .to_string();
            assert!(error.contains("goal's reward"), "{error}");
        }
    }
}
