//! Chapter 6's RL experiment on unseen mazes (as Fig. 23): sparse-reward DQN against PVO value
//! and PVO shaping, one unseen maze per seed, with values learned from the A* expert; then
//! shaping again with values learned from the sub-optimal expert (robustness).

use super::statistics::seed_entries;
use super::{Report, final_returns, mean_curve, parallel_map, success_curve};
use crate::Result;
use crate::evaluation::{CurvePoint, mean};
use crate::plot::{Curve, learning_curves};
use crate::pvo::{MazeRlConfig, PvoRlMethod, maze_rl_run};
use burn::prelude::*;
use perceptual_goals_models::ValueNetwork;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use std::path::Path;

/// What the RL comparison runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvoRlExperiment {
    pub maze: MazeRlConfig,
    /// Runs per method, seed `i` on unseen level `i`.
    pub seeds: usize,
}

/// One run's learning curve: greedy return (negative step cost) at each evaluation.
type Run = Vec<CurvePoint>;

/// The value networks a comparison uses: from the A* expert, and optionally from the
/// sub-optimal one.
pub struct RlValues<'a> {
    pub optimal: &'a ValueNetwork,
    pub suboptimal: Option<&'a ValueNetwork>,
}

/// Runs every method (and shaping with the sub-optimal values), draws success and return
/// curves into `out/pvo/`, and returns the summary's `rl` and `rl_suboptimal` objects.
/// Run `i` of a method plays unseen level `i` with seed `first_seed + i`; `workers` runs train
/// at once.
pub fn run(
    experiment: &PvoRlExperiment,
    values: &RlValues,
    first_seed: u64,
    workers: usize,
    out: &Path,
    device: &Device,
    report: &mut Report,
) -> Result<Value> {
    let mut jobs: Vec<(&str, PvoRlMethod, Option<&ValueNetwork>)> = vec![
        ("sparse", PvoRlMethod::Sparse, None),
        ("value", PvoRlMethod::Value, Some(values.optimal)),
        ("shaping", PvoRlMethod::Shaping, Some(values.optimal)),
    ];
    if let Some(suboptimal) = values.suboptimal {
        jobs.push(("shaping_suboptimal", PvoRlMethod::Shaping, Some(suboptimal)));
    }
    let runs_to_make: Vec<(usize, u64)> = (0..jobs.len())
        .flat_map(|job| (0..experiment.seeds as u64).map(move |level| (job, level)))
        .collect();
    let finished = parallel_map(&runs_to_make, workers, |&(job, level)| {
        let (_, method, value) = jobs[job];
        let seed = first_seed + level;
        let outcome = maze_rl_run(
            &experiment.maze,
            method,
            value,
            level,
            seed,
            device,
            &mut (),
        )?;
        Ok(outcome
            .evaluations
            .iter()
            .map(|p| p.curve_point())
            .collect::<Run>())
    })?;
    let runs_of = |name: &str| -> Vec<Run> {
        runs_to_make
            .iter()
            .zip(&finished)
            .filter(|((job, _), _)| jobs[*job].0 == name)
            .map(|(_, run)| run.clone())
            .collect()
    };
    let maze = &experiment.maze;
    let successes = |runs: &[Run]| -> Vec<Run> {
        let reached = |r: f64| f64::from(u8::from(maze.reached_goal(r)));
        runs.iter().map(|run| success_curve(run, reached)).collect()
    };
    let mut rl = serde_json::Map::new();
    let mut rows = Vec::new();
    let mut sparse_returns = Vec::new();
    let (mut success_curves, mut return_curves) = (Vec::new(), Vec::new());
    for name in ["sparse", "value", "shaping"] {
        let runs = runs_of(name);
        let success = mean_curve(&successes(&runs));
        let returns = mean_curve(&runs);
        if name == "sparse" {
            sparse_returns = returns.clone();
        }
        let (steps_to_90, final_success, final_return) = (
            steps_to(&success, 0.9),
            success.last().map(|p| p.1),
            returns.last().map(|p| p.1),
        );
        let shown =
            |v: Option<f64>, digits: usize| v.map_or("never".into(), |v| format!("{v:.digits$}"));
        rows.push(vec![
            name.to_string(),
            shown(steps_to_90, 0),
            shown(final_success, 2),
            shown(final_return, 1),
        ]);
        let mut entry = serde_json::Map::from_iter([
            ("steps_to_90".to_string(), json!(steps_to_90)),
            ("final_success".to_string(), json!(final_success)),
            ("final_return".to_string(), json!(final_return)),
        ]);
        entry.extend(seed_entries("final_return", &final_returns(&runs)));
        rl.insert(name.into(), Value::Object(entry));
        success_curves.push(Curve {
            label: name.into(),
            points: success,
        });
        return_curves.push(Curve {
            label: name.into(),
            points: returns,
        });
    }
    let title = format!(
        "DQN on unseen {}x{} {:?} mazes",
        maze.size, maze.size, maze.family
    );
    learning_curves(
        &out.join("pvo/rl_success.png"),
        &title,
        "environment steps",
        "greedy success rate",
        &success_curves,
        &[],
    )?;
    learning_curves(
        &out.join("pvo/rl_return.png"),
        &title,
        "environment steps",
        "greedy return (step cost 1)",
        &return_curves,
        &[],
    )?;
    report.heading(3, "DQN with PVO values on unseen mazes (Fig. 23)");
    report.paragraph(&format!(
        "{} seeds per method, each on its own unseen level, {} environment steps; the sparse \
         reward is +1 at the goal, evaluation counts a step cost of 1 (a greedy episode that \
         misses the goal returns -{}).",
        experiment.seeds, maze.dqn.total_env_steps, maze.max_steps
    ));
    report.table(
        &[
            "DQN",
            "env steps to 90% success",
            "final success",
            "final return",
        ],
        &rows,
    );
    report.figure(
        "Greedy success rate on unseen mazes (as Fig. 23 on CoinRun)",
        "pvo/rl_success.png",
    );
    report.figure(
        "Greedy return on unseen mazes (as Fig. 23 on CoinRun)",
        "pvo/rl_return.png",
    );
    let suboptimal = values.suboptimal.map(|_| {
        let shaping_runs = runs_of("shaping_suboptimal");
        (sparse_returns, mean_curve(&shaping_runs), shaping_runs)
    });
    let rl_suboptimal = match suboptimal {
        None => Value::Null,
        Some((sparse, shaping, shaping_runs)) => {
            learning_curves(
                &out.join("pvo/rl_suboptimal_return.png"),
                &format!("{title}, values from the sub-optimal expert"),
                "environment steps",
                "greedy return (step cost 1)",
                &[
                    Curve {
                        label: "sparse".into(),
                        points: sparse.clone(),
                    },
                    Curve {
                        label: "shaping (sub-optimal expert)".into(),
                        points: shaping.clone(),
                    },
                ],
                &[],
            )?;
            report.figure(
                "PVO shaping with values learned from the sub-optimal expert (as Fig. 23)",
                "pvo/rl_suboptimal_return.png",
            );
            let entry = |curve: &[(f64, f64, f64)], runs: &[Run]| {
                let mut entry = serde_json::Map::from_iter([
                    ("final_return".to_string(), json!(curve.last().map(|p| p.1))),
                    ("mean_return".to_string(), json!(mean_of(curve))),
                ]);
                entry.extend(seed_entries("final_return", &final_returns(runs)));
                Value::Object(entry)
            };
            json!({
                "sparse": entry(&sparse, &runs_of("sparse")),
                "shaping": entry(&shaping, &shaping_runs),
            })
        }
    };
    Ok(json!({ "rl": rl, "rl_suboptimal": rl_suboptimal }))
}

/// The first evaluation step at which a mean curve reaches `level`, `None` if it never does.
fn steps_to(curve: &[(f64, f64, f64)], level: f64) -> Option<f64> {
    curve.iter().find(|p| p.1 >= level).map(|p| p.0)
}

/// The mean of a curve over its evaluations: the area under it, per evaluation.
fn mean_of(curve: &[(f64, f64, f64)]) -> f64 {
    mean(&curve.iter().map(|p| p.1).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_to_finds_the_first_evaluation_at_the_level() {
        let curve = [(0.0, 0.2, 0.0), (10.0, 0.95, 0.0), (20.0, 0.8, 0.0)];
        assert_eq!(steps_to(&curve, 0.9), Some(10.0));
        assert_eq!(steps_to(&curve, 0.99), None);
    }
}
