//! `pgs cdpr train`: learn a cross-domain perceptual reward for handshape or speech goals and score
//! it on unseen mazes, or for one's own goal and state pictures and score it on held-out ones;
//! `pgs cdpr rl`: DQN on an unseen maze with a built-in reward or the standard one.

use super::common::RunArgs;
use super::dqn::{METRICS_HEADER, metrics_row};
use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use perceptual_goals::cdpr::{
    Cdpr, CdprConfig, GoalDomain, GoalReward, UserCdprConfig, cdpr_towers, goal_accuracy,
    load_user_goals, train_user_cdpr,
};
use perceptual_goals::experiments::RunContext;
use perceptual_goals::experiments::cdpr::{CdprExperiment, domain_reward, rl_run, success};
use perceptual_goals::experiments::split::EvalSplit;
use perceptual_goals::experiments::units::UnitStore;
use perceptual_goals::io::config_file;
use perceptual_goals::io::module_file::load_module;
use perceptual_goals::io::module_file::save_module;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct CdprArgs {
    #[command(subcommand)]
    command: CdprCommand,
}

#[derive(Subcommand)]
enum CdprCommand {
    /// Train the twin towers (and IFO's translator) on training mazes and goal samples; score
    /// them on unseen ones.
    ///
    /// Writes the towers, config.json, summary.json, report.md and heat maps into --out. The
    /// --config file overrides the quick reproduction's settings: `[cdpr]` for the training
    /// (`[cdpr.rooms]` for the mazes), `accuracy_mazes` and `accuracy_samples` for the scoring.
    ///
    /// With --goals and --states instead of --domain, the towers learn one's own goal and state
    /// pictures; a share of each is held out and scored (`goal_accuracy`). It writes
    /// cdpr/user/towers.bpk, config.json and summary.json; the --config file's keys are those of
    /// config.json's `cdpr`.
    Train(TrainArgs),
    /// DQN on one of the two unseen evaluation mazes, with a learned or the standard reward.
    ///
    /// Writes config.json, metrics.csv and summary.json into --out; the --config file
    /// overrides the DQN configuration.
    Rl(RlArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum DomainArg {
    /// Handshapes fingerspelling the room colour's first letter.
    Handshape,
    /// Spectrograms of "Go to the [colour] room.".
    Speech,
}

impl DomainArg {
    fn domain(self) -> GoalDomain {
        match self {
            DomainArg::Handshape => GoalDomain::Handshape,
            DomainArg::Speech => GoalDomain::Speech,
        }
    }
}

#[derive(Args)]
struct TrainArgs {
    /// A built-in goal domain, on rooms mazes.
    #[arg(
        long,
        value_enum,
        required_unless_present = "goals",
        conflicts_with = "goals"
    )]
    domain: Option<DomainArg>,
    /// One's own goal pictures: a folder with one sub-folder of PNG pictures, or one
    /// `<goal id>.npy` array of pictures, per goal, named by the goal's id.
    #[arg(long, requires = "states")]
    goals: Option<PathBuf>,
    /// One's own state pictures: a folder with one sub-folder of PNG pictures per goal id (each
    /// satisfies its folder's goal), or with --satisfies a folder of PNG pictures or a `.npy`
    /// array of pictures.
    #[arg(long, requires = "goals")]
    states: Option<PathBuf>,
    /// CSV file `state,goals`: a row per state (its PNG's file name, or its row in the array
    /// from 0) with the ids of the goals it satisfies, separated by `;` (none: empty).
    #[arg(long, requires = "states")]
    satisfies: Option<PathBuf>,
    /// Gradient steps (overrides the config).
    #[arg(long)]
    steps: Option<usize>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Args)]
struct RlArgs {
    /// A `pgs cdpr train` output directory whose reward DQN learns from; without it, the
    /// standard reward (1 in the goal's room).
    #[arg(long)]
    cdpr: Option<PathBuf>,
    /// Evaluation goal 1 (the green room of an unseen maze) or 2 (the yellow room of another).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    goal: u8,
    /// Training interaction.
    #[arg(long)]
    env_steps: Option<usize>,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: CdprArgs) -> anyhow::Result<()> {
    match args.command {
        CdprCommand::Train(args) => train(args),
        CdprCommand::Rl(args) => rl(args),
    }
}

