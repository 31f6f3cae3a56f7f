//! Chapter 6's RL experiment on unseen mazes (as Fig. 23): sparse-reward DQN against PVO value
//! and PVO shaping, one unseen maze per seed, with values learned from the A* expert; then
//! shaping again with values learned from the sub-optimal expert (robustness).

use super::maze_rl::{MazeLevel, MazeRlConfig, maze_rl_lockstep, maze_rl_run};
use crate::Result;
use crate::experiments::FinalReturnSeeds;
use crate::experiments::estimates;
use crate::experiments::plan::PlannedUnit;
use crate::experiments::units::UnitStore;
use crate::experiments::{
    ReturnFigures, RunContext, final_returns, mean_curve, parallel_map, success_curve,
};
use crate::figures::plot::{Curve, learning_curves};
use crate::pvo::PvoRlMethod;
use crate::rl::evaluation::CurvePoint;
use burn::prelude::Device;
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_models::ValueNetwork;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What the RL comparison runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvoRlExperiment {
    pub maze: MazeRlConfig,
    /// Runs per method, seed `i` on unseen level `i` (of the experiment's split).
    pub seeds: usize,
    /// A method's seeds train as one computation ([`crate::dqn::LockstepDqn`]) instead of one
    /// by one. Off by default: on two CPU cores it costs more than one by one
    /// (docs/benchmarks.md, "Lockstep DQN").
    #[serde(default)]
    pub lockstep: bool,
}

/// One run's learning curve: greedy return (negative step cost) at each evaluation.
type Run = Vec<CurvePoint>;

/// One method's figures (`summary.json`'s `pvo.rl.<method>`): means over seeds, and each seed's
/// final return with their 95% interval.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MethodFigures {
    /// Environment steps at which the mean success curve first reaches 90% (`None`: never).
    pub steps_to_90: Option<f64>,
    pub final_success: Option<f64>,
    pub final_return: Option<f64>,
    #[serde(flatten)]
    pub seeds: FinalReturnSeeds,
}

/// Sparse DQN against shaping with the sub-optimal expert's values
/// (`summary.json`'s `pvo.rl_suboptimal`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Robustness {
    pub sparse: ReturnFigures,
    pub shaping: ReturnFigures,
}

/// The RL comparison's figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RlFigures {
    /// Per method: `sparse`, `value`, `shaping`.
    pub rl: BTreeMap<String, MethodFigures>,
    /// `None` when no sub-optimal values were given.
    pub rl_suboptimal: Option<Robustness>,
}

/// The value networks a comparison uses: from the A* expert, and optionally from the
/// sub-optimal one.
pub struct RlValues<'a> {
    pub optimal: &'a ValueNetwork,
    pub suboptimal: Option<&'a ValueNetwork>,
}

/// Where and how the runs of a comparison play: run `i` of a method plays level `i` of
/// `split` with seed `first_seed + i`, `workers` runs training at once.
#[derive(Debug, Clone, Copy)]
pub struct RlRuns {
    pub split: MazeSplit,
    pub first_seed: u64,
    pub workers: usize,
}

