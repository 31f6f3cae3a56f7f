//! What the rooms experiments need of a learned cross-domain reward, so CDPR and its IFO baseline
//! share the heat maps, `room_accuracy` and the DQN plug-in.

use crate::rl::observations::rgb_batch;
use crate::{Error, Result};
use burn::prelude::*;
use image::RgbImage;
use perceptual_goals_models::TwinTowers;

/// A reward of agent states for a goal picture from another domain. The goal is encoded once;
/// states are then scored against it in batch.
pub trait GoalReward {
    /// `(height, width)` of the state (and context) pictures it takes.
    fn picture_size(&self) -> (usize, usize);

    /// `(height, width)` of the goal pictures it takes: the states' unless goals come from a
    /// source of another size.
    fn goal_picture_size(&self) -> (usize, usize) {
        self.picture_size()
    }

    /// The goal's `[1, features]` encoding, from the goal picture and the context (the agent's
    /// maze at its start), each a `[1, 3, height, width]` batch. CDPR ignores the context; IFO
    /// translates the goal into it.
    fn encode_goal_batch(&self, goal: Tensor<4>, context: Tensor<4>) -> Tensor<2>;

    /// `[batch]` rewards of `[batch, 3, height, width]` states for an encoded goal.
    fn rewards(&self, states: Tensor<4>, goal: &Tensor<2>) -> Tensor<1>;

    /// The goal's encoding in `context`; an error naming both sizes when a picture has the
    /// wrong size.
    fn encode_goal(
        &self,
        goal: &RgbImage,
        context: &RgbImage,
        device: &Device,
    ) -> Result<Tensor<2>> {
        for (name, picture, (height, width)) in [
            ("goal", goal, self.goal_picture_size()),
            ("context", context, self.picture_size()),
        ] {
            if picture.dimensions() != (width as u32, height as u32) {
                let (w, h) = picture.dimensions();
                return Err(Error::Config(format!(
                    "the {name} picture is {w}x{h} pixels; this reward takes {width}x{height}"
                )));
            }
        }
        let batch = |picture| rgb_batch([picture], device).expect("one picture is one size");
        Ok(self.encode_goal_batch(batch(goal), batch(context)))
    }
}

impl<R: GoalReward + ?Sized> GoalReward for &R {
    fn picture_size(&self) -> (usize, usize) {
        (**self).picture_size()
    }

    fn goal_picture_size(&self) -> (usize, usize) {
        (**self).goal_picture_size()
    }

    fn encode_goal_batch(&self, goal: Tensor<4>, context: Tensor<4>) -> Tensor<2> {
        (**self).encode_goal_batch(goal, context)
    }

    fn rewards(&self, states: Tensor<4>, goal: &Tensor<2>) -> Tensor<1> {
        (**self).rewards(states, goal)
    }
}

/// A trained CDPR at inference: `R(G, Ĝ) = Φ(G)ᵀ Φ(Ĝ)` (eq. 28), batch norms on their running
/// statistics.
#[derive(Debug, Clone)]
pub struct Cdpr {
    towers: TwinTowers,
}

impl Cdpr {
    pub fn new(towers: &TwinTowers) -> Self {
        Self {
            towers: towers.valid(),
        }
    }

    pub fn towers(&self) -> &TwinTowers {
        &self.towers
    }
}

impl GoalReward for Cdpr {
    fn picture_size(&self) -> (usize, usize) {
        let config = self.towers.tower_config();
        (config.height, config.width)
    }

    fn goal_picture_size(&self) -> (usize, usize) {
        let config = self.towers.goal_tower_config();
        (config.height, config.width)
    }

    fn encode_goal_batch(&self, goal: Tensor<4>, _context: Tensor<4>) -> Tensor<2> {
        self.towers.embed_goals(goal)
    }

    fn rewards(&self, states: Tensor<4>, goal: &Tensor<2>) -> Tensor<1> {
        self.towers.rewards_for_goal(states, goal.clone())
    }
}
