//! Training a CDPR on a user's own goal and state pictures: the built-in towers, loss and
//! optimiser ([`fit_towers`](super::training)), with pairs from [`UserGoalData`] instead of rooms
//! mazes.

use super::UserGoalData;
use super::training::{Optimisation, fit_towers};
use super::user_pairs::UserPairs;
use crate::train::learner::TrainingPlan;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_models::{EmbeddingTowerConfig, TwinTowers, TwinTowersConfig};
use serde::{Deserialize, Serialize};

/// How a CDPR is trained on a user's data: the built-in experiment's SGD (see
/// [`CdprExperiment::full`](crate::experiments::cdpr::CdprExperiment::full)), and the shares
/// held out from training.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UserCdprConfig {
    pub learning_rate: f64,
    pub momentum: f64,
    pub batch_size: usize,
    /// Gradient steps, each on `batch_size` freshly drawn pairs of pairs.
    pub steps: usize,
    /// Pairs of pairs the validation loss is measured on.
    pub validation_pairs: usize,
    /// Shares of each goal's pictures and of the states kept for the validation loss...
    pub validation_share: f64,
    /// ...and for the reported score ([`goal_accuracy`](super::goal_accuracy)).
    pub test_share: f64,
}

impl Default for UserCdprConfig {
    fn default() -> Self {
        Self {
            learning_rate: 1e-3,
            momentum: 0.9,
            batch_size: 32,
            steps: 1500,
            validation_pairs: 256,
            validation_share: 0.1,
            test_share: 0.2,
        }
    }
}

impl UserCdprConfig {
    /// An error naming the first setting out of its range (the shares are checked where the
    /// data is split).
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("batch_size", self.batch_size),
            ("steps", self.steps),
            ("validation_pairs", self.validation_pairs),
        ];
        if let Some((name, _)) = positive.iter().find(|(_, v)| *v == 0) {
            return Err(Error::Config(format!("CDPR's {name} must be at least 1")));
        }
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return Err(Error::Config(format!(
                "CDPR's learning_rate must be positive, got {}",
                self.learning_rate
            )));
        }
        if !(0.0..1.0).contains(&self.momentum) {
            return Err(Error::Config(format!(
                "CDPR's momentum must be in [0, 1), got {}",
                self.momentum
            )));
        }
        Ok(())
    }
}

/// The towers (appendix A.2's) for RGB goal and state pictures of these `(height, width)`s.
pub fn user_cdpr_towers(
    goal_size: (usize, usize),
    state_size: (usize, usize),
    device: &Device,
) -> Result<TwinTowers> {
    let tower = |(height, width)| EmbeddingTowerConfig::new(3, height, width);
    TwinTowersConfig::new(tower(state_size))
        .with_goal_tower(Some(tower(goal_size)))
        .try_init(device)
        .map_err(Error::Config)
}

/// Trains a CDPR on `train`'s pairs for `config.steps` gradient steps, measuring the validation
/// loss on `validation`'s; returns it for inference. An error if the two differ in goals or
/// picture sizes, or a goal has no state to pair it with.
pub fn train_user_cdpr(
    train: &UserGoalData,
    validation: &UserGoalData,
    config: &UserCdprConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<TwinTowers> {
    config.validate()?;
    let shape = |d: &UserGoalData| (d.goal_ids().to_vec(), d.goal_size(), d.state_size());
    if shape(train) != shape(validation) {
        return Err(Error::Config(
            "the training and validation data must have the same goals and picture sizes".into(),
        ));
    }
    let optimisation = Optimisation {
        learning_rate: config.learning_rate,
        momentum: config.momentum,
        batch_size: config.batch_size,
        steps: config.steps,
        validation_pairs: config.validation_pairs,
    };
    let sources = (
        UserPairs::new(train.clone(), "training")?,
        UserPairs::new(validation.clone(), "validation")?,
    );
    fit_towers(
        |device| user_cdpr_towers(train.goal_size(), train.state_size(), device),
        sources,
        &optimisation,
        plan,
        seed,
        device,
        "the user's goals",
    )
}
