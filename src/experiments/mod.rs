//! The dissertation's experiments, regenerated: each writes figures (PNG), a Markdown report
//! section and the figures its issue names into a summary (`null` where a figure was not reached).

pub mod cdpr;
mod claims;
pub mod ilpo;
mod parallel;
pub mod platformer;
pub mod platformer_pvo;
pub mod prf;
pub mod pvo;
pub mod pvo_rl;
mod report;
pub mod statistics;

pub use claims::{Claim, check_claims, write_claims};
pub use parallel::parallel_map;
pub use report::Report;

use crate::evaluation::CurvePoint;
use crate::learner::{Dashboard, TrainingPlan};
use std::path::Path;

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
/// half-width of a normal 95% confidence band.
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
            let n = values.len() as f64;
            let mean = values.iter().sum::<f64>() / n;
            let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
            (first[i].env_steps as f64, mean, 1.96 * (var / n).sqrt())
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
            (curve[0].2 - 1.96).abs() < 1e-9,
            "std 1.414 / sqrt 2 = 1 -> 1.96"
        );
        assert_eq!((curve[1].1, curve[1].2), (10.0, 0.0));
    }
}
