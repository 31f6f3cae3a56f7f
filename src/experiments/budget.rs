//! A time budget for one stretch of a full run: a unit (or a training's next slice) starts only
//! if its estimate ends within the budget, and once one is refused none starts after it, so the
//! process stops cleanly between units, every finished one recorded.

use crate::{Error, Result};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The end of a stretch, and what happened within it.
pub struct Budget {
    deadline: Instant,
    closed: AtomicBool,
    /// The first unit refused, with its estimate in seconds.
    refused: Mutex<Option<(String, f64)>>,
    /// The units finished within the budget, in the order they finished.
    finished: Mutex<Vec<String>>,
}

impl Budget {
    /// A budget of `minutes` from now.
    pub fn minutes(minutes: f64) -> Self {
        Self {
            deadline: Instant::now() + Duration::from_secs_f64(minutes.max(0.0) * 60.0),
            closed: AtomicBool::new(false),
            refused: Mutex::new(None),
            finished: Mutex::new(Vec::new()),
        }
    }

    /// Lets unit `id`, estimated at `seconds`, start if it ends within the budget and no unit
    /// was refused before it; otherwise refuses it ([`Error::OutOfBudget`]) and every unit
    /// after it.
    pub fn admit(&self, id: &str, seconds: f64) -> Result<()> {
        let ends = Instant::now() + Duration::from_secs_f64(seconds.max(0.0));
        if !self.closed.load(Ordering::SeqCst) && ends <= self.deadline {
            return Ok(());
        }
        self.closed.store(true, Ordering::SeqCst);
        let mut refused = self.refused.lock().expect("no admission panicked");
        refused.get_or_insert_with(|| (id.to_string(), seconds));
        Err(Error::OutOfBudget {
            unit: id.to_string(),
        })
    }

    /// Notes that unit `id` finished.
    pub fn finished(&self, id: &str) {
        self.finished
            .lock()
            .expect("no record panicked")
            .push(id.to_string());
    }

    /// The units finished within the budget.
    pub fn finished_units(&self) -> Vec<String> {
        self.finished.lock().expect("no record panicked").clone()
    }

    /// The first unit refused and its estimate in seconds, if one was.
    pub fn refused(&self) -> Option<(String, f64)> {
        self.refused.lock().expect("no admission panicked").clone()
    }

    /// Minutes left before the deadline (0 once it has passed).
    pub fn minutes_left(&self) -> f64 {
        self.deadline
            .saturating_duration_since(Instant::now())
            .as_secs_f64()
            / 60.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_that_would_end_past_the_budget_closes_it() {
        let budget = Budget::minutes(1.0);
        budget.admit("short", 10.0).unwrap();
        budget.finished("short");
        let refused = budget.admit("long", 120.0).unwrap_err();
        assert!(matches!(refused, Error::OutOfBudget { ref unit } if unit == "long"));
        // A shorter unit after a refused one does not start either.
        assert!(budget.admit("short again", 1.0).is_err());
        assert_eq!(budget.refused(), Some(("long".into(), 120.0)));
        assert_eq!(budget.finished_units(), ["short"]);
        assert!(budget.minutes_left() <= 1.0);
        assert!(Budget::minutes(0.0).admit("any", 0.5).is_err());
    }
}
