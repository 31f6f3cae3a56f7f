//! The robot face's internal variables: what its actuators set and what the standard reward
//! compares.

use serde::{Deserialize, Serialize};

/// Number of internal variables, after the 24 degrees of freedom of Kobian's head.
pub const FACE_VARIABLES: usize = 24;

/// The bound of every variable: each stays in `[-FACE_BOUND, FACE_BOUND]`, neutral at 0.
pub const FACE_BOUND: f32 = 1.0;

/// One internal variable of the face; `as usize` is its index in [`FaceState::values`].
///
/// "Left" and "right" are the sides of the picture (the robot's right and left). Positive
/// values move a part up, outwards, open or fuller:
///
/// | index | variable | +1 | -1 |
/// |---|---|---|---|
/// | 0, 1 | `InnerBrow{Left,Right}` | inner brow end raised | lowered |
/// | 2, 3 | `OuterBrow{Left,Right}` | outer brow end raised | lowered |
/// | 4, 5 | `BrowFurrow{Left,Right}` | inner brow end pulled to the midline | pushed apart |
/// | 6, 7 | `UpperLid{Left,Right}` | eye wide open | upper lid nearly closed |
/// | 8, 9 | `LowerLid{Left,Right}` | lower lid raised (eye narrowed) | lowered |
/// | 10, 11 | `Gaze{Left,Right}` | pupil to the picture's right | to its left |
/// | 12, 13 | `Cheek{Left,Right}` | cheek lifted | dropped |
/// | 14 | `UpperLip` | upper lip raised | lowered |
/// | 15 | `LowerLip` | lower lip raised | lowered |
/// | 16, 17 | `LipCornerHeight{Left,Right}` | mouth corner up | down |
/// | 18, 19 | `LipCornerWidth{Left,Right}` | mouth corner outwards | inwards |
/// | 20 | `LipThickness` | fuller lips | thinner |
/// | 21 | `JawDrop` | jaw open | clenched up |
/// | 22 | `ChinHeight` | chin pushed up | down |
/// | 23 | `NoseWrinkle` | nose wrinkled, nostrils up | nostrils down |
///
/// No action unit moves the gaze; it is drawn and kept so a state can show it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaceVariable {
    InnerBrowLeft,
    InnerBrowRight,
    OuterBrowLeft,
    OuterBrowRight,
    BrowFurrowLeft,
    BrowFurrowRight,
    UpperLidLeft,
    UpperLidRight,
    LowerLidLeft,
    LowerLidRight,
    GazeLeft,
    GazeRight,
    CheekLeft,
    CheekRight,
    UpperLip,
    LowerLip,
    LipCornerHeightLeft,
    LipCornerHeightRight,
    LipCornerWidthLeft,
    LipCornerWidthRight,
    LipThickness,
    JawDrop,
    ChinHeight,
    NoseWrinkle,
}

impl FaceVariable {
    /// Every variable, in index order.
    pub const ALL: [FaceVariable; FACE_VARIABLES] = [
        Self::InnerBrowLeft,
        Self::InnerBrowRight,
        Self::OuterBrowLeft,
        Self::OuterBrowRight,
        Self::BrowFurrowLeft,
        Self::BrowFurrowRight,
        Self::UpperLidLeft,
        Self::UpperLidRight,
        Self::LowerLidLeft,
        Self::LowerLidRight,
        Self::GazeLeft,
        Self::GazeRight,
        Self::CheekLeft,
        Self::CheekRight,
        Self::UpperLip,
        Self::LowerLip,
        Self::LipCornerHeightLeft,
        Self::LipCornerHeightRight,
        Self::LipCornerWidthLeft,
        Self::LipCornerWidthRight,
        Self::LipThickness,
        Self::JawDrop,
        Self::ChinHeight,
        Self::NoseWrinkle,
    ];
}

/// The face's configuration: one value per [`FaceVariable`], each in `[-1, 1]`, all 0 for the
/// neutral face.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FaceState {
    pub values: [f32; FACE_VARIABLES],
}

impl FaceState {
    /// The neutral face every episode starts from.
    pub const NEUTRAL: FaceState = FaceState {
        values: [0.0; FACE_VARIABLES],
    };

    pub fn get(&self, variable: FaceVariable) -> f32 {
        self.values[variable as usize]
    }

    /// Sets `variable`, clamped to its bound (NaN becomes neutral), as the actuators would.
    pub fn set(&mut self, variable: FaceVariable, value: f32) {
        self.values[variable as usize] = clamp(value);
    }

    /// Adds `delta` to `variable` and stops at the bound.
    pub fn shift(&mut self, variable: FaceVariable, delta: f32) {
        self.set(variable, self.get(variable) + delta);
    }

    /// This state with every value clamped to its bound (NaN becomes neutral).
    pub fn clamped(&self) -> FaceState {
        FaceState {
            values: self.values.map(clamp),
        }
    }

    /// Euclidean distance between the two states' variables.
    pub fn distance(&self, other: &FaceState) -> f64 {
        self.values
            .iter()
            .zip(&other.values)
            .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The dissertation's *standard reward*: the inverse Euclidean distance to the goal's
    /// variables, `1 / (1 + distance)`, so 1 at the goal and falling towards 0 away from it.
    pub fn standard_reward(&self, goal: &FaceState) -> f64 {
        1.0 / (1.0 + self.distance(goal))
    }
}

impl Default for FaceState {
    fn default() -> Self {
        Self::NEUTRAL
    }
}

fn clamp(value: f32) -> f32 {
    if value.is_nan() {
        0.0
    } else {
        value.clamp(-FACE_BOUND, FACE_BOUND)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variables_are_listed_in_index_order() {
        for (index, variable) in FaceVariable::ALL.iter().enumerate() {
            assert_eq!(*variable as usize, index);
        }
    }

    #[test]
    fn values_stay_within_the_bound() {
        let mut state = FaceState::NEUTRAL;
        state.shift(FaceVariable::JawDrop, 0.7);
        state.shift(FaceVariable::JawDrop, 0.7);
        assert_eq!(state.get(FaceVariable::JawDrop), FACE_BOUND);
        state.set(FaceVariable::CheekLeft, -3.0);
        assert_eq!(state.get(FaceVariable::CheekLeft), -FACE_BOUND);
        let mut wild = FaceState::NEUTRAL;
        wild.values[..3].copy_from_slice(&[f32::NAN, 2.0, -0.5]);
        assert_eq!(wild.clamped().values[..3], [0.0, 1.0, -0.5]);
    }

    #[test]
    fn the_standard_reward_is_one_at_the_goal_and_falls_with_distance() {
        let goal = FaceState::NEUTRAL;
        let mut state = goal;
        assert_eq!(state.standard_reward(&goal), 1.0);
        let mut previous = 1.0;
        for step in 1..=5 {
            state.set(FaceVariable::UpperLip, 0.2 * step as f32);
            let reward = state.standard_reward(&goal);
            assert!(reward < previous, "{reward} {previous}");
            previous = reward;
        }
        state.set(FaceVariable::LowerLip, 1.0);
        assert!((state.standard_reward(&goal) - 1.0 / (1.0 + 2f64.sqrt())).abs() < 1e-6);
    }
}