/// Runs every method (and shaping with the sub-optimal values) as `plan` says, draws success
/// and return curves into `out/pvo/`, and returns their figures.
pub fn run(
    experiment: &PvoRlExperiment,
    values: &RlValues,
    plan: RlRuns,
    units: &UnitStore,
    ctx: &mut RunContext,
) -> Result<RlFigures> {
    let runs = train_runs(experiment, values, plan, units, ctx.device)?;
    let maze = &experiment.maze;
    let reached = |r: f64| f64::from(u8::from(maze.reached_goal(r)));
    let mut rl = BTreeMap::new();
    let (mut rows, mut success_curves, mut return_curves) = (Vec::new(), Vec::new(), Vec::new());
    for name in ["sparse", "value", "shaping"] {
        let of_method = &runs[name];
        let successes: Vec<Run> = of_method
            .iter()
            .map(|r| success_curve(r, reached))
            .collect();
        let success = mean_curve(&successes);
        let returns = mean_curve(of_method);
        let figures = MethodFigures {
            steps_to_90: steps_to(&success, 0.9),
            final_success: success.last().map(|p| p.1),
            final_return: returns.last().map(|p| p.1),
            seeds: FinalReturnSeeds {
                final_return: final_returns(of_method),
            },
        };
        let shown =
            |v: Option<f64>, digits: usize| v.map_or("never".into(), |v| format!("{v:.digits$}"));
        rows.push(vec![
            name.to_string(),
            shown(figures.steps_to_90, 0),
            shown(figures.final_success, 2),
            shown(figures.final_return, 1),
        ]);
        rl.insert(name.to_string(), figures);
        success_curves.push(Curve {
            label: name.into(),
            points: success,
        });
        return_curves.push(Curve {
            label: name.into(),
            points: returns,
        });
    }
    write_comparison(experiment, &success_curves, &return_curves, &rows, ctx)?;
    let rl_suboptimal = match runs.get("shaping_suboptimal") {
        None => None,
        Some(shaping) => Some(robustness(experiment, &runs["sparse"], shaping, ctx)?),
    };
    Ok(RlFigures { rl, rl_suboptimal })
}

/// The unit of the DQN run of method `name` on unseen level `index` with `seed`.
fn rl_unit(name: &str, index: u64, seed: u64) -> String {
    format!("rl_{name}_level{index}_seed{seed}")
}

/// The DQN runs' units in the order they run, method by method (`sparse`, `value`, `shaping`,
/// `shaping_suboptimal`), each method's needing the value networks `needs(method)` names.
pub fn planned_units(
    experiment: &PvoRlExperiment,
    first_seed: u64,
    needs: &dyn Fn(&str) -> Vec<String>,
) -> Vec<PlannedUnit> {
    let seconds = estimates::maze_dqn(experiment.maze.dqn.total_env_steps);
    ["sparse", "value", "shaping", "shaping_suboptimal"]
        .into_iter()
        .flat_map(|method| {
            (0..experiment.seeds as u64).map(move |index| {
                let id = rl_unit(method, index, first_seed + index);
                PlannedUnit::new(id, "DQN on an unseen maze", needs(method), seconds)
            })
        })
        .collect()
}

/// Every method's runs, by name (`sparse`, `value`, `shaping`, and `shaping_suboptimal` with
/// sub-optimal values), each seed's learning curve in seed order.
fn train_runs(
    experiment: &PvoRlExperiment,
    values: &RlValues,
    plan: RlRuns,
    units: &UnitStore,
    device: &Device,
) -> Result<BTreeMap<&'static str, Vec<Run>>> {
    let mut methods: Vec<(&'static str, PvoRlMethod, Option<&ValueNetwork>)> = vec![
        ("sparse", PvoRlMethod::Sparse, None),
        ("value", PvoRlMethod::Value, Some(values.optimal)),
        ("shaping", PvoRlMethod::Shaping, Some(values.optimal)),
    ];
    if let Some(suboptimal) = values.suboptimal {
        methods.push(("shaping_suboptimal", PvoRlMethod::Shaping, Some(suboptimal)));
    }
    let level = |index| MazeLevel {
        split: plan.split,
        index,
    };
    let indices: Vec<u64> = (0..experiment.seeds as u64).collect();
    let seeds_of = |name: &str| -> Vec<String> {
        indices
            .iter()
            .map(|&index| rl_unit(name, index, plan.first_seed + index))
            .collect()
    };
    let jobs: Vec<(usize, u64)> = if experiment.lockstep {
        (0..methods.len()).map(|method| (method, 0)).collect()
    } else {
        (0..methods.len())
            .flat_map(|method| indices.iter().map(move |&index| (method, index)))
            .collect()
    };
    let finished = parallel_map(&jobs, plan.workers, |&(method, index)| {
        let (name, method, value) = methods[method];
        if experiment.lockstep {
            return units.once_together(&seeds_of(name), |missing| {
                let levels: Vec<MazeLevel> = missing.iter().map(|&i| level(i as u64)).collect();
                let seeds: Vec<u64> = missing
                    .iter()
                    .map(|&i| plan.first_seed + i as u64)
                    .collect();
                let outcomes =
                    maze_rl_lockstep(&experiment.maze, method, value, &levels, &seeds, device)?;
                Ok(outcomes.iter().map(|o| o.curve()).collect())
            });
        }
        let seed = plan.first_seed + index;
        let run = units.once(&rl_unit(name, index, seed), || {
            let outcome = maze_rl_run(
                &experiment.maze,
                method,
                value,
                level(index),
                seed,
                device,
                &mut (),
            )?;
            Ok(outcome.curve())
        })?;
        Ok(vec![run])
    })?;
    let mut runs: BTreeMap<&'static str, Vec<Run>> = BTreeMap::new();
    for (&(method, _), seeds) in jobs.iter().zip(finished) {
        runs.entry(methods[method].0).or_default().extend(seeds);
    }
    Ok(runs)
}

