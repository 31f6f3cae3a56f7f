//! Chapter 4's experiment: a robot face learns happiness and surprise with DQN, from the
//! standard reward, the motion PRF and the face PRF (Fig. 8-12).

pub mod face_task;

use super::estimates;
use super::plan::PlannedUnit;
use super::split::EvalSplit;
use super::units::UnitStore;
use super::{Report, RunContext, mean_curve, parallel_map};
use crate::Result;
use crate::figures::image_grid::{grey_to_rgb, image_grid};
use crate::figures::plot::{Curve, learning_curves};
use crate::io::atomic::write_png;
use crate::rl::evaluation::CurvePoint;
use crate::stats::statistics::{SeedFigures, mean};
use face_task::{
    FaceGoals, FaceRun, FaceTaskConfig, RewardKind, replay, template_distances, train_face,
};
use perceptual_goals_envs::face::{
    Expression, FaceAction, FaceState, HumanStyle, render_human_face,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The scale of a reproduction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrfExperiment {
    /// The task and DQN settings shared by every run (the episodes are in `task.dqn`).
    pub task: FaceTaskConfig,
    /// Runs per (expression, reward).
    pub seeds: usize,
    /// The remedy section 4.3.2 suggests for surprise, a motion template that decays faster:
    /// the agent template's `delta` in this variant, in its `duration_units` (the default
    /// `delta` is |S| / 3 = 6.67 frames; the variant's |S| / 6 halves it).
    pub fast_decay_duration: f32,
    /// Episodes averaged in the reward and distance curves.
    pub smoothing: usize,
    /// Runs trained side by side.
    pub workers: usize,
    /// The first seed: run `i` of a setting takes `seed + i`.
    pub seed: u64,
    /// The split the figures are reported on. The task is fixed, so the split is in the seeds:
    /// on the test split each run's is its validation seed plus
    /// [`super::split::TEST_SEED_OFFSET`].
    #[serde(default)]
    pub split: EvalSplit,
}

impl PrfExperiment {
    /// The dissertation's scale: 2500 episodes x 3 runs.
    pub fn full() -> Self {
        let task = FaceTaskConfig::appendix(2500);
        let sequence = (task.lead_in + task.face.episode_steps) as f32;
        Self {
            fast_decay_duration: sequence / 6.0,
            task,
            seeds: 3,
            smoothing: 50,
            workers: 2,
            seed: 0,
            split: EvalSplit::default(),
        }
    }

    /// Fewer episodes, the same settings otherwise; 5 runs, the fewest an interval over seeds
    /// can decide a claim on.
    pub fn quick() -> Self {
        Self {
            task: FaceTaskConfig::appendix(600),
            seeds: 5,
            smoothing: 20,
            ..Self::full()
        }
    }
}

/// One training run to make: an expression, a reward, and the variant's name in the summary.
struct Job {
    expression: Expression,
    kind: RewardKind,
    label: &'static str,
    task: FaceTaskConfig,
    seed: u64,
}

impl Job {
    /// The training's unit id: `happiness_motion_seed0`.
    fn unit(&self) -> String {
        format!(
            "{}_{}_seed{}",
            self.expression.name(),
            self.label,
            self.seed
        )
    }
}

/// The runs of the experiment: every reward for both expressions, and the faster-decaying
/// motion template for surprise.
fn jobs(experiment: &PrfExperiment) -> Vec<Job> {
    let mut variants = Vec::new();
    for expression in Expression::ALL {
        for kind in RewardKind::ALL {
            variants.push((expression, kind, kind.name(), experiment.task.clone()));
        }
    }
    let mut fast = experiment.task.clone();
    fast.agent_template.duration = experiment.fast_decay_duration;
    variants.push((
        Expression::Surprise,
        RewardKind::Motion,
        "motion_fast_decay",
        fast,
    ));
    let mut jobs = Vec::new();
    let first = experiment.split.seed(experiment.seed);
    for seed in (0..experiment.seeds as u64).map(|i| first + i) {
        for (expression, kind, label, task) in &variants {
            jobs.push(Job {
                expression: *expression,
                kind: *kind,
                label,
                task: task.clone(),
                seed,
            });
        }
    }
    jobs
}

/// The units of a run, in the order it runs them: one training per (seed, variant).
pub fn planned_units(experiment: &PrfExperiment) -> Vec<PlannedUnit> {
    jobs(experiment)
        .iter()
        .map(|job| {
            let seconds = estimates::prf_dqn(job.task.dqn.total_env_steps);
            PlannedUnit::new(job.unit(), "PRF training on the face", Vec::new(), seconds)
        })
        .collect()
}

/// One training run's figures (`summary.json`'s `prf.runs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaceRunFigures {
    pub expression: String,
    pub reward: String,
    pub seed: u64,
    pub env_steps: usize,
    /// The distance of the greedy policy's final face to the goal's internal variables.
    pub goal_state_distance: f64,
    pub greedy_actions: String,
    pub final_eval_return: Option<f64>,
}

