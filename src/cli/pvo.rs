//! `pgs pvo train`: learn values from observation-only demonstrations (PVO step 1) and score
//! them on unseen mazes or videos. `pgs pvo rl`: DQN on an unseen maze with the sparse reward,
//! with those values as its bootstrap target, or with them as a shaping reward (PVO step 2).

use super::common::RunArgs;
use super::dqn::{METRICS_HEADER, metrics_row};
use clap::{Args, Subcommand, ValueEnum};
use perceptual_goals::data::{self, Demonstrations, Episode};
use perceptual_goals::envs::maze::{MazeFamily, MazeSplit};
use perceptual_goals::experiments::RunContext;
use perceptual_goals::experiments::pvo::maze_rl::{MazeLevel, maze_rl_run};
use perceptual_goals::experiments::pvo::{
    MazeExpert, MazeNetwork, PvoExperiment, maze_values, pouring_values, video_experiment,
};
use perceptual_goals::experiments::split::EvalSplit;
use perceptual_goals::io::config_file;
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::pvo::{PvoConfig, PvoRlMethod, load_value_network};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct PvoArgs {
    #[command(subcommand)]
    command: PvoCommand,
}

#[derive(Subcommand)]
enum PvoCommand {
    /// Learn a value network from demonstrations and score it on unseen ones.
    ///
    /// Writes the value network, config.json, summary.json, report.md and figures into --out.
    /// The --config file overrides the PVO configuration (the quick reproduction's by default:
    /// filters 16-32-32-32-32; set `filters` and `steps` for appendix A.3's network).
    Train(TrainArgs),
    /// DQN on an unseen maze: sparse reward, PVO value or PVO shaping.
    ///
    /// Writes config.json, metrics.csv and summary.json into --out; the --config file
    /// overrides the maze RL settings (`size`, `max_steps`, `[dqn]`).
    Rl(RlArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum FamilyChoice {
    Empty,
    Obstacles,
}

#[derive(Clone, Copy, ValueEnum)]
enum MethodChoice {
    Sparse,
    Value,
    Shaping,
}

#[derive(Args)]
struct RlArgs {
    /// sparse (the +1 goal reward alone), value (bootstrap from the learned value, eq. 35-36)
    /// or shaping (the potential-based reward of eq. 37).
    #[arg(long, value_enum)]
    method: MethodChoice,
    /// The value network `pgs pvo train --demos maze` saved (its `pvo/empty` or
    /// `pvo/obstacles` folder); needed by value and shaping.
    #[arg(long)]
    values: Option<PathBuf>,
    /// Maze family: `empty` or `obstacles` (the quick reproduction's by default).
    #[arg(long, value_enum)]
    family: Option<FamilyChoice>,
    /// Which unseen (validation-split) maze to play: the test split is for `pgs reproduce`.
    #[arg(long, default_value_t = 0)]
    level: u64,
    /// Training interaction.
    #[arg(long)]
    env_steps: Option<usize>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Args)]
struct TrainArgs {
    /// `maze` (A.3's network) or `maze-obstacles` (the value-iteration planner), A*
    /// demonstrations on sizes 4-20 scored on unseen 25x25 mazes; `pouring` (rendered videos,
    /// scored on unseen ones); or a path to demonstrations: a folder of PNG-frame folders, one
    /// per video, or a dataset `pgs demos` wrote.
    #[arg(long)]
    demos: String,
    /// With a path in --demos: demonstrations never trained on, whose values are scored
    /// against time (`value_spearman`). Without it, the last tenth of --demos is held out.
    #[arg(long)]
    unseen: Option<PathBuf>,
    /// A* episodes (mazes) or videos (pouring) to learn from; defaults 1000 and 10.
    #[arg(long)]
    episodes: Option<usize>,
    /// Gradient steps (overrides the config).
    #[arg(long)]
    steps: Option<usize>,
    /// Adam learning rate (overrides the config).
    #[arg(long)]
    learning_rate: Option<f64>,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: PvoArgs) -> anyhow::Result<()> {
    match args.command {
        PvoCommand::Train(args) => train(args),
        PvoCommand::Rl(args) => rl(args),
    }
}

fn rl(args: RlArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    let method = match args.method {
        MethodChoice::Sparse => PvoRlMethod::Sparse,
        MethodChoice::Value => PvoRlMethod::Value,
        MethodChoice::Shaping => PvoRlMethod::Shaping,
    };
    let mut maze =
        config_file::with_overrides(&PvoExperiment::quick().rl.maze, args.run.config.as_deref())?;
    if let Some(family) = args.family {
        maze.family = match family {
            FamilyChoice::Empty => MazeFamily::Empty,
            FamilyChoice::Obstacles => MazeFamily::Obstacles,
        };
    }
    if let Some(steps) = args.env_steps {
        maze.dqn.total_env_steps = steps;
    }
    maze.dqn.validate().map_err(anyhow::Error::msg)?;
    let value = match (&args.values, method) {
        (Some(dir), _) => Some(load_value_network(dir, &device)?),
        (None, PvoRlMethod::Sparse) => None,
        (None, _) => anyhow::bail!("--method {} needs --values DIR", method.name()),
    };
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": format!("pvo-{}", method.name()), "values": args.values, "level": args.level,
        "seed": args.run.seed, "device": args.run.device, "maze": maze,
    }))?;
    let mut progress = args.run.progress("pvo rl", maze.dqn.total_env_steps);
    let outcome = maze_rl_run(
        &maze,
        method,
        value.as_ref(),
        MazeLevel {
            split: MazeSplit::Validation,
            index: args.level,
        },
        args.run.seed,
        &device,
        &mut progress,
    )?;
    progress.finish();
    let rows: Vec<_> = outcome.evaluations.iter().map(metrics_row).collect();
    out.write_metrics(&METRICS_HEADER, &rows)?;
    let last = outcome.evaluations.last();
    let reached = last.map(|p| maze.reached_goal(p.eval_return_mean));
    out.write_summary(&Summary {
        method: format!("pvo-{}", method.name()),
        env: format!("maze-{:?}-{}", maze.family, maze.size).to_lowercase(),
        seed: args.run.seed,
        env_steps: outcome.env_steps,
        demo_transitions: 0,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: last.map(|p| p.eval_return_mean),
        eval_return_std: last.map(|p| p.eval_return_std),
        eval_episodes: maze.dqn.eval_episodes,
        extra: serde_json::Map::from_iter([("reached_goal".to_string(), json!(reached))]),
    })?;
    println!(
        "PVO {} on unseen level {}: final greedy return {}",
        method.name(),
        args.level,
        last.map_or("none".into(), |p| format!("{:.0}", p.eval_return_mean))
    );
    Ok(())
}

