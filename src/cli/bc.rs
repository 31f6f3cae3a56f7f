//! `pgs bc`: behavioural cloning from demonstrations with actions.

use super::common::CommonArgs;
use super::saved_policy::{PolicyDescription, PolicyNetwork, save_policy};
use clap::Args;
use perceptual_goals::data;
use perceptual_goals::envs::make;
use perceptual_goals::imitation::bc::{BcConfig, train_bc};
use perceptual_goals::io::config_file;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::Greedy;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BcArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// A dataset directory written by `pgs demos` (it must hold actions).
    #[arg(long)]
    demos: PathBuf,
    /// Training epochs (overrides the config).
    #[arg(long)]
    epochs: Option<usize>,
    /// Continue from the last epoch checkpointed in --out.
    #[arg(long)]
    resume: bool,
}

pub fn run(args: BcArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let started = Instant::now();
    let device = super::common::device(common.run.device)?;
    let env = make(&common.env)?;
    let spec = env.spec();
    let mut config =
        config_file::with_overrides(&BcConfig::default(), common.run.config.as_deref())?;
    if let Some(epochs) = args.epochs {
        config.epochs = epochs;
    }
    let demos = data::load_with_actions(&args.demos)?;
    demos.check_space(spec.observation, &spec.name)?;
    let out = RunDir::create(&common.run.out)?;
    out.write_config(&json!({
        "method": "bc", "env": spec.name, "seed": common.run.seed, "device": common.run.device,
        "demos": args.demos, "bc": config,
    }))?;
    let plan = TrainingPlan {
        dir: out.path("learner"),
        epochs: config.epochs,
        dashboard: Dashboard::detect(common.run.no_tui),
        checkpoints: true,
        resume: args.resume,
    };
    let policy = train_bc(
        &demos,
        spec.num_actions(),
        &config,
        &plan,
        common.run.seed,
        &device,
    )?;
    save_policy(
        out.dir(),
        &PolicyDescription::Bc { spec: spec.clone() },
        PolicyNetwork::Bc(&policy),
    )?;

    let env_name = spec.name.clone();
    let make_env = move || make(&env_name).expect("the environment was made once already");
    let mut greedy = Greedy::new(&policy, spec.observation, &device);
    let stats = evaluate(
        &make_env,
        &mut greedy,
        config.eval_episodes,
        common.run.seed,
    );
    let demo_return = demos.mean_return();
    out.write_metrics(
        &[
            "epochs",
            "eval_return_mean",
            "eval_return_std",
            "demo_return_mean",
        ],
        &[vec![
            Some(config.epochs as f64),
            Some(stats.mean()),
            Some(stats.std()),
            demo_return,
        ]],
    )?;
    let ratio = demo_return.filter(|d| *d != 0.0).map(|d| stats.mean() / d);
    out.write_summary(&Summary {
        method: "bc".into(),
        env: spec.name.clone(),
        seed: common.run.seed,
        env_steps: 0,
        demo_transitions: demos.transitions(),
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: Some(stats.mean()),
        eval_return_std: Some(stats.std()),
        eval_episodes: stats.episodes(),
        extra: serde_json::Map::from_iter([
            ("demo_return_mean".to_string(), json!(demo_return)),
            ("return_over_demo".to_string(), json!(ratio)),
            ("epochs".to_string(), json!(config.epochs)),
        ]),
    })?;
    println!(
        "BC greedy return {:.2} ± {:.2} over {} episodes (demonstrations: {})",
        stats.mean(),
        stats.std(),
        stats.episodes(),
        demo_return.map_or("unknown".into(), |d| format!("{d:.2}"))
    );
    Ok(())
}