/// The success and return figures of the comparison, with the table of `rows`, into the report.
fn write_comparison(
    experiment: &PvoRlExperiment,
    success_curves: &[Curve],
    return_curves: &[Curve],
    rows: &[Vec<String>],
    ctx: &mut RunContext,
) -> Result<()> {
    let (out, _, report) = ctx.parts();
    let maze = &experiment.maze;
    let title = title(maze);
    learning_curves(
        &out.join("pvo/rl_success.png"),
        &title,
        "environment steps",
        "greedy success rate",
        success_curves,
        &[],
    )?;
    learning_curves(
        &out.join("pvo/rl_return.png"),
        &title,
        "environment steps",
        "greedy return (step cost 1)",
        return_curves,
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
        rows,
    );
    report.figure(
        "Greedy success rate on unseen mazes (as Fig. 23 on CoinRun)",
        "pvo/rl_success.png",
    );
    report.figure(
        "Greedy return on unseen mazes (as Fig. 23 on CoinRun)",
        "pvo/rl_return.png",
    );
    Ok(())
}

/// Sparse DQN against shaping with the sub-optimal expert's values: their figures, and the
/// return curves into the report.
fn robustness(
    experiment: &PvoRlExperiment,
    sparse: &[Run],
    shaping: &[Run],
    ctx: &mut RunContext,
) -> Result<Robustness> {
    let (out, _, report) = ctx.parts();
    learning_curves(
        &out.join("pvo/rl_suboptimal_return.png"),
        &format!(
            "{}, values from the sub-optimal expert",
            title(&experiment.maze)
        ),
        "environment steps",
        "greedy return (step cost 1)",
        &[
            Curve {
                label: "sparse".into(),
                points: mean_curve(sparse),
            },
            Curve {
                label: "shaping (sub-optimal expert)".into(),
                points: mean_curve(shaping),
            },
        ],
        &[],
    )?;
    report.figure(
        "PVO shaping with values learned from the sub-optimal expert (as Fig. 23)",
        "pvo/rl_suboptimal_return.png",
    );
    Ok(Robustness {
        sparse: ReturnFigures::of(sparse),
        shaping: ReturnFigures::of(shaping),
    })
}

fn title(maze: &MazeRlConfig) -> String {
    format!(
        "DQN on unseen {}x{} {:?} mazes",
        maze.size, maze.size, maze.family
    )
}

/// The first evaluation step at which a mean curve reaches `level`, `None` if it never does.
fn steps_to(curve: &[(f64, f64, f64)], level: f64) -> Option<f64> {
    curve.iter().find(|p| p.1 >= level).map(|p| p.0)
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
