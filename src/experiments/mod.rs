//! The dissertation's experiments, regenerated: each writes figures (PNG), a Markdown report
//! section and the figures its issue names into a summary (`null` where a figure was not reached).

pub mod budget;
pub mod cdpr;
mod claims;
mod estimates;
pub mod full_run;
pub mod ilpo;
mod parallel;
pub mod pin;
pub mod plan;
pub mod platformer;
pub mod prf;
pub mod pvo;
mod readme_table;
mod report;
pub mod split;
mod summaries;
pub mod unit_record;
pub mod units;

pub use claims::{CLAIMS_RULE, Claim, Verdict, check_claims, claims_table, write_claims};
pub use parallel::parallel_map;
pub use readme_table::readme_table;
pub use report::Report;
pub use summaries::Summaries;

use crate::rl::evaluation::CurvePoint;
use crate::stats::named_seed_figures;
use crate::stats::statistics::{mean, t_half_width};
use crate::train::learner::{Dashboard, TrainingPlan};
use burn::prelude::Device;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What an experiment writes to and computes on: its output directory, the device, and the
/// report its section goes into. Trainings that run side by side each get a context of their
/// own ([`RunContext::new`] with the same directory and device), whose report is appended in a
/// fixed order afterwards, so the report does not depend on which finished first.
pub struct RunContext<'a> {
    pub out: &'a Path,
    pub device: &'a Device,
    pub report: Report,
    /// Whether the experiment continues a run in `out`, keeping the units of work it finished
    /// ([`units::UnitStore`]).
    pub resume: bool,
    /// The full run, unit by unit, this run is a stretch of: its pin and time budget.
    pub full: Option<std::sync::Arc<full_run::FullRun>>,
    /// The slices the training about to run in this context may be cut into by the budget
    /// ([`full_run::train_in_slices`]).
    pub slices: Option<full_run::UnitSlices>,
}

impl<'a> RunContext<'a> {
    /// A context writing under `out`, computing on `device`, with an empty report.
    pub fn new(out: &'a Path, device: &'a Device) -> Self {
        Self {
            out,
            device,
            report: Report::default(),
            resume: false,
            full: None,
            slices: None,
        }
    }

    /// The directory, the device and the report, to use side by side.
    pub fn parts(&mut self) -> (&'a Path, &'a Device, &mut Report) {
        (self.out, self.device, &mut self.report)
    }
}

/// A DQN comparison's figures for one method: the mean curve's last and average points, and
/// each seed's final return with their interval (`final_return_per_seed`, `final_return_ci`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ReturnFigures {
    pub final_return: Option<f64>,
    /// The mean of the mean return curve over its evaluations: the area under it.
    pub mean_return: f64,
    #[serde(flatten)]
    pub seeds: FinalReturnSeeds,
}

named_seed_figures!(
    /// Each seed's final greedy return.
    FinalReturnSeeds { final_return }
);

named_seed_figures!(
    /// Each seed's final greedy success rate.
    SuccessSeeds { success }
);

impl ReturnFigures {
    /// The figures of `runs`, learning curves that share their evaluation steps.
    pub fn of(runs: &[Vec<CurvePoint>]) -> Self {
        let curve = mean_curve(runs);
        Self {
            final_return: curve.last().map(|p| p.1),
            mean_return: mean(&curve.iter().map(|p| p.1).collect::<Vec<_>>()),
            seeds: FinalReturnSeeds {
                final_return: final_returns(runs),
            },
        }
    }
}

/// A one-epoch Learner plan in `dir` with text progress and no checkpoints: the experiments'
/// supervised trainings draw their samples up front, so one epoch is the whole run.
fn one_epoch_plan(dir: &Path) -> TrainingPlan {
    TrainingPlan {
        dir: dir.to_path_buf(),
        epochs: 1,
        dashboard: Dashboard::Text,
        checkpoints: false,
        resume: false,
    }
}

/// A Learner plan in `dir` with text progress that checkpoints every epoch and, with `resume`,
/// continues after the last one checkpointed: for trainings long enough to be interrupted.
fn resumable_plan(dir: &Path, resume: bool) -> TrainingPlan {
    TrainingPlan {
        checkpoints: true,
        resume,
        ..one_epoch_plan(dir)
    }
}

/// `run` with each greedy return replaced by `success_of(return)`, 1 or 0: a success-rate curve
/// once averaged over runs.
pub fn success_curve(run: &[CurvePoint], success_of: impl Fn(f64) -> f64) -> Vec<CurvePoint> {
    run.iter()
        .map(|p| CurvePoint {
            eval_return_mean: success_of(p.eval_return_mean),
            ..p.clone()
        })
        .collect()
}

/// Mean over runs at each evaluation point (runs share their evaluation steps), with the
/// half-width of a Student-t 95% confidence band.
pub fn mean_curve(runs: &[Vec<CurvePoint>]) -> Vec<(f64, f64, f64)> {
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    (0..first.len())
        .map(|i| {
            let values: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.get(i))
                .map(|p| p.eval_return_mean)
                .collect();
            (
                first[i].env_steps as f64,
                mean(&values),
                t_half_width(&values),
            )
        })
        .collect()
}

/// Mean return of the last point of each run (runs share their evaluation steps).
pub fn final_mean(runs: &[Vec<CurvePoint>]) -> Option<f64> {
    mean_curve(runs).last().map(|p| p.1)
}

/// The return of the last point of each run: one value per seed, for intervals.
pub fn final_returns(runs: &[Vec<CurvePoint>]) -> Vec<f64> {
    runs.iter()
        .filter_map(|run| run.last().map(|p| p.eval_return_mean))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_curve_averages_runs_pointwise() {
        let run = |a: f64, b: f64| {
            vec![
                CurvePoint {
                    env_steps: 0,
                    eval_return_mean: a,
                    eval_return_std: 0.0,
                },
                CurvePoint {
                    env_steps: 50,
                    eval_return_mean: b,
                    eval_return_std: 0.0,
                },
            ]
        };
        let curve = mean_curve(&[run(1.0, 10.0), run(3.0, 10.0)]);
        assert_eq!(curve[0].0, 0.0);
        assert!((curve[0].1 - 2.0).abs() < 1e-12);
        assert!(
            (curve[0].2 - 12.706_204_736).abs() < 1e-6,
            "s 1.414 / sqrt 2 = 1 -> t(0.975, 1 df) = 12.706"
        );
        assert_eq!((curve[1].1, curve[1].2), (10.0, 0.0));
    }
}
