//! `pgs demos`: record observation-only demonstrations (actions kept in a separate folder).

use super::common::CommonArgs;
use super::saved_policy::load_policy;
use anyhow::bail;
use clap::Args;
use perceptual_goals::data::{dataset_dir, record_demonstrations};
use perceptual_goals::envs::make;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::rl::policy::{Policy, RandomPolicy};
use rand::SeedableRng;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct DemosArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// A run directory (or its model.bpk) holding the policy to record; `random` for random actions.
    #[arg(long)]
    policy: String,
    /// Episodes to record (at least).
    #[arg(long, default_value_t = 20)]
    episodes: usize,
    /// Keep recording whole episodes until at least this many transitions.
    #[arg(long, default_value_t = 0)]
    transitions: usize,
    /// Share of uniformly random actions mixed in (0.25 is the ILPO paper's noisy expert).
    #[arg(long, default_value_t = 0.0)]
    random_share: f64,
}

pub fn run(args: DemosArgs) -> anyhow::Result<()> {
    let common = &args.common;
    let started = Instant::now();
    let device = super::common::device(common.run.device)?;
    let mut env = make(&common.env)?;
    let spec = env.spec();
    if args.episodes == 0 && args.transitions == 0 {
        bail!("nothing to record: --episodes and --transitions are both 0");
    }
    let mut policy: Box<dyn Policy> = if args.policy == "random" {
        Box::new(RandomPolicy {
            num_actions: spec.num_actions(),
            rng: rand::rngs::StdRng::seed_from_u64(common.run.seed ^ 0x5eed),
        })
    } else {
        let (description, policy) = load_policy(&PathBuf::from(&args.policy), &device)?;
        if description.spec().observation != spec.observation
            || description.spec().num_actions() != spec.num_actions()
        {
            bail!(
                "the policy in {} was trained on {}, not {}",
                args.policy,
                description.spec().name,
                spec.name
            );
        }
        policy
    };
    let demos = record_demonstrations(
        &mut env,
        policy.as_mut(),
        args.episodes,
        args.transitions,
        args.random_share,
        common.run.seed,
    )?;
    let out = RunDir::create(&common.run.out)?;
    let source = json!({ "policy": args.policy, "random_action_share": args.random_share, "seed": common.run.seed });
    out.write_config(&json!({
        "method": "demos", "env": spec.name, "seed": common.run.seed, "policy": args.policy,
        "episodes": args.episodes, "transitions": args.transitions, "random_share": args.random_share,
    }))?;
    dataset_dir::save(&demos, out.dir(), source)?;
    let returns: Vec<f64> = demos
        .episodes
        .iter()
        .filter_map(|e| e.episode_return)
        .collect();
    let mean = perceptual_goals::stats::statistics::mean(&returns);
    let std = perceptual_goals::stats::statistics::std(&returns);
    out.write_summary(&Summary {
        method: "demos".into(),
        env: spec.name.clone(),
        seed: common.run.seed,
        env_steps: 0,
        demo_transitions: demos.transitions(),
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: Some(mean),
        eval_return_std: Some(std),
        eval_episodes: returns.len(),
        extra: serde_json::Map::from_iter([
            ("random_action_share".to_string(), json!(args.random_share)),
            ("episodes".to_string(), json!(demos.episodes.len())),
        ]),
    })?;
    println!(
        "recorded {} episodes, {} transitions, mean return {mean:.2} ± {std:.2} into {}",
        demos.episodes.len(),
        demos.transitions(),
        out.dir().display()
    );
    Ok(())
}