fn train(args: TrainArgs) -> anyhow::Result<()> {
    match (&args.goals, &args.states, args.domain) {
        (Some(goals), Some(states), _) => train_own(&args, goals, states),
        (_, _, Some(domain)) => train_domain(args, domain.domain()),
        _ => anyhow::bail!("pgs cdpr train needs --domain, or --goals and --states"),
    }
}

fn train_domain(args: TrainArgs, domain: GoalDomain) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    // Scored on the validation split: the test split is for `pgs reproduce`.
    let mut experiment = CdprExperiment {
        split: EvalSplit::Validation,
        seed: args.run.seed,
        ..CdprExperiment::quick()
    };
    experiment = config_file::with_overrides(&experiment, args.run.config.as_deref())?;
    if let Some(steps) = args.steps {
        experiment.cdpr.steps = steps;
    }
    experiment.cdpr.validate()?;
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": "cdpr", "domain": domain, "seed": args.run.seed, "device": args.run.device,
        "cdpr": experiment.cdpr, "experiment": experiment,
    }))?;
    let mut ctx = RunContext::new(out.dir(), &device);
    ctx.report.heading(1, &format!("CDPR for {domain} goals"));
    let units = UnitStore::open(out.path("units"), &ctx, &experiment)?;
    let result = domain_reward(&experiment, domain, experiment.seed, &units, &mut ctx)?;
    ctx.report.write(&out.path("report.md"))?;
    out.write_summary(&Summary {
        method: "cdpr".into(),
        env: "rooms".into(),
        seed: args.run.seed,
        env_steps: 0,
        demo_transitions: 0,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: None,
        eval_return_std: None,
        eval_episodes: 0,
        extra: serde_json::Map::from_iter([
            ("domain".to_string(), json!(domain)),
            ("room_accuracy".to_string(), json!(result.room_accuracy)),
            (
                "ifo_room_accuracy".to_string(),
                json!(result.ifo_room_accuracy),
            ),
        ]),
    })?;
    println!(
        "room_accuracy for {domain} goals on unseen mazes: CDPR {:.3}, IFO {:.3}",
        result.room_accuracy, result.ifo_room_accuracy
    );
    Ok(())
}

/// A CDPR of one's own goal and state pictures, scored on the share of each held out.
fn train_own(args: &TrainArgs, goals: &Path, states: &Path) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    let mut config =
        config_file::with_overrides(&UserCdprConfig::default(), args.run.config.as_deref())?;
    if let Some(steps) = args.steps {
        config.steps = steps;
    }
    config.validate()?;
    let data = load_user_goals(goals, states, args.satisfies.as_deref())?;
    let splits = data.split(config.validation_share, config.test_share, args.run.seed)?;
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": "cdpr", "goals": goals, "states": states, "satisfies": args.satisfies,
        "seed": args.run.seed, "device": args.run.device, "cdpr": config,
        "goal_ids": data.goal_ids(), "goal_size": data.goal_size(), "state_size": data.state_size(),
    }))?;
    let dir = out.path("cdpr").join("user");
    let plan = TrainingPlan {
        dir: dir.join("learner"),
        epochs: 1,
        dashboard: Dashboard::detect(args.run.no_tui),
        checkpoints: false,
        resume: false,
    };
    let towers = train_user_cdpr(
        &splits.train,
        &splits.validation,
        &config,
        &plan,
        args.run.seed,
        &device,
    )?;
    save_module(&towers, &dir.join("towers.bpk"))?;
    let score = goal_accuracy(&Cdpr::new(&towers), &splits.test, &device)?;
    out.write_summary(&Summary {
        method: "cdpr".into(),
        env: "user".into(),
        seed: args.run.seed,
        env_steps: 0,
        demo_transitions: 0,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: None,
        eval_return_std: None,
        eval_episodes: 0,
        extra: serde_json::Map::from_iter([
            ("split".to_string(), json!("test")),
            ("goal_accuracy".to_string(), json!(score.goal_accuracy)),
            ("goal_accuracy_chance".to_string(), json!(score.chance)),
            (
                "ranking_accuracy".to_string(),
                json!(score.ranking_accuracy),
            ),
            ("held_out_goals".to_string(), json!(score.goals)),
            (
                "held_out_goal_pictures".to_string(),
                json!(score.goal_pictures),
            ),
            ("held_out_states".to_string(), json!(score.states)),
        ]),
    })?;
    println!(
        "goal_accuracy on {} held-out goal pictures and {} states: {:.3} (chance {:.3}); \
         ranking_accuracy {:.3} (chance 0.5)",
        score.goal_pictures,
        score.states,
        score.goal_accuracy,
        score.chance,
        score.ranking_accuracy
    );
    Ok(())
}

