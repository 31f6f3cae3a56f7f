//! `pgs pvo train`: learn values from observation-only demonstrations (PVO step 1) and score
//! them on unseen mazes or videos.

use clap::{Args, Subcommand};
use perceptual_goals::config_file;
use perceptual_goals::data::{self, Demonstrations, Episode};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::maze::MazeFamily;
use perceptual_goals::experiments::Report;
use perceptual_goals::experiments::pvo::{
    PvoExperiment, maze_values, pouring_values, video_experiment,
};
use perceptual_goals::run_output::{RunDir, Summary};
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
    Train(TrainArgs),
}

#[derive(Args)]
struct TrainArgs {
    /// `maze` or `maze-obstacles` (A* demonstrations on sizes 4-20, scored on unseen 25x25
    /// mazes), `pouring` (rendered videos, scored on unseen ones), or a path to demonstrations:
    /// a folder of PNG-frame folders, one per video, or a dataset `pgs demos` wrote.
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
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
    /// Output directory: value network, config.json, summary.json, report.md and figures.
    #[arg(long)]
    out: PathBuf,
    /// TOML file overriding the PVO configuration (the quick reproduction's by default:
    /// filters 16-32-32-32-32; set `filters` and `steps` for appendix A.3's network).
    #[arg(long)]
    config: Option<PathBuf>,
}

pub fn run(args: PvoArgs) -> anyhow::Result<()> {
    match args.command {
        PvoCommand::Train(args) => train(args),
    }
}

fn train(args: TrainArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.device)?;
    let mut experiment = PvoExperiment::quick();
    experiment.seed = args.seed;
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
    let base = if maze_family.is_some() {
        &experiment.maze
    } else {
        &experiment.pouring
    };
    let mut config = config_file::with_overrides(base, args.config.as_deref())?;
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
    (experiment.maze, experiment.pouring) = (config.clone(), config.clone());
    let out = RunDir::create(&args.out)?;
    out.write_config(&json!({
        "method": "pvo", "demos": source, "unseen": args.unseen, "seed": args.seed,
        "device": args.device, "pvo": config, "experiment": experiment,
    }))?;
    let mut report = Report::default();
    report.heading(1, &format!("PVO values learned from {source}"));
    let (result, transitions) = match (maze_family, source) {
        (Some(family), _) => {
            let result = maze_values(&experiment, family, out.dir(), &device, &mut report)?;
            let transitions = result["demo_transitions"].as_u64().unwrap_or(0) as usize;
            (result, transitions)
        }
        (None, "pouring") => {
            let transitions = experiment.pouring_videos * (experiment.pouring_video.frames - 1);
            let result = pouring_values(&experiment, out.dir(), &device, &mut report)?;
            (result, transitions)
        }
        (None, path) => {
            let demos = data::load(path.as_ref())?;
            let (train, unseen) = match &args.unseen {
                Some(unseen) => (demos, data::load(unseen)?),
                None => hold_out_tenth(&demos)?,
            };
            let transitions = train.transitions();
            let result = video_experiment(
                "video",
                &train,
                &unseen,
                &config,
                args.seed,
                out.dir(),
                &device,
                &mut report,
            )?;
            (result, transitions)
        }
    };
    report.write(&out.path("report.md"))?;
    let spearman = result["value_spearman"].as_f64();
    out.write_summary(&Summary {
        method: "pvo".into(),
        env: source.into(),
        seed: args.seed,
        env_steps: 0,
        demo_transitions: transitions,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: None,
        eval_return_std: None,
        eval_episodes: 0,
        extra: serde_json::Map::from_iter([
            ("value_spearman".to_string(), json!(spearman)),
            ("details".to_string(), result),
        ]),
    })?;
    println!(
        "value_spearman on unseen {}: {}",
        if maze_family.is_some() {
            "25x25 mazes"
        } else {
            "videos"
        },
        spearman.map_or("undefined".into(), |r| format!("{r:.3}"))
    );
    Ok(())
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
