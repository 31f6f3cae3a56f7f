//! A chapter's run at the dissertation's scale, unit by unit: its pin, its planned units and
//! this stretch's time budget, which the experiment's [`UnitStore`](super::units::UnitStore)
//! consults before it starts a unit and when it takes a finished one.

use super::budget::Budget;
use super::pin::{Pin, PinnedCode, Stale};
use super::plan::{PlannedUnit, Slices};
use crate::io::provenance::Provenance;
use crate::train::learner::TrainingPlan;
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::sync::Arc;

/// What the units of one process of a full run go by.
pub struct FullRun {
    pinned: PinnedCode,
    plan: BTreeMap<String, PlannedUnit>,
    budget: Option<Budget>,
    keep_stale: bool,
}

impl FullRun {
    /// The full run of the chapter pinned by `pin`, made of `planned`, within `budget` if one is
    /// given. With `keep_stale`, stale units are taken as finished (assembling with
    /// `--allow-mixed`, or running from uncommitted code, whose units would be no less stale);
    /// otherwise they run again.
    pub fn new(
        pin: &Pin,
        planned: Vec<PlannedUnit>,
        budget: Option<Budget>,
        keep_stale: bool,
    ) -> Self {
        Self {
            pinned: PinnedCode::of_this_build(&pin.commit),
            plan: planned
                .into_iter()
                .map(|unit| (unit.id.clone(), unit))
                .collect(),
            budget,
            keep_stale,
        }
    }

    /// The pinned commit.
    pub fn pin_commit(&self) -> &str {
        self.pinned.commit()
    }

    /// The stretch's budget, if it has one.
    pub fn budget(&self) -> Option<&Budget> {
        self.budget.as_ref()
    }

    /// Lets unit `id` start, if the budget allows it (a sliced training asks before each slice
    /// instead, [`train_in_slices`]). A unit the plan does not list is an error: its time is
    /// unknown, and the plan would no longer say what the run does.
    pub fn admit(&self, id: &str) -> Result<()> {
        let unit = self.plan.get(id).ok_or_else(|| {
            Error::Config(format!(
                "unit {id} is not in this experiment's plan (`--full --plan` lists it)"
            ))
        })?;
        match (&self.budget, &unit.slices) {
            (Some(budget), None) => budget.admit(id, unit.estimate_seconds),
            _ => Ok(()),
        }
    }

    /// Notes that unit `id` finished.
    pub fn finished(&self, id: &str) {
        if let Some(budget) = &self.budget {
            budget.finished(id);
        }
    }

    /// Why a unit that ran from `provenance` is stale against the pin, if it is.
    pub fn stale(&self, provenance: &Provenance) -> Option<Stale> {
        self.pinned.stale(provenance)
    }

    /// Why a unit that ran from `provenance` does not count as finished in this run: it is
    /// stale, and stale units run again here.
    pub fn rerun_because(&self, provenance: &Provenance) -> Option<Stale> {
        self.stale(provenance).filter(|_| !self.keep_stale)
    }

    /// Unit `id`'s slices, to train within the budget ([`train_in_slices`]): `None` for a unit
    /// in one piece, or a run without a budget, which trains it to its end.
    pub fn slices(self: &Arc<Self>, id: &str) -> Option<UnitSlices> {
        self.budget.as_ref()?;
        let slices = self.plan.get(id)?.slices.clone()?;
        Some(UnitSlices {
            id: id.to_string(),
            slices,
            full: self.clone(),
        })
    }
}

/// A unit's training in slices of Learner epochs, each let run by the stretch's budget.
#[derive(Clone)]
pub struct UnitSlices {
    id: String,
    slices: Slices,
    full: Arc<FullRun>,
}