fn train(args: TrainArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    let source = args.demos.as_str();
    let TrainSettings {
        experiment,
        config,
        maze_family,
        network,
    } = train_settings(&args)?;
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": "pvo", "demos": source, "unseen": args.unseen, "seed": args.run.seed,
        "device": args.run.device, "pvo": config, "experiment": experiment,
    }))?;
    let mut ctx = RunContext::new(out.dir(), &device);
    ctx.report
        .heading(1, &format!("PVO values learned from {source}"));
    let (spearman, transitions, details) = match (maze_family, source) {
        (Some(family), _) => {
            let (figures, _) = maze_values(
                &experiment,
                family,
                MazeExpert::Optimal,
                network,
                experiment.seed,
                &mut ctx,
            )?;
            (
                figures.value_spearman,
                figures.demo_transitions,
                json!(figures),
            )
        }
        (None, "pouring") => {
            let transitions = experiment.pouring_videos * (experiment.pouring_video.frames - 1);
            let figures = pouring_values(&experiment, experiment.seed, &mut ctx)?;
            (figures.value_spearman, transitions, json!(figures))
        }
        (None, path) => {
            let demos = data::load(path.as_ref())?;
            let (train, unseen) = match &args.unseen {
                Some(unseen) => (demos, data::load(unseen)?),
                None => hold_out_tenth(&demos)?,
            };
            let transitions = train.transitions();
            let figures =
                video_experiment("video", &train, &unseen, &config, args.run.seed, &mut ctx)?;
            (figures.value_spearman, transitions, json!(figures))
        }
    };
    ctx.report.write(&out.path("report.md"))?;
    out.write_summary(&Summary {
        method: "pvo".into(),
        env: source.into(),
        seed: args.run.seed,
        env_steps: 0,
        demo_transitions: transitions,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: None,
        eval_return_std: None,
        eval_episodes: 0,
        extra: serde_json::Map::from_iter([
            ("value_spearman".to_string(), json!(spearman)),
            ("details".to_string(), details),
        ]),
    })?;
    println!(
        "value_spearman on unseen {}: {}",
        if maze_family.is_some() {
            "25x25 mazes"
        } else {
            "videos"
        },
        if spearman.is_finite() {
            format!("{spearman:.3}")
        } else {
            "undefined".into()
        }
    );
    Ok(())
}