/// The reward and its domain saved by `pgs cdpr train` in `dir`.
fn load_cdpr(
    dir: &std::path::Path,
    device: &burn::prelude::Device,
) -> anyhow::Result<(Cdpr, GoalDomain, CdprConfig)> {
    let config_path = dir.join("config.json");
    let text = std::fs::read_to_string(&config_path)
        .with_context(|| format!("reading {}", config_path.display()))?;
    let saved: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not JSON", config_path.display()))?;
    let domain: GoalDomain = serde_json::from_value(saved["domain"].clone())
        .with_context(|| format!("{} names no CDPR goal domain", config_path.display()))?;
    let config: CdprConfig = serde_json::from_value(saved["cdpr"].clone())
        .with_context(|| format!("{} holds no CDPR configuration", config_path.display()))?;
    let path = dir.join("cdpr").join(domain.name()).join("towers.bpk");
    let towers = load_module(cdpr_towers(&config, device)?, &path)?;
    Ok((Cdpr::new(&towers), domain, config))
}

fn rl(args: RlArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    // The goals' mazes and pictures of the validation split: the test split is for
    // `pgs reproduce`.
    let mut experiment = CdprExperiment {
        split: EvalSplit::Validation,
        ..CdprExperiment::quick()
    };
    let learned = match &args.cdpr {
        Some(dir) => {
            let (cdpr, domain, config) = load_cdpr(dir, &device)?;
            experiment.cdpr = config;
            Some((cdpr, domain))
        }
        None => None,
    };
    experiment.dqn = config_file::with_overrides(&experiment.dqn, args.run.config.as_deref())?;
    if let Some(steps) = args.env_steps {
        experiment.dqn.total_env_steps = steps;
    }
    experiment.dqn.validate().map_err(anyhow::Error::msg)?;
    let goal = experiment.goals[usize::from(args.goal) - 1];
    let reward_name = learned.as_ref().map_or("standard", |(_, d)| d.name());
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": "cdpr-rl", "reward": reward_name, "goal": goal, "seed": args.run.seed,
        "device": args.run.device, "dqn": experiment.dqn, "rooms": experiment.cdpr.rooms,
    }))?;
    let mut progress = args.run.progress("cdpr rl", experiment.dqn.total_env_steps);
    let outcome = rl_run(
        &experiment,
        &goal,
        learned.as_ref().map(|(c, d)| (c as &dyn GoalReward, *d)),
        args.run.seed,
        &device,
        &mut progress,
    )?;
    progress.finish();
    let rows: Vec<_> = outcome.evaluations.iter().map(metrics_row).collect();
    out.write_metrics(&METRICS_HEADER, &rows)?;
    let last = outcome.evaluations.last();
    let final_success = last.map(|p| success(p.eval_return_mean));
    out.write_summary(&Summary {
        method: "cdpr-rl".into(),
        env: format!("rooms-{}", goal.colour),
        seed: args.run.seed,
        env_steps: outcome.env_steps,
        demo_transitions: 0,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: last.map(|p| p.eval_return_mean),
        eval_return_std: last.map(|p| p.eval_return_std),
        eval_episodes: experiment.dqn.eval_episodes,
        extra: serde_json::Map::from_iter([
            ("reward".to_string(), json!(reward_name)),
            ("success".to_string(), json!(final_success)),
        ]),
    })?;
    println!(
        "{reward_name} reward, goal {}: final greedy success {}",
        args.goal,
        final_success.map_or("none".into(), |s| format!("{s:.0}"))
    );
    Ok(())
}
