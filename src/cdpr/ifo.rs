//! IFO (Liu et al. 2018), the baseline of section 5.5: translate the cross-domain goal into the
//! agent's maze, then reward states by how close their features are to the translation's.

use super::GoalReward;
use burn::prelude::*;
use perceptual_goals_models::ContextTranslator;

/// A trained context translator at inference: `r(s) = -||Enc1(s) - T(Enc1(Ĝ), Enc2(context))||^2`.
#[derive(Debug, Clone)]
pub struct Ifo {
    translator: ContextTranslator,
}

impl Ifo {
    pub fn new(translator: &ContextTranslator) -> Self {
        Self {
            translator: translator.valid(),
        }
    }

    pub fn translator(&self) -> &ContextTranslator {
        &self.translator
    }
}

impl GoalReward for Ifo {
    fn picture_size(&self) -> (usize, usize) {
        let config = self.translator.config();
        (config.height, config.width)
    }

    fn encode_goal_batch(&self, goal: Tensor<4>, context: Tensor<4>) -> Tensor<2> {
        self.translator.translate(goal, context)
    }

    fn rewards(&self, states: Tensor<4>, goal: &Tensor<2>) -> Tensor<1> {
        self.translator.rewards(states, goal.clone())
    }
}
