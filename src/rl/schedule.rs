//! Linear annealing, used for DQN's exploration rate.

use serde::{Deserialize, Serialize};

/// Goes from `start` to `end` over the first `fraction` of training, then stays at `end`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSchedule {
    pub start: f64,
    pub end: f64,
    /// Share of the total steps over which the value anneals (0 means `end` from the start).
    pub fraction: f64,
}

impl LinearSchedule {
    /// The value after `step` of `total` steps.
    pub fn value(&self, step: usize, total: usize) -> f64 {
        let horizon = self.fraction * total as f64;
        if horizon <= 0.0 {
            return self.end;
        }
        let progress = (step as f64 / horizon).min(1.0);
        self.start + (self.end - self.start) * progress
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anneals_then_holds() {
        let s = LinearSchedule {
            start: 1.0,
            end: 0.1,
            fraction: 0.5,
        };
        assert_eq!(s.value(0, 100), 1.0);
        assert!((s.value(25, 100) - 0.55).abs() < 1e-12);
        assert!((s.value(50, 100) - 0.1).abs() < 1e-12);
        assert!((s.value(99, 100) - 0.1).abs() < 1e-12);
        let flat = LinearSchedule { fraction: 0.0, ..s };
        assert_eq!(flat.value(0, 100), 0.1);
    }
}
