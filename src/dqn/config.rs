//! DQN hyperparameters: the built-in environments' own, and a generic start for any other.

use super::{BootstrapTarget, DoubleQ, MaxTargetQ};
use crate::envs::ENV_NAMES;
use crate::rl::schedule::LinearSchedule;
use crate::{Error, Result};
use burn::module::Module;
use perceptual_goals_models::soft_update;
use serde::{Deserialize, Serialize};

/// How the target network follows the online one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TargetUpdate {
    /// Copy the online network every `every` gradient steps (the paper's C).
    Hard { every: usize },
    /// Polyak-average after every gradient step: `target <- (1 - tau) target + tau online`.
    Polyak { tau: f64 },
}

impl TargetUpdate {
    /// The target network after the online network's gradient step number `gradient_steps`.
    pub fn follow<M: Module>(self, target: M, online: &M, gradient_steps: usize) -> M {
        match self {
            Self::Hard { every } if gradient_steps.is_multiple_of(every) => online.valid(),
            Self::Hard { .. } => target,
            Self::Polyak { tau } => soft_update(target, online, tau),
        }
    }
}

/// Which Q-network to build.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum NetworkConfig {
    /// Fully connected, for vector states or small images (their pixels flattened).
    Mlp { hidden: Vec<usize> },
    /// The Nature CNN, for images of 36 pixels or more.
    NatureCnn,
    /// The Nature CNN with a 6x6 stride-3 first convolution, for small pictures (27 pixels or
    /// more) such as the 45x45 rooms mazes, where the paper's 8x8 stride-4 one leaves a 2x2 last
    /// feature map that blurs which cell the agent is on.
    SmallImageCnn,
    /// The MLP on inputs a batch norm centres on their usual values: for small pictures in
    /// which little changes, such as a maze drawn one pixel per cell (see
    /// [`perceptual_goals_models::CentredMlpQNetwork`]).
    CentredMlp { hidden: Vec<usize> },
}

/// Everything a DQN run needs besides the environment, the seed and the device.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DqnConfig {
    /// Environment steps of training interaction (evaluation not counted).
    pub total_env_steps: usize,
    pub network: NetworkConfig,
    /// Adam learning rate.
    pub learning_rate: f64,
    /// Clip the global gradient norm to this value (`None`: no clipping).
    pub max_grad_norm: Option<f64>,
    pub batch_size: usize,
    pub buffer_capacity: usize,
    /// Environment steps of pure exploration before the first update.
    pub learning_starts: usize,
    pub gamma: f64,
    /// Rewards summed before the target bootstraps (1: the DQN paper's one-step target; see
    /// [`crate::rl::replay::NStepBatch`]).
    #[serde(default = "one_step")]
    pub n_step: usize,
    /// Run a training round every `train_freq` environment steps...
    pub train_freq: usize,
    /// ...of this many gradient steps.
    pub gradient_steps: usize,
    pub target_update: TargetUpdate,
    /// Bootstrap with Double DQN instead of the max of the target network.
    pub double_dqn: bool,
    /// Huber loss threshold (1.0 is the smooth L1 loss of the DQN paper's error clipping).
    pub huber_delta: f64,
    /// epsilon of epsilon-greedy, annealed over the run.
    pub exploration: LinearSchedule,
    /// Greedy evaluation every this many environment steps.
    pub eval_every: usize,
    pub eval_episodes: usize,
    /// Share of random actions in evaluations (0: greedy). On a fixed level a greedy policy
    /// plays one episode over and over, so a policy's several evaluation episodes differ only
    /// through these (the DQN paper evaluates with 0.05).
    #[serde(default)]
    pub eval_exploration: f64,
    /// Stop once a greedy evaluation reaches this mean return (`None`: run to the end).
    pub stop_at_return: Option<f64>,
}

/// The one-step target, for configurations written before `n_step` existed.
fn one_step() -> usize {
    1
}

impl DqnConfig {
    /// The settings of the built-in environment `env` (a name [`make`](crate::envs::make)
    /// accepts). Any other name is an error that lists the built-in ones: an environment of
    /// one's own has no tuned settings, and starts from [`DqnConfig::generic`].
    pub fn for_env(env: &str) -> Result<Self> {
        match env {
            "cartpole" | "CartPole-v1" => Ok(Self::cartpole()),
            "acrobot" | "Acrobot-v1" => Ok(Self::acrobot()),
            "maze" | "maze-obstacles" | "face-happiness" | "face-surprise" | "rooms-green"
            | "rooms-blue" | "rooms-yellow" | "platformer-easy" | "platformer-hard" => {
                Ok(Self::picture_tasks())
            }
            _ => Err(Error::Config(format!(
                "no DQN settings for environment '{env}'; the built-in environments are {} \
                 (an environment of one's own starts from DqnConfig::generic())",
                ENV_NAMES.join(", ")
            ))),
        }
    }