/// The label of the untouched face's distance in [`PrfSummary::goal_state_distance`].
pub const UNTOUCHED_FACE: &str = "neutral";

/// The chapter's figures: `summary.json`'s `prf` object.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PrfSummary {
    /// The split every figure comes from (its seeds).
    pub split: EvalSplit,
    /// Per expression, per reward (and `neutral`, the untrained face): the mean over seeds of
    /// `goal_state_distance`.
    pub goal_state_distance: BTreeMap<String, BTreeMap<String, f64>>,
    /// Per expression, each reward's distances, seed by seed, with their interval.
    pub goal_state_distance_seeds: BTreeMap<String, SeedFigures>,
    /// How the motion template's `delta` is counted (`frames` or `tau`).
    pub motion_template_delta_units: String,
    pub runs: Vec<FaceRunFigures>,
    pub config: PrfExperiment,
}

/// One expression's figures, and its rows of the report's table.
struct ExpressionFigures {
    distances: BTreeMap<String, f64>,
    seeds: SeedFigures,
    rows: Vec<Vec<String>>,
}

/// Runs every job, draws the figures, and returns the chapter's summary.
pub fn run(experiment: &PrfExperiment, ctx: &mut RunContext) -> Result<PrfSummary> {
    ctx.report.heading(
        2,
        "PRF: perceptual reward functions on a robot face (chapter 4)",
    );
    let goals = Expression::ALL
        .iter()
        .map(|&e| FaceGoals::rendered(e, &experiment.task))
        .collect::<Result<Vec<_>>>()?;
    goal_figure(&goals, experiment, ctx.out, &mut ctx.report)?;

    let jobs = jobs(experiment);
    let device = ctx.device;
    // Each training is a unit: a resumed reproduction keeps the runs that finished.
    let units = UnitStore::open(ctx.out.join("prf").join("units"), ctx, experiment)?;
    let runs = parallel_map(&jobs, experiment.workers, |job| {
        let goal = &goals[expression_index(job.expression)];
        units.once(&job.unit(), || {
            Ok(train_face(job.kind, goal, &job.task, job.seed, device, &mut ())?.run)
        })
    })?;

    let (mut goal_state_distance, mut goal_state_distance_seeds) =
        (BTreeMap::new(), BTreeMap::new());
    let mut rows = Vec::new();
    for expression in Expression::ALL {
        let of_expression: Vec<(&Job, &FaceRun)> = jobs
            .iter()
            .zip(&runs)
            .filter(|(j, _)| j.expression == expression)
            .collect();
        let goal = &goals[expression_index(expression)];
        let figures = expression_figures(expression, goal, &of_expression, experiment, ctx)?;
        goal_state_distance.insert(expression.name().to_string(), figures.distances);
        goal_state_distance_seeds.insert(expression.name().to_string(), figures.seeds);
        rows.extend(figures.rows);
    }
    ctx.report.table(
        &[
            "expression",
            "reward",
            "goal_state_distance (mean)",
            "per run",
            "greedy actions (first run)",
        ],
        &rows,
    );
    Ok(PrfSummary {
        split: experiment.split,
        goal_state_distance,
        goal_state_distance_seeds,
        motion_template_delta_units: experiment
            .task
            .agent_template
            .duration_units
            .name()
            .to_string(),
        runs: runs
            .iter()
            .zip(&jobs)
            .map(|(r, j)| FaceRunFigures {
                expression: j.expression.name().to_string(),
                reward: j.label.to_string(),
                seed: j.seed,
                env_steps: r.env_steps,
                goal_state_distance: r.goal_state_distance,
                greedy_actions: action_names(&r.greedy_actions),
                final_eval_return: r.evaluations.last().map(|p| p.eval_return_mean),
            })
            .collect(),
        config: experiment.clone(),
    })
}