/// What `pgs pvo train` trains: the experiment's settings with `--config` and the flags laid
/// over the network's, and which maze family (none: videos) with which network.
struct TrainSettings {
    experiment: PvoExperiment,
    config: PvoConfig,
    maze_family: Option<MazeFamily>,
    network: MazeNetwork,
}

fn train_settings(args: &TrainArgs) -> anyhow::Result<TrainSettings> {
    // Scored on the validation split: the test split is for `pgs reproduce`.
    let mut experiment = PvoExperiment {
        split: EvalSplit::Validation,
        seed: args.run.seed,
        ..PvoExperiment::quick()
    };
    let source = args.demos.as_str();
    let maze_family = match source {
        "maze" => Some(MazeFamily::Empty),
        "maze-obstacles" => Some(MazeFamily::Obstacles),
        _ => None,
    };
    let generated = maze_family.is_some() || source == "pouring";
    if args.unseen.is_some() && generated {
        anyhow::bail!(
            "--unseen goes with a path in --demos; {source} is scored on its own unseen levels"
        );
    }
    // Obstacle mazes take the planner, empty ones and videos A.3's network.
    let (base, network) = match maze_family {
        Some(MazeFamily::Obstacles) => (&experiment.obstacle_planner, MazeNetwork::Planner),
        Some(MazeFamily::Empty) => (&experiment.maze, MazeNetwork::Convolutional),
        None => (&experiment.pouring, MazeNetwork::Convolutional),
    };
    let mut config = config_file::with_overrides(base, args.run.config.as_deref())?;
    if let Some(steps) = args.steps {
        config.steps = steps;
    }
    if let Some(rate) = args.learning_rate {
        config.learning_rate = rate;
    }
    config.validate()?;
    if let Some(episodes) = args.episodes {
        experiment.maze_episodes = episodes;
        experiment.pouring_videos = episodes;
    }
    (
        experiment.maze,
        experiment.obstacle_planner,
        experiment.pouring,
    ) = (config.clone(), config.clone(), config.clone());
    Ok(TrainSettings {
        experiment,
        config,
        maze_family,
        network,
    })
}

/// The first nine tenths of `demos` to train on and the last tenth to score.
fn hold_out_tenth(demos: &Demonstrations) -> anyhow::Result<(Demonstrations, Demonstrations)> {
    let (train, held) = demos.split_episodes(0.1);
    if held.is_empty() {
        anyhow::bail!("--demos holds a single episode: give unseen ones with --unseen");
    }
    let own = |episodes: Vec<&Episode>| {
        Demonstrations::new(
            episodes.into_iter().cloned().collect(),
            demos.env.clone(),
            &|i| format!("episode {i}").into(),
        )
    };
    Ok((own(train)?, own(held)?))
}
