//! Prints the motion PRF's reward per step for the goal expression's own action units, for
//! every single unit applied to its bound, and for doing nothing, so the reward's landscape can
//! be read before training on it. Part of the PRF experiment (`pgs reproduce prf`, chapter 4);
//! see `docs/notes/diagnostics.md`.
//!
//! ```text
//! cargo run --release --example prf_reward_probe -- --expression happiness --actions 6,6,0,0,0,0,0,0,0,0
//! cargo run --release --example prf_reward_probe -- --expression happiness --search 20
//! ```
//! `--actions` also scores that sequence (action indices, padded with no-ops), `--search WIDTH`
//! also beam-searches the sequence the PRF pays most and prints its distance from the standard
//! goal, `--out DIR` saves the goal's and each sequence's last template as PNGs.

use clap::{Parser, ValueEnum};
use perceptual_goals::envs::face::{ActionUnit, Expression, FaceAction};
use perceptual_goals::envs::{Env, Observation};
use perceptual_goals::experiments::prf::face_task::{
    FaceGoals, FaceTaskConfig, RewardKind, face_env, replay,
};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Scores action sequences of the robot face with the motion PRF against a rendered human video.
#[derive(Parser)]
struct Args {
    /// The goal expression.
    #[arg(long, value_enum, default_value_t = ExpressionName::Happiness)]
    expression: ExpressionName,
    /// HOG cells as a share of the template's height.
    #[arg(long, default_value_t = FaceTaskConfig::appendix(10).cell_fraction)]
    cell_fraction: f64,
    /// Blur of the agent's and the goal's motion templates, in pixels (unset: the task's).
    #[arg(long)]
    blur: Option<f32>,
    /// Grey-level change above which a pixel of the goal video counts as motion.
    #[arg(long, default_value_t = FaceTaskConfig::appendix(10).goal_template.threshold)]
    goal_threshold: f32,
    /// Frames of the goal video; the goal template's duration becomes a quarter of it (unset:
    /// the task's).
    #[arg(long)]
    goal_frames: Option<usize>,
    /// Compare whole frames, without cropping the templates to their content.
    #[arg(long)]
    no_crop: bool,
    /// Save the goal's and each sequence's last template there as PNGs.
    #[arg(long, value_name = "DIR")]
    out: Option<std::path::PathBuf>,
    /// Also score this sequence of action indices (padded with no-ops), e.g. `6,6,10`.
    #[arg(long, value_delimiter = ',')]
    actions: Option<Vec<usize>>,
    /// Also beam-search, with a beam of this width, the sequence the PRF pays most.
    #[arg(long, value_name = "WIDTH")]
    search: Option<usize>,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExpressionName {
    Happiness,
    Surprise,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let expression = match args.expression {
        ExpressionName::Surprise => Expression::Surprise,
        ExpressionName::Happiness => Expression::Happiness,
    };
    let mut config = FaceTaskConfig::appendix(10);
    config.cell_fraction = args.cell_fraction;
    if let Some(blur) = args.blur {
        config.agent_template.blur_sigma = blur;
        config.goal_template.blur_sigma = blur;
    }
    config.goal_template.threshold = args.goal_threshold;
    if let Some(frames) = args.goal_frames {
        config.goal_frames = frames;
        config.goal_template.duration = config.goal_frames as f32 / 4.0;
    }
    if args.no_crop {
        config.motion_crop = None;
    }
    let device = perceptual_goals::device::ndarray();
    let goals = FaceGoals::rendered(expression, &config)?;
    let steps = config.face.episode_steps;
    let hold = |units: &[ActionUnit]| -> Vec<usize> {
        let mut actions: Vec<usize> = units
            .iter()
            .flat_map(|&u| {
                std::iter::repeat_n(FaceAction::Unit(u).index(), u.applications_to_bound())
            })
            .collect();
        actions.resize(steps, FaceAction::NoOp.index());
        actions
    };
    let mut sequences = vec![
        ("goal units".to_string(), hold(expression.action_units())),
        ("nothing".to_string(), vec![FaceAction::NoOp.index(); steps]),
    ];
    for unit in ActionUnit::ALL {
        sequences.push((unit.name().to_string(), hold(&[unit])));
    }
    // `--actions 6,6,10`: also score this sequence (action indices, padded with no-ops).
    if let Some(mut actions) = args.actions {
        actions.resize(steps, FaceAction::NoOp.index());
        sequences.push(("given actions".to_string(), actions));
    }
    // With `--out`, the goal's and each sequence's last template are saved there.
    let out = args.out;
    let save = |name: &str, observation: &Observation| -> anyhow::Result<()> {
        if let (Some(dir), Some(frame)) = (&out, observation.as_image()) {
            std::fs::create_dir_all(dir)?;
            let grey = image::GrayImage::from_raw(
                frame.width as u32,
                frame.height as u32,
                frame.pixels.clone(),
            )
            .expect("grey frames");
            let big =
                image::imageops::resize(&grey, 256, 256, image::imageops::FilterType::Nearest);
            big.save(dir.join(format!("{name}.png")))?;
        }
        Ok(())
    };
    let goal = goals
        .motion
        .to_image(goals.motion.tau_after(config.goal_frames - 1));
    save(
        "goal",
        &Observation::Image(perceptual_goals::envs::Frame::from_gray(&goal)),
    )?;
    // The motion PRF's reward for each step of `actions` from the neutral face, and the last
    // observation (the agent's motion template).
    let play = |actions: &[usize]| -> anyhow::Result<(Vec<f64>, Option<Observation>)> {
        let mut env = face_env(RewardKind::Motion, &goals, &config, true, &device)?;
        env.reset(0);
        let mut last = None;
        let rewards = actions
            .iter()
            .map(|&a| {
                let step = env.step(a);
                last = Some(step.observation);
                step.reward
            })
            .collect();
        Ok((rewards, last))
    };
    if let Some(width) = args.search {
        anyhow::ensure!(width >= 1, "--search must be a beam width of at least 1");
        let rewards_of = |actions: &[usize]| Ok(play(actions)?.0);
        let best = beam_search(&rewards_of, FaceAction::ALL.len(), steps, width)?;
        let distance = replay(expression, &config, &best.0)?
            .1
            .distance(&goals.standard);
        println!(
            "beam search (width {width}): actions {:?} total {:.3}, {distance:.3} from the standard goal",
            best.0, best.1
        );
    }
    for (name, actions) in sequences {
        let (rewards, last) = play(&actions)?;
        if let Some(observation) = &last {
            save(&name.replace(' ', "_"), observation)?;
        }
        let shown: Vec<String> = rewards.iter().map(|r| format!("{r:.3}")).collect();
        println!(
            "{name:>22}: total {:.3}  last {:.3}  [{}]",
            rewards.iter().sum::<f64>(),
            rewards[steps - 1],
            shown.join(" ")
        );
    }
    Ok(())
}

/// The highest-paid sequence of `steps` actions a beam of `width` prefixes finds, and its
/// return. A prefix is ranked by its rewards so far plus its last reward for every step left:
/// a face holds still under no-ops, so that is what finishing with no-ops about earns.
fn beam_search(
    rewards_of: &dyn Fn(&[usize]) -> anyhow::Result<Vec<f64>>,
    actions: usize,
    steps: usize,
    width: usize,
) -> anyhow::Result<(Vec<usize>, f64)> {
    let mut beam: Vec<(Vec<usize>, f64)> = vec![(Vec::new(), 0.0)];
    for depth in 1..=steps {
        let mut candidates = Vec::new();
        for (prefix, _) in &beam {
            for action in 0..actions {
                let mut sequence = prefix.clone();
                sequence.push(action);
                let rewards = rewards_of(&sequence)?;
                let last = rewards.last().copied().unwrap_or(0.0);
                let estimate = rewards.iter().sum::<f64>() + last * (steps - depth) as f64;
                candidates.push((sequence, estimate));
            }
        }
        candidates.sort_by(|a, b| b.1.total_cmp(&a.1));
        candidates.truncate(width);
        beam = candidates;
    }
    Ok(beam.swap_remove(0))
}
