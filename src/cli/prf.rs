//! `pgs prf`: teach the robot face an expression with DQN on one reward (standard, motion PRF or
//! face PRF), from the rendered human video or from a folder of real video frames.

use super::common::RunArgs;
use super::dqn::{METRICS_HEADER, metrics_row};
use anyhow::Context;
use clap::{Args, ValueEnum};
use perceptual_goals::data::frames::read_episode;
use perceptual_goals::envs::face::Expression;
use perceptual_goals::experiments::prf::face_task::{
    FaceGoals, FaceRun, FaceTaskConfig, RewardKind, TrainedFace, replay, template_distances,
    train_face,
};
use perceptual_goals::figures::image_grid::{grey_to_rgb, image_grid};
use perceptual_goals::figures::plot::{Curve, learning_curves};
use perceptual_goals::io::atomic::write_png;
use perceptual_goals::io::config_file;
use perceptual_goals::io::csv_table::write_csv;
use perceptual_goals::io::run_output::{RunDir, Summary};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ExpressionArg {
    Happiness,
    Surprise,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum RewardArg {
    /// Inverse distance of the internal variables to the goal's.
    Standard,
    /// HOG distance between the agent's and the human video's motion templates.
    Motion,
    /// HOG distance between the robot's face and the video's last frame.
    Face,
}

#[derive(Args)]
pub struct PrfArgs {
    #[arg(long, value_enum)]
    expression: ExpressionArg,
    #[arg(long, value_enum)]
    reward: RewardArg,
    /// Training episodes of 10 steps (the dissertation: 2500).
    #[arg(long, default_value_t = 2500)]
    episodes: usize,
    /// A folder of PNG frames of a person making the expression, neutral first; without it the
    /// rendered human video is the goal.
    #[arg(long)]
    goal_video: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: PrfArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.run.device)?;
    let expression = match args.expression {
        ExpressionArg::Happiness => Expression::Happiness,
        ExpressionArg::Surprise => Expression::Surprise,
    };
    let kind = match args.reward {
        RewardArg::Standard => RewardKind::Standard,
        RewardArg::Motion => RewardKind::Motion,
        RewardArg::Face => RewardKind::Face,
    };
    let config = config_file::with_overrides(
        &FaceTaskConfig::appendix(args.episodes),
        args.run.config.as_deref(),
    )?;
    let goals = goals(&args, expression, &config)?;
    let out = RunDir::create(&args.run.out)?;
    out.write_config(&json!({
        "method": "prf", "expression": expression, "reward": kind, "seed": args.run.seed,
        "device": args.run.device, "goal_video": args.goal_video, "task": config,
    }))?;

    let mut progress = args.run.progress("prf", config.dqn.total_env_steps);
    let TrainedFace { run, network } =
        train_face(kind, &goals, &config, args.run.seed, &device, &mut progress)?;
    progress.finish();
    let distances = template_distances(&run.episodes, &goals, &config, &device)?;
    let rows: Vec<_> = run.evaluations.iter().map(metrics_row).collect();
    out.write_metrics(&METRICS_HEADER, &rows)?;
    let episodes = run.episodes.iter().zip(&distances).enumerate();
    let rows = episodes.map(|(i, (episode, distance))| {
        [
            (i + 1).to_string(),
            episode.total_reward().to_string(),
            distance.to_string(),
        ]
    });
    let header = ["episode", "reward", "template_distance"];
    write_csv(&out.path("episodes.csv"), &header, rows)?;

    write_figures(&out, expression, kind, &config, &goals, &run)?;

    let last = run.evaluations.last();
    let mut extra = serde_json::Map::new();
    extra.insert("expression".into(), json!(expression));
    extra.insert("reward".into(), json!(kind));
    extra.insert("goal_state_distance".into(), json!(run.goal_state_distance));
    extra.insert("greedy_actions".into(), json!(run.greedy_actions));
    extra.insert("final_state".into(), json!(run.final_state.values.to_vec()));
    out.write_summary(&Summary {
        method: "prf".into(),
        env: format!("face-{}", expression.name()),
        seed: args.run.seed,
        env_steps: run.env_steps,
        demo_transitions: 0,
        wall_seconds: started.elapsed().as_secs_f64(),
        eval_return_mean: last.map(|p| p.eval_return_mean),
        eval_return_std: last.map(|p| p.eval_return_std),
        eval_episodes: config.dqn.eval_episodes,
        extra,
    })?;
    perceptual_goals::io::module_file::save_module(&network, &out.path("q_network.bpk"))?;
    println!(
        "{} with the {} reward: final face {:.3} from the standard goal; wrote {}",
        expression.name(),
        kind.name(),
        run.goal_state_distance,
        out.dir().display()
    );
    Ok(())
}

/// The goal: the rendered human's video, or `--goal-video`'s frames.
fn goals(
    args: &PrfArgs,
    expression: Expression,
    config: &FaceTaskConfig,
) -> anyhow::Result<FaceGoals> {
    Ok(match &args.goal_video {
        None => FaceGoals::rendered(expression, config)?,
        Some(dir) => {
            let frames = read_episode(dir)?
                .iter()
                .map(|o| {
                    let frame = o.as_image().expect("PNG frames are images");
                    let rgb = image::RgbImage::from_raw(
                        frame.width as u32,
                        frame.height as u32,
                        frame.pixels.clone(),
                    )
                    .expect("RGB frames");
                    image::imageops::grayscale(&rgb)
                })
                .collect();
            FaceGoals::from_video(expression, frames, config)
                .with_context(|| format!("goal video {}", dir.display()))?
        }
    })
}

/// The reward of every training episode (`rewards.png`) and the greedy policy's faces beside
/// the goal's (`greedy_faces.png`).
fn write_figures(
    out: &RunDir,
    expression: Expression,
    kind: RewardKind,
    config: &FaceTaskConfig,
    goals: &FaceGoals,
    run: &FaceRun,
) -> anyhow::Result<()> {
    let points = |values: Vec<f64>| -> Vec<(f64, f64, f64)> {
        values
            .iter()
            .enumerate()
            .map(|(i, &v)| ((i + 1) as f64, v, 0.0))
            .collect()
    };
    learning_curves(
        &out.path("rewards.png"),
        &format!(
            "{}, {} reward: reward per training episode",
            expression.name(),
            kind.name()
        ),
        "training episode",
        "reward per episode",
        &[Curve {
            label: kind.name().into(),
            points: points(run.episodes.iter().map(|e| e.total_reward()).collect()),
        }],
        &[],
    )?;
    let (greedy_frames, _) = replay(expression, config, &run.greedy_actions)?;
    let goal_row = vec![grey_to_rgb(&goals.video[0]), grey_to_rgb(&goals.face)];
    let greedy_row = greedy_frames.iter().map(grey_to_rgb).collect();
    write_png(
        &out.path("greedy_faces.png"),
        &image_grid(&[goal_row, greedy_row], 2, 4),
    )?;
    Ok(())
}