fn expression_index(expression: Expression) -> usize {
    Expression::ALL
        .iter()
        .position(|&x| x == expression)
        .expect("every expression is in ALL")
}

/// One expression's distances per reward, its reward and template-distance figures, and the
/// picture of each reward's best episode.
fn expression_figures(
    expression: Expression,
    goal: &FaceGoals,
    of_expression: &[(&Job, &FaceRun)],
    experiment: &PrfExperiment,
    ctx: &mut RunContext,
) -> Result<ExpressionFigures> {
    let (out, device, report) = ctx.parts();
    let labels: Vec<&'static str> = unique(of_expression.iter().map(|(j, _)| j.label));
    let mut distances = BTreeMap::from([(
        UNTOUCHED_FACE.to_string(),
        FaceState::NEUTRAL.distance(&goal.standard),
    )]);
    let mut seeds = SeedFigures::default();
    let mut rows = Vec::new();
    let mut best_rows = Vec::new();
    let mut distance_curves = Vec::new();
    for label in &labels {
        let group: Vec<&(&Job, &FaceRun)> = of_expression
            .iter()
            .filter(|(j, _)| j.label == *label)
            .collect();
        let finals: Vec<f64> = group.iter().map(|(_, r)| r.goal_state_distance).collect();
        distances.insert(label.to_string(), mean(&finals));
        let first = group[0];
        rows.push(vec![
            expression.name().to_string(),
            (*label).to_string(),
            format!("{:.3}", mean(&finals)),
            finals
                .iter()
                .map(|d| format!("{d:.3}"))
                .collect::<Vec<_>>()
                .join(" / "),
            action_names(&first.1.greedy_actions),
        ]);
        seeds = seeds.with(label, finals);
        reward_figure(expression, label, &group, experiment, out, report)?;
        let per_run = group
            .iter()
            .map(|(j, r)| template_distances(&r.episodes, goal, &j.task, device))
            .collect::<Result<Vec<_>>>()?;
        distance_curves.push(Curve {
            label: (*label).to_string(),
            points: smoothed_band(&per_run, experiment.smoothing),
        });
        best_rows.push(best_episode_frames(first.1, &first.0.task)?);
    }
    let name = expression.name();
    let file = format!("prf_template_distance_{name}.png");
    learning_curves(
        &out.join(&file),
        &format!("{name}: D(T_A, T_G) of each training episode (Fig. 12)"),
        "training episode",
        "HOG distance to the human motion template",
        &distance_curves,
        &[],
    )?;
    report.figure(
        &format!("{name}: distance D between T_G and each episode's motion template (Fig. 12)"),
        &file,
    );
    let file = format!("prf_best_faces_{name}.png");
    write_png(&out.join(&file), &image_grid(&best_rows, 2, 4))?;
    report.figure(
        &format!(
            "{name}: the highest-rewarded training episode of the first run, neutral face first; rows: {} (Fig. 10-11)",
            labels.join(", ")
        ),
        &file,
    );
    Ok(ExpressionFigures {
        distances,
        seeds,
        rows,
    })
}

fn unique<T: PartialEq + Copy>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut seen = Vec::new();
    for item in items {
        if !seen.contains(&item) {
            seen.push(item);
        }
    }
    seen
}