    /// A starting point for an environment with no tuned settings: Stable-Baselines3's DQN
    /// defaults (a 64-64 MLP, one gradient step every 4 env steps, the target copied every
    /// 10,000), with a tenth of its million-transition buffer so that picture observations fit
    /// in memory. It never stops early: no return means "solved" for an unknown task.
    pub fn generic() -> Self {
        Self {
            total_env_steps: 100_000,
            network: NetworkConfig::Mlp {
                hidden: vec![64, 64],
            },
            learning_rate: 1e-4,
            max_grad_norm: Some(10.0),
            batch_size: 32,
            buffer_capacity: 100_000,
            learning_starts: 100,
            gamma: 0.99,
            n_step: 1,
            train_freq: 4,
            gradient_steps: 1,
            target_update: TargetUpdate::Hard { every: 10_000 },
            double_dqn: false,
            huber_delta: 1.0,
            exploration: LinearSchedule {
                start: 1.0,
                end: 0.05,
                fraction: 0.1,
            },
            eval_every: 5_000,
            eval_episodes: 10,
            eval_exploration: 0.0,
            stop_at_return: None,
        }
    }

    /// CartPole-v1's rl-zoo settings, stopping once greedy evaluations average 475 (its
    /// "solved" return).
    pub fn cartpole() -> Self {
        Self {
            total_env_steps: 50_000,
            network: NetworkConfig::Mlp {
                hidden: vec![256, 256],
            },
            learning_rate: 2.3e-3,
            max_grad_norm: Some(10.0),
            batch_size: 64,
            buffer_capacity: 100_000,
            learning_starts: 1_000,
            gamma: 0.99,
            n_step: 1,
            train_freq: 256,
            gradient_steps: 128,
            target_update: TargetUpdate::Hard { every: 128 },
            double_dqn: false,
            huber_delta: 1.0,
            exploration: LinearSchedule {
                start: 1.0,
                end: 0.04,
                fraction: 0.16,
            },
            eval_every: 1_000,
            eval_episodes: 20,
            eval_exploration: 0.0,
            stop_at_return: Some(475.0),
        }
    }

    /// Acrobot-v1's rl-zoo settings, stopping once greedy evaluations average -100 (its
    /// "solved" return).
    pub fn acrobot() -> Self {
        Self {
            total_env_steps: 100_000,
            network: NetworkConfig::Mlp {
                hidden: vec![256, 256],
            },
            learning_rate: 6.3e-4,
            max_grad_norm: Some(10.0),
            batch_size: 128,
            buffer_capacity: 50_000,
            learning_starts: 0,
            gamma: 0.99,
            n_step: 1,
            train_freq: 4,
            gradient_steps: 4,
            target_update: TargetUpdate::Hard { every: 250 },
            double_dqn: false,
            huber_delta: 1.0,
            exploration: LinearSchedule {
                start: 1.0,
                end: 0.1,
                fraction: 0.12,
            },
            eval_every: 2_000,
            eval_episodes: 20,
            eval_exploration: 0.0,
            stop_at_return: Some(-100.0),
        }
    }

    /// The mazes, faces, rooms and platformers on their standard reward: the CartPole settings
    /// they have always had here (their experiments configure DQN themselves), without its
    /// early stop, which their returns never reach: at most 1 in a maze, 10 for a face or a
    /// platformer, 50 in the rooms.
    fn picture_tasks() -> Self {
        Self {
            stop_at_return: None,
            ..Self::cartpole()
        }
    }

