//! `pgs ilpo`: imitate observation-only demonstrations with ILPO.

use super::common::CommonArgs;
use super::imitation_outputs::ImitationRun;
use clap::Args;
use perceptual_goals::data;
use perceptual_goals::envs::make;
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, RemapCheckpoint, RemapSession, latent_usage, remap_actions_in, train_latent_policy,
};
use perceptual_goals::io::config_file;
use perceptual_goals::io::run_output::RunDir;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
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
    /// Continue an interrupted run in --out: step 1 from its last epoch, the remapping from its
    /// last evaluation point (exactly where it stopped: buffer, labels and random state).
    #[arg(long)]
    resume: bool,
}

pub fn run(args: IlpoArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let started = Instant::now();
    let device = super::common::device(common.run.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    let mut config =
        config_file::with_overrides(&IlpoConfig::default(), common.run.config.as_deref())?;
    if args.latents.is_some() {
        config.num_latents = args.latents;
    }
    if let Some(epochs) = args.epochs {
        config.epochs = epochs;
    }
    let demos = data::load(&args.demos)?;
    demos.check_space(spec.observation, &spec.name)?;
    let out = RunDir::create(&common.run.out)?;
    out.write_config(&json!({
        "method": "ilpo", "env": spec.name, "seed": common.run.seed, "device": common.run.device,
        "demos": args.demos, "ilpo": config,
    }))?;
    let plan = TrainingPlan {
        dir: out.path("latent_policy"),
        epochs: config.epochs,
        dashboard: Dashboard::detect(common.run.no_tui),
        checkpoints: true,
        resume: args.resume,
    };
    let latent = train_latent_policy(
        &demos,
        spec.num_actions(),
        &config,
        &plan,
        common.run.seed,
        &device,
    )?;
    let usage = latent_usage(&latent, &demos, &device);
    let env_name = spec.name.clone();
    let make_env = move || make(&env_name).expect("the environment was made once already");
    let mut progress = common
        .run
        .progress("ilpo remapping", config.remap_env_steps);
    let checkpoint = RemapCheckpoint::new(out.path("remap_checkpoint"));
    if !args.resume && checkpoint.exists() {
        std::fs::remove_dir_all(checkpoint.dir())?;
    }
    let session = RemapSession {
        progress: &mut progress,
        checkpoint: Some(&checkpoint),
    };
    let outcome = remap_actions_in(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
        common.run.seed,
        &device,
        session,
    )?;
    progress.finish();
    perceptual_goals::io::module_file::save_module(
        &outcome.policy.latent,
        &out.path("latent_policy.bpk"),
    )?;
    perceptual_goals::io::module_file::save_module(
        &outcome.policy.remap,
        &out.path("action_remap.bpk"),
    )?;
    ImitationRun {
        method: "ilpo",
        label: "ILPO",
        env: &spec.name,
        seed: common.run.seed,
        curve: &outcome.curve,
        demos: &demos,
        eval_episodes: config.eval_episodes,
        started,
        extra: serde_json::Map::from_iter([
            ("remap_env_steps".to_string(), json!(outcome.env_steps)),
            ("latent_usage".to_string(), json!(usage)),
        ]),
    }
    .write(&out)?;
    Ok(())
}
