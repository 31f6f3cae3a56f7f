//! `pgs bco`: behavioural cloning from observation, the ILPO baseline.

use super::common::CommonArgs;
use super::ilpo::curve_rows;
use clap::Args;
use perceptual_goals::bco::{BcoConfig, train_bco};
use perceptual_goals::envs::make;
use perceptual_goals::plot::{Curve, Reference, learning_curves};
use perceptual_goals::run_output::{RunDir, Summary};
use perceptual_goals::{config_file, data};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BcoArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Observation-only demonstrations (actions are never read).
    #[arg(long)]
    demos: PathBuf,
    /// Environment steps of interaction (overrides the config).
    #[arg(long)]
    steps: Option<usize>,
}

pub fn run(args: BcoArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let started = Instant::now();
    let device = super::common::device(common.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    let mut config = config_file::with_overrides(&BcoConfig::default(), common.config.as_deref())?;
    if let Some(steps) = args.steps {
        config.env_steps = steps;
    }
    let demos = data::load(&args.demos)?;
    let out = RunDir::create(&common.out)?;
    out.write_config(&json!({
        "method": "bco", "env": spec.name, "seed": common.seed, "device": common.device,
        "demos": args.demos, "bco": config,
    }))?;
    let env_name = spec.name.clone();
    let make_env = move || make(&env_name).expect("the environment was made once already");
    let outcome = train_bco(
        &demos,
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
    perceptual_goals::module_file::save_module(&outcome.agent.policy, &out.path("bco_policy.bpk"))?;
    let last = outcome.curve.last().expect("at least one iteration");
    let demo_return = demos.mean_return();
    out.write_summary(&Summary {
        method: "bco".into(),
        env: spec.name.clone(),
        seed: common.seed,
        env_steps: last.env_steps,
        demo_transitions: demos.transitions(),
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: Some(last.eval_return_mean),
        eval_return_std: Some(last.eval_return_std),
        eval_episodes: config.eval_episodes,
        extra: serde_json::Map::from_iter([("demo_return_mean".to_string(), json!(demo_return))]),
    })?;
    let curve = Curve {
        label: "BCO".into(),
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
        &format!("BCO on {}", spec.name),
        "environment steps",
        "greedy return (mean ± std)",
        &[curve],
        &references,
    )?;
    println!(
        "BCO greedy return {:.2} ± {:.2} after {} env steps",
        last.eval_return_mean, last.eval_return_std, last.env_steps
    );
    Ok(())
}
