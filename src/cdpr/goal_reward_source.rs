//! A learned cross-domain reward as the foundation DQN's reward plug-in: every stored
//! transition is rewarded by the state it arrives in, in batch on the device.

use super::GoalReward;
use crate::Result;
use crate::dqn::RewardSource;
use crate::replay::TransitionBatch;
use burn::prelude::*;
use image::RgbImage;
use perceptual_goals_models::ObservationBatch;

/// `r = R(s', Ĝ)` for one goal picture `Ĝ`, encoded once.
pub struct GoalRewardSource<R: GoalReward> {
    reward: R,
    goal: Tensor<2>,
}

impl<R: GoalReward> GoalRewardSource<R> {
    /// `context` is the agent's maze at its start (see [`GoalReward::encode_goal`]); an error if
    /// a picture is not the size the reward takes.
    pub fn new(reward: R, goal: &RgbImage, context: &RgbImage, device: &Device) -> Result<Self> {
        let goal = reward.encode_goal(goal, context, device)?;
        Ok(Self { reward, goal })
    }
}

impl<R: GoalReward> RewardSource for GoalRewardSource<R> {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        match &batch.next_observations {
            ObservationBatch::Image(states) => self.reward.rewards(states.clone(), &self.goal),
            ObservationBatch::Vector(_) => {
                unreachable!("the rooms experiments store image observations")
            }
        }
    }
}
