//! CDPR: cross-domain perceptual rewards (dissertation ch. 5).
//!
//! A goal is a picture from another domain than the agent's: a handshape, or a spectrogram of a
//! spoken command ([`GoalDomain`]). Twin towers embed agent states and goal pictures; their dot
//! product is the reward (eq. 28), trained with a hinge ranking loss on (state, goal) pairs
//! (eq. 29, [`train_cdpr`]). The trained reward then replaces the hand-written one in the
//! foundation's DQN, on mazes and goal samples it never saw.
//!
//! The same towers train on a user's own data ([`UserGoalData`], [`load_user_goals`],
//! [`train_user_cdpr`]), are scored on held-out goals and states ([`goal_accuracy`]), and reward
//! DQN in an environment of one's own ([`GoalRewardSource::for_env`]).

mod goal_accuracy;
mod goal_bank;
mod goal_domain;
mod goal_maze;
mod goal_pairs;
mod goal_reward;
mod goal_reward_source;
mod ifo;
mod ifo_training;
mod reward_cache;
mod reward_map;
mod room_accuracy;
mod training;
mod user_goal_data;
mod user_goal_files;
mod user_pairs;
mod user_training;

pub use goal_accuracy::{GoalAccuracy, goal_accuracy};
pub use goal_bank::GoalBank;
pub use goal_domain::GoalDomain;
pub use goal_maze::{GoalMaze, Start};
pub use goal_pairs::level_mazes;
pub use goal_reward::{Cdpr, GoalReward};
pub use goal_reward_source::{GoalRewardSource, random_walk_pictures};
pub use ifo::Ifo;
pub use ifo_training::{ifo_translator, train_ifo};
pub use reward_map::{RewardMap, reward_map};
pub use room_accuracy::room_accuracy;
pub use training::{cdpr_towers, train_cdpr};
pub use user_goal_data::{UserGoalData, UserGoalSplits};
pub use user_goal_files::load_user_goals;
pub use user_training::{UserCdprConfig, train_user_cdpr, user_cdpr_towers};

use crate::{Error, Result};
use perceptual_goals_envs::rooms::RoomsConfig;
use serde::{Deserialize, Serialize};

/// How a CDPR is trained (appendix A.2: SGD with momentum 0.9, learning rate 1e-4, batch 32).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CdprConfig {
    pub learning_rate: f64,
    pub momentum: f64,
    pub batch_size: usize,
    /// Gradient steps, each on `batch_size` freshly sampled pairs of pairs.
    pub steps: usize,
    /// Training levels the pairs are drawn from.
    pub training_mazes: usize,
    /// Goal pictures per colour in the training bank.
    pub goal_samples: usize,
    /// Unseen levels, goal pictures per colour and pairs the validation loss is measured on.
    pub validation_mazes: usize,
    pub validation_goal_samples: usize,
    pub validation_pairs: usize,
    /// The mazes: their size, pixels per cell and episode length.
    pub rooms: RoomsConfig,
}

impl Default for CdprConfig {
    fn default() -> Self {
        Self {
            learning_rate: 1e-4,
            momentum: 0.9,
            batch_size: 32,
            steps: 3000,
            training_mazes: 500,
            goal_samples: 100,
            validation_mazes: 20,
            validation_goal_samples: 30,
            validation_pairs: 256,
            rooms: RoomsConfig::default(),
        }
    }
}

impl CdprConfig {
    /// An error naming the first setting out of its range.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("batch_size", self.batch_size),
            ("steps", self.steps),
            ("training_mazes", self.training_mazes),
            ("goal_samples", self.goal_samples),
            ("validation_mazes", self.validation_mazes),
            ("validation_goal_samples", self.validation_goal_samples),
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
        self.rooms.validate()?;
        Ok(())
    }
}
