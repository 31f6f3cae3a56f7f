//! PVO step 2 as DQN (§6.3.2): the sparse task reward, the learned value as the bootstrap
//! target (PVO value), or the value as a potential-based shaping reward (PVO shaping), in any
//! environment whose observations the value network takes (images or vectors).

use super::{PvoShaping, PvoValueTarget, value_spread};
use crate::Result;
use crate::dqn::{
    BootstrapTarget, DqnConfig, DqnMonitor, DqnOutcome, DqnTrainer, EnvReward, LockstepDqn,
    RewardSource, ScaledReward,
};
use burn::prelude::*;
use perceptual_goals_envs::{Env, ObservationSpace};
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

/// What makes a DQN run the variant `setup` names: the reward it learns from and the value
/// it bootstraps from.
struct MethodPlugins {
    reward: MethodReward,
    target: Option<PvoValueTarget>,
    /// DQN's own target, where the method keeps it.
    own_target: &'static dyn BootstrapTarget,
}

enum MethodReward {
    Env,
    Scaled(ScaledReward),
    Shaping(Box<PvoShaping>),
}

impl MethodPlugins {
    fn of(setup: PvoRlSetup, dqn: &DqnConfig, space: ObservationSpace) -> Result<Self> {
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
        let needs_value = || {
            value.ok_or_else(|| {
                crate::Error::Config(format!("PVO {} needs a value network", method.name()))
            })
        };
        let (reward, target) = match method {
            PvoRlMethod::Sparse => (MethodReward::Env, None),
            PvoRlMethod::Value => {
                // In units of the values' spread, as the shaping is: at the raw scale
                // neighbouring maze cells' targets differ by about 1%, and (with a gradient step
                // every four env steps) one seed in three ended its run off the goal.
                let value = needs_value()?;
                let units = 1.0 / value_spread(value)?;
                let target = PvoValueTarget::new(value, space)?.scaled(units * goal_reward);
                (MethodReward::Scaled(ScaledReward(units)), Some(target))
            }
            PvoRlMethod::Shaping => {
                let shaping =
                    PvoShaping::new(needs_value()?, space, dqn.gamma)?.scaled(goal_reward);
                (MethodReward::Shaping(Box::new(shaping)), None)
            }
        };
        Ok(Self {
            reward,
            target,
            own_target: dqn.bootstrap_target(),
        })
    }

    /// A run's own reward source (shaping keeps no state between runs, but each run owns one).
    fn reward(&self) -> Box<dyn RewardSource> {
        match &self.reward {
            MethodReward::Env => Box::new(EnvReward),
            MethodReward::Scaled(scaled) => Box::new(ScaledReward(scaled.0)),
            MethodReward::Shaping(shaping) => shaping.clone(),
        }
    }

    fn target(&self) -> &dyn BootstrapTarget {
        match &self.target {
            Some(value) => value,
            None => self.own_target,
        }
    }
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
    let plugins = MethodPlugins::of(setup, dqn, env.spec().observation)?;
    let mut trainer = DqnTrainer::new(dqn.clone(), env.spec(), seed, device)?;
    trainer.run(
        env,
        make_eval_env,
        plugins.reward().as_mut(),
        plugins.target(),
        monitor,
    )
}

/// The DQN runs of `setup`'s method for each of `seeds` in lockstep ([`LockstepDqn`]): seed
/// `s` plays `envs[s]` and is evaluated on `make_eval_env(s)`. Each seed's outcome is the one
/// [`pvo_dqn_run`] gives it alone, but for float rounding.
pub fn pvo_dqn_lockstep(
    envs: &mut [Box<dyn Env>],
    make_eval_env: &dyn Fn(usize) -> Box<dyn Env>,
    dqn: &DqnConfig,
    setup: PvoRlSetup,
    seeds: &[u64],
    device: &Device,
) -> Result<Vec<DqnOutcome>> {
    let spec = envs
        .first()
        .ok_or_else(|| crate::Error::Config("a lockstep run needs at least one seed".into()))?
        .spec();
    let plugins = MethodPlugins::of(setup, dqn, spec.observation)?;
    let mut rewards: Vec<_> = seeds.iter().map(|_| plugins.reward()).collect();
    LockstepDqn::new(dqn.clone(), spec, seeds, device)?.run(
        envs,
        make_eval_env,
        &mut rewards,
        plugins.target(),
    )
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
