//! `pgs dqn`: train a DQN agent on the environment's reward.

use super::common::CommonArgs;
use super::saved_policy::{PolicyDescription, PolicyNetwork, save_policy};
use anyhow::{Context, bail};
use burn::prelude::Device;
use clap::Args;
use perceptual_goals::Result;
use perceptual_goals::dqn::{
    DqnCheckpoint, DqnConfig, DqnMonitor, DqnOutcome, DqnTrainer, EnvReward, EvalPoint,
};
use perceptual_goals::envs::{EnvSpec, make};
use perceptual_goals::figures::plot::{Curve, learning_curves};
use perceptual_goals::io::config_file;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::train::learner::{Dashboard, StepProgress};
use serde_json::json;

#[derive(Args)]
pub struct DqnArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Training environment steps (overrides the config's total_env_steps).
    #[arg(long)]
    steps: Option<usize>,
    /// Train the whole budget instead of stopping at the environment's solved return.
    #[arg(long)]
    no_early_stop: bool,
    /// Continue from the checkpoint in --out: the same run as one never stopped.
    #[arg(long)]
    resume: bool,
    /// Checkpoints without the replay buffer (for buffers of many gigabytes): a resumed run
    /// then refills its buffer before it learns again, and differs from an uninterrupted one.
    #[arg(long)]
    no_replay_checkpoint: bool,
}

/// The columns of a DQN run's `metrics.csv`, one row per [`EvalPoint`] (also `pgs prf`'s).
pub(super) const METRICS_HEADER: [&str; 8] = [
    "env_steps",
    "eval_return_mean",
    "eval_return_std",
    "gradient_steps",
    "episodes",
    "epsilon",
    "loss",
    "wall_seconds",
];

pub(super) fn metrics_row(p: &EvalPoint) -> Vec<Option<f64>> {
    vec![
        Some(p.env_steps as f64),
        Some(p.eval_return_mean),
        Some(p.eval_return_std),
        Some(p.gradient_steps as f64),
        Some(p.episodes as f64),
        Some(p.epsilon),
        p.loss,
        Some(p.wall_seconds),
    ]
}

/// Checkpoints and reports after each evaluation.
struct Monitor<'a> {
    out: &'a RunDir,
    checkpoint: DqnCheckpoint,
    progress: StepProgress,
}

impl DqnMonitor for Monitor<'_> {
    fn on_env_step(&mut self, env_steps: usize) {
        self.progress.on_env_step(env_steps);
    }

    fn on_eval(&mut self, point: &EvalPoint, trainer: &DqnTrainer) -> Result<()> {
        self.checkpoint.save(trainer)?;
        let rows: Vec<_> = trainer.evaluations().iter().map(metrics_row).collect();
        self.out.write_metrics(&METRICS_HEADER, &rows)?;
        self.progress.on_eval(point, trainer)
    }
}