    /// The bootstrap target this configuration asks for: Double DQN's or the target network's max.
    pub fn bootstrap_target(&self) -> &'static dyn BootstrapTarget {
        if self.double_dqn {
            &DoubleQ
        } else {
            &MaxTargetQ
        }
    }

    /// Checks the values a run cannot start with, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("total_env_steps", self.total_env_steps),
            ("batch_size", self.batch_size),
            ("n_step", self.n_step),
            ("buffer_capacity", self.buffer_capacity),
            ("train_freq", self.train_freq),
            ("eval_every", self.eval_every),
            ("eval_episodes", self.eval_episodes),
        ];
        if let Some((name, _)) = positive.iter().find(|(_, v)| *v == 0) {
            return Err(format!("{name} must be at least 1"));
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return Err(format!(
                "learning_rate must be positive, got {}",
                self.learning_rate
            ));
        }
        if !(0.0..=1.0).contains(&self.gamma) {
            return Err(format!("gamma must be in [0, 1], got {}", self.gamma));
        }
        if let TargetUpdate::Hard { every: 0 } = self.target_update {
            return Err("target_update.hard.every must be at least 1".into());
        }
        if let TargetUpdate::Polyak { tau } = self.target_update
            && !(0.0..=1.0).contains(&tau)
        {
            return Err(format!(
                "target_update.polyak.tau must be in [0, 1], got {tau}"
            ));
        }
        let e = self.exploration;
        if ![e.start, e.end].iter().all(|p| (0.0..=1.0).contains(p)) {
            return Err("exploration start and end must be probabilities in [0, 1]".into());
        }
        if !(0.0..=1.0).contains(&self.eval_exploration) {
            return Err(format!(
                "eval_exploration must be in [0, 1], got {}",
                self.eval_exploration
            ));
        }
        if let NetworkConfig::Mlp { hidden } | NetworkConfig::CentredMlp { hidden } = &self.network
            && hidden.contains(&0)
        {
            return Err(format!(
                "the network's hidden widths must be at least 1, got {hidden:?}"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
/// Which settings each environment name gets.
mod env_settings {
    use super::*;

    #[test]
    fn every_built_in_environment_has_its_own_settings() {
        for name in ENV_NAMES {
            let config = DqnConfig::for_env(name).unwrap();
            let expected = match *name {
                "cartpole" => DqnConfig::cartpole(),
                "acrobot" => DqnConfig::acrobot(),
                _ => DqnConfig::picture_tasks(),
            };
            assert_eq!(config, expected, "{name}");
            assert_eq!(config.validate(), Ok(()), "{name}");
        }
        assert_eq!(DqnConfig::cartpole().stop_at_return, Some(475.0));
        assert_eq!(DqnConfig::acrobot().stop_at_return, Some(-100.0));
        assert_eq!(DqnConfig::picture_tasks().stop_at_return, None);
        assert_eq!(
            DqnConfig::for_env("Acrobot-v1").unwrap(),
            DqnConfig::acrobot()
        );
    }

    #[test]
    fn an_unknown_environment_is_an_error_that_lists_the_built_in_ones() {
        let err = DqnConfig::for_env("my-env").unwrap_err().to_string();
        assert!(err.contains("'my-env'"), "{err}");
        for name in ENV_NAMES {
            assert!(err.contains(name), "{name} missing from: {err}");
        }
        assert!(err.contains("DqnConfig::generic()"), "{err}");
    }

    #[test]
    fn the_generic_settings_never_stop_early_and_are_not_cartpoles() {
        let generic = DqnConfig::generic();
        assert_eq!(generic.stop_at_return, None);
        assert_eq!(generic.validate(), Ok(()));
        assert_ne!(
            generic,
            DqnConfig {
                stop_at_return: None,
                ..DqnConfig::cartpole()
            }
        );
    }
}

#[cfg(test)]
/// Configuration files laid over the DQN defaults: typos and wrong types are errors.
mod config_file_overrides {
    use super::*;
    use crate::io::config_file::{with_overrides, with_section_overrides};

    #[test]
    fn a_section_overrides_its_own_keys_and_unknown_sections_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.toml");
        let defaults = DqnConfig::cartpole();
        let sections = ["cartpole", "acrobot"];
        std::fs::write(&path, "[cartpole]\ngamma = 0.9\n[acrobot]\ngamma = 0.5\n").unwrap();
        let config = with_section_overrides(&defaults, &path, "cartpole", &sections).unwrap();
        assert_eq!(config.gamma, 0.9);
        assert_eq!(config.batch_size, defaults.batch_size);
        let untouched = with_section_overrides(
            &defaults,
            &path,
            "pendulum",
            &["cartpole", "acrobot", "pendulum"],
        );
        assert_eq!(untouched.unwrap().gamma, defaults.gamma);

        std::fs::write(&path, "[cartpol]\ngamma = 0.9\n").unwrap();
        let err = with_section_overrides(&defaults, &path, "cartpole", &sections)
            .unwrap_err()
            .to_string();
        assert!(err.contains("c.toml") && err.contains("[cartpol]"), "{err}");
        std::fs::write(&path, "cartpole = 3\n").unwrap();
        let err = with_section_overrides(&defaults, &path, "cartpole", &sections)
            .unwrap_err()
            .to_string();
        assert!(err.contains("must be a table"), "{err}");
    }

    #[test]
    fn overrides_keys_and_rejects_typos() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.toml");
        let defaults = DqnConfig::cartpole();
        std::fs::write(
            &path,
            "learning_rate = 0.01\n[exploration]\nend = 0.2\n[target_update.polyak]\ntau = 0.005\n",
        )
        .unwrap();
        let config = with_overrides(&defaults, Some(&path)).unwrap();
        assert_eq!(config.learning_rate, 0.01);
        assert_eq!(config.exploration.end, 0.2);
        assert_eq!(config.exploration.start, defaults.exploration.start);
        assert_eq!(config.target_update, TargetUpdate::Polyak { tau: 0.005 });
        assert_eq!(config.batch_size, defaults.batch_size);

        std::fs::write(&path, "learning_rat = 0.01\n").unwrap();
        let err = with_overrides(&defaults, Some(&path))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("c.toml") && err.contains("learning_rat"),
            "{err}"
        );
        std::fs::write(&path, "batch_size = \"many\"\n").unwrap();
        assert!(with_overrides(&defaults, Some(&path)).is_err());
    }
}
