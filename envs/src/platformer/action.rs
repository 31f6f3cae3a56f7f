//! The seven actions, in CoinRun's order.

/// What the agent does for one tick. `Down` falls faster in the air and does nothing on the
/// ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    NoOp,
    Right,
    Left,
    Jump,
    RightJump,
    LeftJump,
    Down,
}

impl Action {
    /// Every action, indexed by its number.
    pub const ALL: [Action; 7] = [
        Action::NoOp,
        Action::Right,
        Action::Left,
        Action::Jump,
        Action::RightJump,
        Action::LeftJump,
        Action::Down,
    ];

    /// The action numbered `index`, `None` past the last.
    pub fn from_index(index: usize) -> Option<Action> {
        Self::ALL.get(index).copied()
    }

    /// The action's number in the environment's action space.
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            Action::NoOp => "noop",
            Action::Right => "right",
            Action::Left => "left",
            Action::Jump => "jump",
            Action::RightJump => "right-jump",
            Action::LeftJump => "left-jump",
            Action::Down => "down",
        }
    }

    /// The direction of the run the action asks for: 1 right, -1 left, 0 none.
    pub fn run_direction(self) -> f64 {
        match self {
            Action::Right | Action::RightJump => 1.0,
            Action::Left | Action::LeftJump => -1.0,
            Action::NoOp | Action::Jump | Action::Down => 0.0,
        }
    }

    pub fn jumps(self) -> bool {
        matches!(self, Action::Jump | Action::RightJump | Action::LeftJump)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_are_numbered_in_order_and_back() {
        for (i, action) in Action::ALL.into_iter().enumerate() {
            assert_eq!(action.index(), i);
            assert_eq!(Action::from_index(i), Some(action));
        }
        assert_eq!(Action::from_index(7), None);
    }
}