pub fn run(args: DqnArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let device = super::common::device(common.run.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    let out = RunDir::create(&common.run.out)?;
    let mut checkpoint = DqnCheckpoint::new(out.path("checkpoint"));
    if args.no_replay_checkpoint {
        checkpoint = checkpoint.without_replay_buffer();
    }
    let mut trainer = trainer(&args, &spec, &checkpoint, &device)?;
    let config = trainer.config().clone();
    if trainer.env_steps() >= config.total_env_steps {
        bail!(
            "the checkpoint already has {} env steps; pass --steps to train further",
            trainer.env_steps()
        );
    }
    out.write_config(&json!({
        "method": "dqn", "env": spec.name, "seed": common.run.seed, "device": common.run.device, "dqn": config,
    }))?;

    let env_name = spec.name.clone();
    let make_eval_env = move || make(&env_name).expect("the environment was made once already");
    let mut monitor = Monitor {
        out: &out,
        checkpoint,
        progress: StepProgress::new(
            "dqn",
            config.total_env_steps as u64,
            trainer.env_steps() as u64,
            Dashboard::detect(common.run.no_tui),
        ),
    };
    let outcome = trainer.run(
        &mut env,
        &make_eval_env,
        &mut EnvReward,
        config.bootstrap_target(),
        &mut monitor,
    )?;
    monitor.progress.finish();
    write_outputs(&out, &spec, &config, common.run.seed, &outcome)
}

/// The run's trainer: continued from `checkpoint` with `--resume` (when it holds one), fresh
/// from the environment's defaults and `--config` otherwise.
fn trainer(
    args: &DqnArgs,
    spec: &EnvSpec,
    checkpoint: &DqnCheckpoint,
    device: &Device,
) -> anyhow::Result<DqnTrainer> {
    if args.resume && checkpoint.exists() {
        let trainer = checkpoint
            .load(device, args.steps)
            .context("cannot resume")?;
        println!(
            "resuming from {} at env step {}",
            checkpoint.dir().display(),
            trainer.env_steps()
        );
        return Ok(trainer);
    }
    if args.resume {
        println!(
            "no checkpoint in {}: starting afresh",
            checkpoint.dir().display()
        );
    }
    let mut config = config_file::with_overrides(
        &DqnConfig::for_env(&spec.name)?,
        args.common.run.config.as_deref(),
    )?;
    if let Some(steps) = args.steps {
        config.total_env_steps = steps;
    }
    if args.no_early_stop {
        config.stop_at_return = None;
    }
    Ok(DqnTrainer::new(
        config,
        spec.clone(),
        args.common.run.seed,
        device,
    )?)
}

/// The best policy (`model.bpk`, `model.json`), the last network, `summary.json` and the
/// learning curve.
fn write_outputs(
    out: &RunDir,
    spec: &EnvSpec,
    config: &DqnConfig,
    seed: u64,
    outcome: &DqnOutcome,
) -> anyhow::Result<()> {
    let description = PolicyDescription::Dqn {
        spec: spec.clone(),
        network: config.network.clone(),
    };
    let (best_point, best_net) = outcome
        .best
        .clone()
        .context("the run ended before its first evaluation")?;
    save_policy(out.dir(), &description, PolicyNetwork::Dqn(&best_net))?;
    perceptual_goals::io::module_file::save_module(&outcome.last, &out.path("last.bpk"))?;
    let last = outcome.evaluations.last().cloned();
    let mut extra = serde_json::Map::new();
    extra.insert("env_steps_total".into(), json!(outcome.env_steps));
    extra.insert("gradient_steps".into(), json!(outcome.gradient_steps));
    extra.insert("reached_target".into(), json!(outcome.reached_target));
    extra.insert("stop_at_return".into(), json!(config.stop_at_return));
    extra.insert(
        "final_eval_return_mean".into(),
        json!(last.as_ref().map(|p| p.eval_return_mean)),
    );
    out.write_summary(&Summary {
        method: "dqn".into(),
        env: spec.name.clone(),
        seed,
        env_steps: best_point.env_steps,
        demo_transitions: 0,
        wall_seconds: last.map_or(0.0, |p| p.wall_seconds),
        eval_return_mean: Some(best_point.eval_return_mean),
        eval_return_std: Some(best_point.eval_return_std),
        eval_episodes: config.eval_episodes,
        extra,
    })?;
    let curve = Curve {
        label: format!("DQN (seed {seed})"),
        points: outcome
            .evaluations
            .iter()
            .map(|p| (p.env_steps as f64, p.eval_return_mean, p.eval_return_std))
            .collect(),
    };
    learning_curves(
        &out.path("learning_curve.png"),
        &format!("DQN on {}", spec.name),
        "environment steps",
        "greedy return (mean ± std)",
        &[curve],
        &[],
    )?;
    println!(
        "best greedy return {:.2} ± {:.2} at {} env steps (of {}); saved to {}",
        best_point.eval_return_mean,
        best_point.eval_return_std,
        best_point.env_steps,
        outcome.env_steps,
        out.path("model.bpk").display()
    );
    Ok(())
}
