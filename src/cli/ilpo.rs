//! `pgs ilpo`: imitate observation-only demonstrations with ILPO.

use super::common::CommonArgs;
use clap::Args;
use perceptual_goals::config_file;
use perceptual_goals::data;
use perceptual_goals::envs::make;
use perceptual_goals::evaluation::CurvePoint;
use perceptual_goals::ilpo::{IlpoConfig, latent_usage, remap_actions, train_latent_policy};
use perceptual_goals::learner::{Dashboard, TrainingPlan};
use perceptual_goals::plot::{Curve, Reference, learning_curves};
use perceptual_goals::run_output::{RunDir, Summary};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct IlpoArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Observation-only demonstrations (any layout `pgs` reads; actions are never read).
    #[arg(long)]
    demos: PathBuf,
    /// Number of latent actions |Z| (default: the number of real actions).
    #[arg(long)]
    latents: Option<usize>,
    /// Step-1 epochs (overrides the config).
    #[arg(long)]
    epochs: Option<usize>,
}

/// `metrics.csv` rows of a learning curve.
pub fn curve_rows(curve: &[CurvePoint]) -> Vec<Vec<Option<f64>>> {
    curve
        .iter()
        .map(|p| {
            vec![
                Some(p.env_steps as f64),
                Some(p.eval_return_mean),
                Some(p.eval_return_std),
            ]
        })
        .collect()
}

pub fn run(args: IlpoArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let started = Instant::now();
    let device = super::common::device(common.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    let mut config = config_file::with_overrides(&IlpoConfig::default(), common.config.as_deref())?;
    if args.latents.is_some() {
        config.num_latents = args.latents;
    }
    if let Some(epochs) = args.epochs {
        config.epochs = epochs;
    }
    let demos = data::load(&args.demos)?;
    demos.check_space(spec.observation, &spec.name)?;
    let out = RunDir::create(&common.out)?;
    out.write_config(&json!({
        "method": "ilpo", "env": spec.name, "seed": common.seed, "device": common.device,
        "demos": args.demos, "ilpo": config,
    }))?;
    let plan = TrainingPlan {
        dir: out.path("latent_policy"),
        epochs: config.epochs,
        dashboard: Dashboard::detect(common.no_tui),
        checkpoints: true,
        resume: false,
    };
    let latent = train_latent_policy(
        &demos,
        spec.num_actions(),
        &config,
        &plan,
        common.seed,
        &device,
    )?;
    let usage = latent_usage(&latent, &demos, &device);
    let env_name = spec.name.clone();
    let make_env = move || make(&env_name).expect("the environment was made once already");
    let outcome = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
        common.seed,
        &device,
    )?;
    out.write_metrics(
        &["env_steps", "eval_return_mean", "eval_return_std"],
        &curve_rows(&outcome.curve),
    )?;
    perceptual_goals::module_file::save_module(
        &outcome.policy.latent,
        &out.path("latent_policy.bpk"),
    )?;
    perceptual_goals::module_file::save_module(
        &outcome.policy.remap,
        &out.path("action_remap.bpk"),
    )?;
    let demo_return = demos.mean_return();
    let steps_to_demo = demo_return
        .and_then(|d| outcome.curve.iter().find(|p| p.eval_return_mean >= d))
        .map(|p| p.env_steps);
    let last = outcome
        .curve
        .last()
        .expect("at least the initial evaluation");
    out.write_summary(&Summary {
        method: "ilpo".into(),
        env: spec.name.clone(),
        seed: common.seed,
        env_steps: outcome.env_steps,
        demo_transitions: demos.transitions(),
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: Some(last.eval_return_mean),
        eval_return_std: Some(last.eval_return_std),
        eval_episodes: config.eval_episodes,
        extra: serde_json::Map::from_iter([
            ("remap_env_steps".to_string(), json!(outcome.env_steps)),
            ("latent_usage".to_string(), json!(usage)),
            ("demo_return_mean".to_string(), json!(demo_return)),
            ("steps_to_demo".to_string(), json!(steps_to_demo)),
        ]),
    })?;
    let curve = Curve {
        label: "ILPO".into(),
        points: outcome
            .curve
            .iter()
            .map(|p| (p.env_steps as f64, p.eval_return_mean, p.eval_return_std))
            .collect(),
    };
    let references: Vec<Reference> = demo_return
        .map(|value| Reference {
            label: "demonstrations".into(),
            value,
        })
        .into_iter()
        .collect();
    learning_curves(
        &out.path("learning_curve.png"),
        &format!("ILPO on {}", spec.name),
        "environment steps",
        "greedy return (mean ± std)",
        &[curve],
        &references,
    )?;
    println!(
        "ILPO greedy return {:.2} ± {:.2} after {} env steps (demonstrations: {}; reached at {:?}); latent usage {:?}",
        last.eval_return_mean,
        last.eval_return_std,
        outcome.env_steps,
        demo_return.map_or("unknown".into(), |d| format!("{d:.2}")),
        steps_to_demo,
        usage.closest
    );
    Ok(())
}