fn action_names(actions: &[usize]) -> String {
    actions
        .iter()
        .map(|&a| FaceAction::from_index(a).map_or("?", FaceAction::name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Trailing means over `window` episodes of each run, then the mean over runs with a 95% band.
/// (The points go through [`mean_curve`] as if they were evaluations, with the episode as x.)
fn smoothed_band(per_run: &[Vec<f64>], window: usize) -> Vec<(f64, f64, f64)> {
    let runs: Vec<Vec<CurvePoint>> = per_run
        .iter()
        .map(|values| {
            (0..values.len())
                .map(|i| {
                    let from = (i + 1).saturating_sub(window.max(1));
                    CurvePoint {
                        env_steps: i + 1,
                        eval_return_mean: mean(&values[from..=i]),
                        eval_return_std: 0.0,
                    }
                })
                .collect()
        })
        .collect();
    mean_curve(&runs)
}

/// Reward per training episode of one reward (Fig. 9): each reward is on its own scale, so
/// each gets its own figure.
fn reward_figure(
    expression: Expression,
    label: &str,
    group: &[&(&Job, &FaceRun)],
    experiment: &PrfExperiment,
    out: &Path,
    report: &mut Report,
) -> Result<()> {
    let per_run: Vec<Vec<f64>> = group
        .iter()
        .map(|(_, r)| r.episodes.iter().map(|e| e.total_reward()).collect())
        .collect();
    let name = expression.name();
    let file = format!("prf_rewards_{name}_{label}.png");
    learning_curves(
        &out.join(&file),
        &format!("{name}, {label} reward: reward per training episode (Fig. 9)"),
        "training episode",
        "reward per episode",
        &[Curve {
            label: format!("{label} (mean of {} runs)", per_run.len()),
            points: smoothed_band(&per_run, experiment.smoothing),
        }],
        &[],
    )?;
    report.figure(
        &format!("{name}: {label} reward per episode (Fig. 9)"),
        &file,
    );
    Ok(())
}

/// The mirror states of a run's highest-rewarded training episode.
fn best_episode_frames(run: &FaceRun, task: &FaceTaskConfig) -> Result<Vec<image::RgbImage>> {
    let best = run
        .episodes
        .iter()
        .max_by(|a, b| a.total_reward().total_cmp(&b.total_reward()));
    let actions = best.map_or(&[][..], |e| &e.actions[..]);
    let (frames, _) = replay(run.expression, task, actions)?;
    Ok(frames.iter().map(grey_to_rgb).collect())
}

/// Fig. 8: per expression, the human's neutral and final faces (the face PRF's goal), the
/// human video's motion template (the motion PRF's goal) and the robot's standard goal face.
fn goal_figure(
    goals: &[FaceGoals],
    experiment: &PrfExperiment,
    out: &Path,
    report: &mut Report,
) -> Result<()> {
    let size = experiment.task.face.size;
    let person = HumanStyle::from_seed(experiment.task.goal_person);
    let mut rows = Vec::new();
    for goal in goals {
        let motion = goal
            .motion
            .to_image(goal.motion.tau_after(experiment.task.goal_frames - 1));
        let robot = perceptual_goals_envs::face::render_robot_face(&goal.standard, size);
        rows.push(vec![
            render_human_face(&person, goal.expression, 0.0, size),
            render_human_face(&person, goal.expression, 1.0, size),
            grey_to_rgb(&motion),
            grey_to_rgb(&robot),
        ]);
    }
    write_png(&out.join("prf_goals.png"), &image_grid(&rows, 3, 6))?;
    report.figure(
        "Goals (Fig. 8), rows happiness and surprise: the human's neutral and final faces (the face \
         PRF's goal is the final one), the human video's motion template (the motion PRF's goal), \
         and the robot's standard goal",
        "prf_goals.png",
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dqn::DqnConfig;
    use crate::experiments::units::assert_a_resume_redoes_only_a_dropped_unit;

    /// The quick run's protocol at a size that trains in seconds: one seed, 200 env steps a run.
    fn tiny() -> PrfExperiment {
        let quick = PrfExperiment::quick();
        PrfExperiment {
            task: FaceTaskConfig {
                reward_standardisation_steps: 20,
                dqn: DqnConfig {
                    total_env_steps: 200,
                    learning_starts: 50,
                    buffer_capacity: 1000,
                    eval_every: 100,
                    eval_episodes: 1,
                    ..quick.task.dqn.clone()
                },
                ..quick.task.clone()
            },
            seeds: 1,
            smoothing: 2,
            split: EvalSplit::Validation,
            ..quick
        }
    }

    #[test]
    fn test_split_runs_take_seeds_disjoint_from_the_validation_ones() {
        let seeds = |split| -> std::collections::BTreeSet<u64> {
            let experiment = PrfExperiment {
                split,
                ..PrfExperiment::quick()
            };
            jobs(&experiment).iter().map(|job| job.seed).collect()
        };
        let validation = seeds(EvalSplit::Validation);
        assert_eq!(validation, (0..5).collect(), "the tuned seeds");
        assert!(validation.is_disjoint(&seeds(EvalSplit::Test)));
    }

    #[test]
    fn a_resumed_run_keeps_its_finished_trainings_and_gives_the_same_figures() {
        let experiment = tiny();
        let recorded = assert_a_resume_redoes_only_a_dropped_unit(
            "prf/units",
            "surprise_motion_fast_decay_seed0",
            &planned_units(&experiment),
            |ctx| run(&experiment, ctx),
        );
        // Both expressions x 3 rewards, and the faster-decaying motion template.
        assert_eq!(recorded, 2 * 3 + 1);
    }
}
