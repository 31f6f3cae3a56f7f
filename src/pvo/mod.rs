//! PVO: perceptual values from observation (dissertation ch. 6).
//!
//! Step 1 learns a value network from expert observations alone ([`train_value_network`]):
//! along each demonstration, whose last observation is taken as the goal, the value of the
//! observation `t` steps before the end is `gamma^t`. Step 2 (DQN that bootstraps from or is
//! shaped by these values) plugs into the foundation's DQN trainer.

mod dqn_plugins;
mod network_values;
mod rl_methods;
mod shift_augmentation;
mod symmetry_augmentation;
mod targets;
mod value_file;
mod value_map;
mod value_training;
mod video_values;

pub use dqn_plugins::{PvoShaping, PvoValueTarget, value_spread};
pub use network_values::values_of;
pub use rl_methods::{PvoRlMethod, PvoRlSetup, pvo_dqn_lockstep, pvo_dqn_run};
pub use symmetry_augmentation::{SYMMETRIES, apply_symmetry};
pub use targets::{check_gamma, value_targets};
pub use value_file::{load_value_network, save_value_network};
pub use value_map::{ValueMap, mean_spearman, value_map, value_map_with};
pub use value_training::{ValueBatch, train_value_network, train_value_network_until};
pub use video_values::{VideoValues, video_values, videos_values};

use crate::{Error, Result};
use perceptual_goals_models::ValuePlannerConfig;
use serde::{Deserialize, Serialize};

/// PVO step-1 hyperparameters (appendix A.3: Adam 2e-5, batch 32, gamma 0.99, 100,000 steps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvoConfig {
    pub gamma: f64,
    pub learning_rate: f64,
    pub batch_size: usize,
    /// Gradient steps, each on `batch_size` freshly sampled observations.
    pub steps: usize,
    /// Gradient steps of one Learner epoch: how often a training with checkpoints saves one
    /// (2,000 is about 5 minutes of A.3's full-width network on two cores). The steps are the
    /// same however they are cut into epochs.
    #[serde(default = "two_thousand")]
    pub steps_per_epoch: usize,
    /// Share of demonstrations held out (whole) for validation.
    pub validation_share: f64,
    /// Filters of the value network's five convolutions (appendix A.3: 64, 128, 256, 256, 256).
    pub filters: [usize; 5],
    /// Kernel sides of the five convolutions (appendix A.3: 16, 8, 4, 2, 1), for images the
    /// size of the dissertation's; smaller images want them scaled down.
    #[serde(default = "appendix_kernels")]
    pub kernels: [usize; 5],
    /// Shows each sampled picture with its content moved to a random place where it fits, on a
    /// margin of the maze's obstacle colour (see `shift_augmentation`): for mazes on a larger
    /// canvas, not video frames.
    #[serde(default)]
    pub shift_augmentation: bool,
    /// Shows each sampled picture mirrored or transposed, one of the square's eight symmetries
    /// drawn at random (see `symmetry_augmentation`): for mazes, whose distances these keep,
    /// not video frames.
    #[serde(default)]
    pub symmetry_augmentation: bool,
    /// A value-iteration planner in place of A.3's network (see `ValuePlanner`): for mazes
    /// drawn one pixel per cell, whose obstacle detours A.3's network does not learn. Its
    /// discount is set to `gamma`.
    #[serde(default)]
    pub planner: Option<ValuePlannerConfig>,
    /// Hidden widths of the value MLP that takes the place of the convolutions when the
    /// demonstrations are vectors (the image settings above then go unused).
    #[serde(default = "mlp_widths")]
    pub mlp_hidden: Vec<usize>,
}

fn two_thousand() -> usize {
    2_000
}

fn mlp_widths() -> Vec<usize> {
    vec![64, 64]
}

fn appendix_kernels() -> [usize; 5] {
    [16, 8, 4, 2, 1]
}

impl Default for PvoConfig {
    fn default() -> Self {
        Self {
            gamma: 0.99,
            learning_rate: 2e-5,
            batch_size: 32,
            steps: 100_000,
            steps_per_epoch: two_thousand(),
            validation_share: 0.1,
            filters: [64, 128, 256, 256, 256],
            kernels: appendix_kernels(),
            shift_augmentation: false,
            symmetry_augmentation: false,
            planner: None,
            mlp_hidden: mlp_widths(),
        }
    }
}

impl PvoConfig {
    /// A clear error for a configuration training cannot run with.
    pub fn validate(&self) -> Result<()> {
        check_gamma(self.gamma)?;
        if self.batch_size == 0 || self.steps == 0 || self.steps_per_epoch == 0 {
            return Err(Error::Config(
                "PVO needs batch_size, steps and steps_per_epoch of at least 1".into(),
            ));
        }
        if !(0.0..1.0).contains(&self.validation_share) {
            return Err(Error::Config(format!(
                "validation_share must lie in [0, 1), got {}",
                self.validation_share
            )));
        }
        Ok(())
    }
}