/// Trains with `plan`, slice by slice when `slices` are given: before each, the budget must let
/// the slice's estimate run, and `train(plan, stop_after)` trains up to epoch `stop_after`
/// (`None`: to the end), returning `None` when it stopped there with a checkpoint. The next
/// slice resumes from it, so the network is the one an uncut training ends with.
pub fn train_in_slices<M>(
    slices: Option<&UnitSlices>,
    plan: &TrainingPlan,
    train: impl Fn(&TrainingPlan, Option<usize>) -> Result<Option<M>>,
) -> Result<M> {
    let unfinished = || Error::Model("a training without slices stopped before its end".into());
    let Some(sliced) = slices else {
        return train(plan, None)?.ok_or_else(unfinished);
    };
    let budget = sliced.full.budget().ok_or_else(unfinished)?;
    let epochs = sliced.slices.epochs;
    let mut plan = plan.clone();
    loop {
        let (end, seconds) = sliced
            .slices
            .next(plan.starting_epoch())
            .unwrap_or((epochs, 0.0));
        budget.admit(&sliced.id, seconds)?;
        if let Some(trained) = train(&plan, (end < epochs).then_some(end))? {
            return Ok(trained);
        }
        println!("unit {}: {end} of {epochs} epochs checkpointed", sliced.id);
        plan.resume = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::learner::Dashboard;
    use std::cell::RefCell;

    fn pin() -> Pin {
        Pin {
            experiment: "pvo".into(),
            commit: Provenance::of_this_build().commit.unwrap(),
            settings_hash: String::new(),
            settings: serde_json::json!({}),
        }
    }

    #[test]
    fn a_sliced_training_stops_at_the_slice_the_budget_cannot_hold() {
        let dir = tempfile::tempdir().unwrap();
        // Slices of 3 epochs estimated at 0.1 s each, within a budget of 0.6 s.
        let mut unit = PlannedUnit::new("values", "value network", vec![], 1.0);
        unit.slices = Some(Slices {
            learner_dir: "learner".into(),
            epochs: 10,
            ends: vec![3, 6, 9, 10],
            seconds_per_epoch: 0.1,
        });
        let full = Arc::new(FullRun::new(
            &pin(),
            vec![unit],
            Some(Budget::minutes(0.01)),
            false,
        ));
        let plan = TrainingPlan {
            dir: dir.path().to_path_buf(),
            epochs: 1,
            dashboard: Dashboard::Silent,
            checkpoints: true,
            resume: true,
        };
        let asked = RefCell::new(Vec::new());
        // A training that takes 0.4 s a slice and "checkpoints" the epoch it stops after.
        let train = |plan: &TrainingPlan, stop: Option<usize>| {
            asked.borrow_mut().push((plan.starting_epoch(), stop));
            std::thread::sleep(std::time::Duration::from_millis(400));
            let checkpoints = dir.path().join("checkpoint");
            std::fs::create_dir_all(&checkpoints).unwrap();
            let epoch = stop.unwrap_or(10);
            for part in ["model", "optim"] {
                std::fs::write(checkpoints.join(format!("{part}-{epoch}.bpk")), "").unwrap();
            }
            Ok(stop.is_none().then_some("trained"))
        };
        let outcome = train_in_slices(full.slices("values").as_ref(), &plan, train);
        // The first slice (0.3 s) fits; at 0.4 s the second (0.3 s) would end past 0.6 s.
        assert!(
            matches!(outcome, Err(Error::OutOfBudget { .. })),
            "{outcome:?}"
        );
        assert_eq!(*asked.borrow(), [(0, Some(3))]);
        let budget = full.budget().unwrap();
        assert_eq!(budget.refused().map(|(id, _)| id), Some("values".into()));
        // A later process continues after the checkpointed epoch 3.
        let later = Arc::new(FullRun::new(
            &pin(),
            full.plan.values().cloned().collect(),
            Some(Budget::minutes(60.0)),
            false,
        ));
        asked.borrow_mut().clear();
        let trained = train_in_slices(later.slices("values").as_ref(), &plan, train).unwrap();
        assert_eq!(trained, "trained");
        assert_eq!(*asked.borrow(), [(3, Some(6)), (6, Some(9)), (9, None)]);
        // Without a budget there are no slices: the training runs to its end in one piece.
        let whole = Arc::new(FullRun::new(&pin(), vec![], None, false));
        assert!(whole.slices("values").is_none());
    }

    #[test]
    fn a_unit_the_plan_does_not_list_is_refused() {
        let full = FullRun::new(&pin(), vec![], None, false);
        let error = full.admit("unplanned").unwrap_err().to_string();
        assert!(
            error.contains("unplanned") && error.contains("--plan"),
            "{error}"
        );
    }
}
