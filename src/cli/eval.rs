//! `pgs eval`: greedy evaluation of a saved policy.

use super::saved_policy::load_policy;
use anyhow::bail;
use clap::Args;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::make;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::rl::evaluation::evaluate;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct EvalArgs {
    /// A run directory (or its model.bpk).
    #[arg(long)]
    policy: PathBuf,
    /// Environment to evaluate on (default: the one the policy was trained on).
    #[arg(long)]
    env: Option<String>,
    #[arg(long, default_value_t = 20)]
    episodes: usize,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
    /// Also write summary.json here.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.device)?;
    let (description, mut policy) = load_policy(&args.policy, &device)?;
    let env_name = args
        .env
        .clone()
        .unwrap_or_else(|| description.spec().name.clone());
    let spec = make(&env_name)?.spec();
    if spec.observation != description.spec().observation
        || spec.num_actions() != description.spec().num_actions()
    {
        bail!(
            "the policy was trained on {}, which does not fit {}",
            description.spec().name,
            spec.name
        );
    }
    if args.episodes == 0 {
        bail!("--episodes must be at least 1");
    }
    let make_env = || make(&env_name).expect("the environment was made once already");
    let stats = evaluate(&make_env, policy.as_mut(), args.episodes, args.seed);
    println!(
        "{}: greedy return {:.2} ± {:.2} over {} episodes",
        spec.name,
        stats.mean(),
        stats.std(),
        stats.episodes()
    );
    if let Some(out) = &args.out {
        let out = RunDir::create(out)?;
        out.write_config(&json!({"method": "eval", "policy": args.policy, "env": spec.name, "seed": args.seed, "episodes": args.episodes}))?;
        out.write_summary(&Summary {
            method: "eval".into(),
            env: spec.name,
            seed: args.seed,
            env_steps: 0,
            demo_transitions: 0,
            wall_seconds: started.elapsed().as_secs_f64(),
            eval_return_mean: Some(stats.mean()),
            eval_return_std: Some(stats.std()),
            eval_episodes: stats.episodes(),
            extra: serde_json::Map::from_iter([("returns".to_string(), json!(stats.returns))]),
        })?;
    }
    Ok(())
}
