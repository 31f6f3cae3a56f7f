//! The facial expressions the robot learns, as the action units that make them.

use super::{ActionUnit, FaceState};
use serde::{Deserialize, Serialize};

/// A goal expression of the dissertation's Kobian experiments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expression {
    Happiness,
    Surprise,
}

impl Expression {
    pub const ALL: [Expression; 2] = [Self::Happiness, Self::Surprise];

    pub fn name(self) -> &'static str {
        match self {
            Self::Happiness => "happiness",
            Self::Surprise => "surprise",
        }
    }

    /// The action units humans are described making: pulled lip corners (AU12) for happiness,
    /// raised brows, raised upper lids and a dropped jaw (AU1+2+5+26) for surprise.
    pub fn action_units(self) -> &'static [ActionUnit] {
        match self {
            Self::Happiness => &[ActionUnit::LipCornerPuller],
            Self::Surprise => &[
                ActionUnit::InnerBrowRaiser,
                ActionUnit::OuterBrowRaiser,
                ActionUnit::UpperLidRaiser,
                ActionUnit::JawDrop,
            ],
        }
    }

    /// Steps from neutral to [`Expression::goal_state`]: each unit applied until it is at its
    /// bound.
    pub fn applications(self) -> usize {
        self.action_units()
            .iter()
            .map(|unit| unit.applications_to_bound())
            .sum()
    }

    /// The standard reward's goal: the neutral face with each of the expression's units applied
    /// until it is at its bound. The units move their shared variables the same way, so the
    /// order they are applied in does not matter.
    pub fn goal_state(self) -> FaceState {
        let mut state = FaceState::NEUTRAL;
        for &unit in self.action_units() {
            for _ in 0..unit.applications_to_bound() {
                state.apply(unit);
            }
        }
        state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::FaceVariable;

    #[test]
    fn goals_fit_in_a_ten_step_episode() {
        assert_eq!(Expression::Happiness.applications(), 2);
        assert_eq!(Expression::Surprise.applications(), 9);
    }

    #[test]
    fn goals_are_the_units_at_their_bounds() {
        let happy = Expression::Happiness.goal_state();
        assert_eq!(happy.get(FaceVariable::LipCornerHeightLeft), 1.0);
        assert_eq!(happy.get(FaceVariable::LipCornerHeightRight), 1.0);
        assert_eq!(happy.get(FaceVariable::JawDrop), 0.0);
        let surprised = Expression::Surprise.goal_state();
        for variable in [
            FaceVariable::InnerBrowLeft,
            FaceVariable::OuterBrowRight,
            FaceVariable::UpperLidLeft,
            FaceVariable::JawDrop,
        ] {
            assert_eq!(surprised.get(variable), 1.0, "{variable:?}");
        }
        assert_eq!(surprised.get(FaceVariable::LipCornerHeightLeft), 0.0);
        // Reversing the units' order gives the same goal.
        let mut reversed = FaceState::NEUTRAL;
        for &unit in Expression::Surprise.action_units().iter().rev() {
            for _ in 0..unit.applications_to_bound() {
                reversed.apply(unit);
            }
        }
        assert_eq!(reversed, surprised);
    }
}
