//! The robot face's actions: the FACS action units of the dissertation's Fig. 7, plus a no-op.

use super::{FACE_BOUND, FaceState, FaceVariable};

/// A facial action unit: a fixed change of some internal variables, stopping at their bounds.
///
/// Each can be applied again on top of itself or of others; its strongest change reaches the
/// bound after two or three applications (see [`ActionUnit::applications_to_bound`]), so an
/// expression of a few units fits in a 10-step episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActionUnit {
    InnerBrowRaiser,
    OuterBrowRaiser,
    BrowLowerer,
    UpperLidRaiser,
    UpperLipRaiser,
    LipCornerPuller,
    LipCornerDepressor,
    ChinRaiser,
    LipStretcher,
    LipTightener,
    LipPressor,
    LipsPart,
    JawDrop,
    MouthStretch,
}

impl ActionUnit {
    /// The units in the order of Fig. 7 (environment actions 1 to 14).
    pub const ALL: [ActionUnit; 14] = [
        Self::InnerBrowRaiser,
        Self::OuterBrowRaiser,
        Self::BrowLowerer,
        Self::UpperLidRaiser,
        Self::UpperLipRaiser,
        Self::LipCornerPuller,
        Self::LipCornerDepressor,
        Self::ChinRaiser,
        Self::LipStretcher,
        Self::LipTightener,
        Self::LipPressor,
        Self::LipsPart,
        Self::JawDrop,
        Self::MouthStretch,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Self::InnerBrowRaiser => "InnerBrowRaiser",
            Self::OuterBrowRaiser => "OuterBrowRaiser",
            Self::BrowLowerer => "BrowLowerer",
            Self::UpperLidRaiser => "UpperLidRaiser",
            Self::UpperLipRaiser => "UpperLipRaiser",
            Self::LipCornerPuller => "LipCornerPuller",
            Self::LipCornerDepressor => "LipCornerDepressor",
            Self::ChinRaiser => "ChinRaiser",
            Self::LipStretcher => "LipStretcher",
            Self::LipTightener => "LipTightener",
            Self::LipPressor => "LipPressor",
            Self::LipsPart => "LipsPart",
            Self::JawDrop => "JawDrop",
            Self::MouthStretch => "MouthStretch",
        }
    }

    /// The unit's number in the Facial Action Coding System (AU12 is the lip corner puller).
    pub fn facs(self) -> u8 {
        match self {
            Self::InnerBrowRaiser => 1,
            Self::OuterBrowRaiser => 2,
            Self::BrowLowerer => 4,
            Self::UpperLidRaiser => 5,
            Self::UpperLipRaiser => 10,
            Self::LipCornerPuller => 12,
            Self::LipCornerDepressor => 15,
            Self::ChinRaiser => 17,
            Self::LipStretcher => 20,
            Self::LipTightener => 23,
            Self::LipPressor => 24,
            Self::LipsPart => 25,
            Self::JawDrop => 26,
            Self::MouthStretch => 27,
        }
    }

    /// What one application adds to each variable it moves. Both sides move alike: the units
    /// of Fig. 7 are symmetric.
    pub fn deltas(self) -> &'static [(FaceVariable, f32)] {
        use FaceVariable::*;
        match self {
            Self::InnerBrowRaiser => &[
                (InnerBrowLeft, 0.5),
                (InnerBrowRight, 0.5),
                (OuterBrowLeft, 0.1),
                (OuterBrowRight, 0.1),
            ],
            Self::OuterBrowRaiser => &[(OuterBrowLeft, 0.5), (OuterBrowRight, 0.5)],
            Self::BrowLowerer => &[
                (InnerBrowLeft, -0.4),
                (InnerBrowRight, -0.4),
                (OuterBrowLeft, -0.15),
                (OuterBrowRight, -0.15),
                (BrowFurrowLeft, 0.4),
                (BrowFurrowRight, 0.4),
                (UpperLidLeft, -0.1),
                (UpperLidRight, -0.1),
            ],
            Self::UpperLidRaiser => &[(UpperLidLeft, 0.5), (UpperLidRight, 0.5)],
            Self::UpperLipRaiser => &[(UpperLip, 0.4), (NoseWrinkle, 0.4)],
            Self::LipCornerPuller => &[
                (LipCornerHeightLeft, 0.5),
                (LipCornerHeightRight, 0.5),
                (LipCornerWidthLeft, 0.25),
                (LipCornerWidthRight, 0.25),
                (CheekLeft, 0.3),
                (CheekRight, 0.3),
                (LowerLidLeft, 0.15),
                (LowerLidRight, 0.15),
            ],
            Self::LipCornerDepressor => &[
                (LipCornerHeightLeft, -0.5),
                (LipCornerHeightRight, -0.5),
                (ChinHeight, 0.1),
            ],
            Self::ChinRaiser => &[(ChinHeight, 0.4), (LowerLip, 0.3)],
            Self::LipStretcher => &[
                (LipCornerWidthLeft, 0.4),
                (LipCornerWidthRight, 0.4),
                (LipThickness, -0.15),
            ],
            Self::LipTightener => &[
                (LipThickness, -0.4),
                (LipCornerWidthLeft, -0.1),
                (LipCornerWidthRight, -0.1),
            ],
            Self::LipPressor => &[(UpperLip, -0.4), (LowerLip, 0.4), (LipThickness, -0.2)],
            Self::LipsPart => &[(UpperLip, 0.2), (LowerLip, -0.4)],
            Self::JawDrop => &[(JawDrop, 0.4), (LowerLip, -0.1)],
            Self::MouthStretch => &[
                (JawDrop, 0.5),
                (LipCornerWidthLeft, -0.2),
                (LipCornerWidthRight, -0.2),
                (LipThickness, -0.2),
            ],
        }
    }

    /// Applications from the neutral face after which the unit's strongest change is at its
    /// bound: further ones change that variable no more.
    pub fn applications_to_bound(self) -> usize {
        let strongest = self
            .deltas()
            .iter()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .expect("every action unit moves some variable")
            .0;
        let mut state = FaceState::NEUTRAL;
        (1..)
            .find(|_| {
                state.apply(self);
                state.get(strongest).abs() >= FACE_BOUND
            })
            .expect("a nonzero change reaches the bound")
    }
}

