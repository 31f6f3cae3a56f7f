//! `pgs bco`: behavioural cloning from observation, the ILPO baseline.

use super::common::CommonArgs;
use super::imitation_outputs::ImitationRun;
use clap::Args;
use perceptual_goals::data;
use perceptual_goals::envs::make;
use perceptual_goals::imitation::bco::{BcoConfig, train_bco};
use perceptual_goals::io::config_file;
use perceptual_goals::io::run_output::RunDir;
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
    let device = super::common::device(common.run.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    let mut config =
        config_file::with_overrides(&BcoConfig::default(), common.run.config.as_deref())?;
    if let Some(steps) = args.steps {
        config.env_steps = steps;
    }
    let demos = data::load(&args.demos)?;
    let out = RunDir::create(&common.run.out)?;
    out.write_config(&json!({
        "method": "bco", "env": spec.name, "seed": common.run.seed, "device": common.run.device,
        "demos": args.demos, "bco": config,
    }))?;
    let env_name = spec.name.clone();
    let make_env = move || make(&env_name).expect("the environment was made once already");
    let mut progress = common.run.progress("bco", config.env_steps);
    let outcome = train_bco(
        &demos,
        env.as_mut(),
        &make_env,
        &config,
        common.run.seed,
        &device,
        &mut progress,
    )?;
    progress.finish();
    perceptual_goals::io::module_file::save_module(
        &outcome.agent.policy,
        &out.path("bco_policy.bpk"),
    )?;
    ImitationRun {
        method: "bco",
        label: "BCO",
        env: &spec.name,
        seed: common.run.seed,
        curve: &outcome.curve,
        demos: &demos,
        eval_episodes: config.eval_episodes,
        started,
        extra: serde_json::Map::new(),
    }
    .write(&out)?;
    Ok(())
}
