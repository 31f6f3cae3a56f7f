//! A full run's units as planned before anything runs: each unit's id (as the experiment's
//! [`UnitStore`](super::units::UnitStore) names it), the units it needs, and its estimated wall
//! time, so that work can be cut into stretches, stopped within a time budget and followed.

use serde::Serialize;

/// The longest a unit should take: a three-hour working stretch holds one with room to spare.
pub const STRETCH_SECONDS: f64 = 90.0 * 60.0;

/// One unit of an experiment's work, planned.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannedUnit {
    pub id: String,
    /// What the unit computes: its row of the estimates table (docs/long-runs.md).
    pub kind: &'static str,
    /// The units whose results it uses, listed before it.
    pub needs: Vec<String>,
    /// Estimated wall seconds on two cores, beside the trainings the experiment runs with it.
    pub estimate_seconds: f64,
    /// For a training longer than a stretch that checkpoints every Learner epoch: its slices.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slices: Option<Slices>,
    /// Why a unit longer than a stretch is one piece anyway.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A training cut into slices of whole Learner epochs, each at most a stretch: a process runs
/// the slices its time allows, and the next one continues from the last checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Slices {
    /// The Learner's directory, relative to the output directory: its checkpoints say how many
    /// epochs are done.
    pub learner_dir: String,
    pub epochs: usize,
    /// The epoch each slice ends after; the last is `epochs`.
    pub ends: Vec<usize>,
    pub seconds_per_epoch: f64,
}

impl PlannedUnit {
    /// Unit `id` of `kind`, needing `needs`, estimated at `estimate_seconds`.
    pub fn new(
        id: impl Into<String>,
        kind: &'static str,
        needs: Vec<String>,
        estimate_seconds: f64,
    ) -> Self {
        Self {
            id: id.into(),
            kind,
            needs,
            // A tenth of a second: estimates are no more precise than that.
            estimate_seconds: (estimate_seconds * 10.0).round() / 10.0,
            slices: None,
            note: None,
        }
    }

    /// This unit as a training of `epochs` checkpointed Learner epochs in `learner_dir`: cut
    /// into slices when it is longer than a stretch.
    pub fn in_epochs(mut self, learner_dir: String, epochs: usize) -> Self {
        if self.estimate_seconds <= STRETCH_SECONDS || epochs <= 1 {
            return self;
        }
        let seconds_per_epoch = self.estimate_seconds / epochs as f64;
        let per_slice = ((STRETCH_SECONDS / seconds_per_epoch).floor() as usize).max(1);
        let mut ends: Vec<usize> = (1..)
            .map(|k| k * per_slice)
            .take_while(|&end| end < epochs)
            .collect();
        ends.push(epochs);
        self.slices = Some(Slices {
            learner_dir,
            epochs,
            ends,
            seconds_per_epoch,
        });
        self
    }

    /// This unit, saying `why` it stays one piece if it is longer than a stretch.
    pub fn whole(mut self, why: &str) -> Self {
        if self.estimate_seconds > STRETCH_SECONDS {
            self.note = Some(format!(
                "longer than a stretch (about {:.1} h) and one piece: {why}",
                self.estimate_seconds / 3600.0
            ));
        }
        self
    }

    /// The estimate of what is left once `done_epochs` of its epochs are checkpointed.
    pub fn seconds_left(&self, done_epochs: usize) -> f64 {
        match &self.slices {
            Some(slices) => {
                slices.epochs.saturating_sub(done_epochs) as f64 * slices.seconds_per_epoch
            }
            None => self.estimate_seconds,
        }
    }
}

impl Slices {
    /// The slice that follows `done_epochs` finished epochs: the epoch it ends after and its
    /// estimate. `None` once every epoch is done.
    pub fn next(&self, done_epochs: usize) -> Option<(usize, f64)> {
        let end = *self.ends.iter().find(|&&end| end > done_epochs)?;
        Some((end, (end - done_epochs) as f64 * self.seconds_per_epoch))
    }
}

/// Asserts that the units recorded under `dir` (each `<id>.json`) are exactly `planned`, and
/// that every unit's needs are planned before it.
#[cfg(test)]
pub(crate) fn assert_recorded_units_are_planned(dir: &std::path::Path, planned: &[PlannedUnit]) {
    let mut recorded: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|entry| {
            let name = entry.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".json").map(String::from)
        })
        .collect();
    recorded.sort();
    let mut ids: Vec<String> = planned.iter().map(|unit| unit.id.clone()).collect();
    ids.sort();
    assert_eq!(recorded, ids, "the units recorded are the units planned");
    for (index, unit) in planned.iter().enumerate() {
        for need in &unit.needs {
            assert!(
                planned[..index].iter().any(|before| &before.id == need),
                "{} needs {need}, which is not planned before it",
                unit.id
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_training_is_cut_into_slices_of_at_most_a_stretch() {
        let short = PlannedUnit::new("a", "kind", vec![], 600.0).in_epochs("l".into(), 10);
        assert_eq!(short.slices, None, "a short training is one piece");
        // 50 epochs of 194 s: 27 epochs fit a stretch of 5400 s.
        let long = PlannedUnit::new("b", "kind", vec![], 50.0 * 194.0).in_epochs("l".into(), 50);
        let slices = long.slices.clone().unwrap();
        assert_eq!(slices.ends, [27, 50]);
        assert_eq!(slices.next(0), Some((27, 27.0 * 194.0)));
        assert_eq!(slices.next(30).map(|(end, _)| end), Some(50));
        assert_eq!(slices.next(50), None);
        assert!((long.seconds_left(30) - 20.0 * 194.0).abs() < 1e-6);
        assert!(long.note.is_none());
    }

    #[test]
    fn a_long_unit_that_cannot_be_cut_says_why() {
        let long = PlannedUnit::new("a", "kind", vec![], 13.0 * 3600.0).whole("no checkpoints");
        assert!(long.note.unwrap().contains("13.0 h"));
        let short = PlannedUnit::new("b", "kind", vec![], 60.0).whole("no checkpoints");
        assert!(short.note.is_none());
    }
}