impl FaceState {
    /// Applies one action unit: its deltas are added and each variable stops at its bound.
    pub fn apply(&mut self, unit: ActionUnit) {
        for &(variable, delta) in unit.deltas() {
            self.shift(variable, delta);
        }
    }
}

/// One of the robot face's 15 discrete actions: index 0 does nothing, index `1 + i` applies
/// [`ActionUnit::ALL`]`[i]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaceAction {
    NoOp,
    Unit(ActionUnit),
}

impl FaceAction {
    /// Every action, in index order.
    pub const ALL: [FaceAction; 15] = {
        let mut all = [FaceAction::NoOp; 15];
        let mut i = 0;
        while i < ActionUnit::ALL.len() {
            all[i + 1] = FaceAction::Unit(ActionUnit::ALL[i]);
            i += 1;
        }
        all
    };

    /// The action of environment index `index`, `None` past the last.
    pub fn from_index(index: usize) -> Option<FaceAction> {
        Self::ALL.get(index).copied()
    }

    /// The environment index of this action.
    pub fn index(self) -> usize {
        match self {
            FaceAction::NoOp => 0,
            FaceAction::Unit(unit) => 1 + unit as usize,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            FaceAction::NoOp => "NoOp",
            FaceAction::Unit(unit) => unit.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_index_no_op_then_the_units_in_order() {
        assert_eq!(FaceAction::from_index(0), Some(FaceAction::NoOp));
        for (i, unit) in ActionUnit::ALL.into_iter().enumerate() {
            let action = FaceAction::Unit(unit);
            assert_eq!(action.index(), i + 1);
            assert_eq!(FaceAction::from_index(i + 1), Some(action));
        }
        assert_eq!(FaceAction::from_index(15), None);
    }

    #[test]
    fn every_unit_reaches_its_bound_in_two_or_three_applications() {
        for unit in ActionUnit::ALL {
            let applications = unit.applications_to_bound();
            assert!((2..=3).contains(&applications), "{unit:?}: {applications}");
        }
    }
}
