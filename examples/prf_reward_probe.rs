//! Prints the motion PRF's reward per step for the goal expression's own action units, for
//! every single unit applied to its bound, and for doing nothing, so the reward's landscape can
//! be read before training on it.
//!
//! `cargo run --release --example prf_reward_probe -- [happiness|surprise] [CELL_FRACTION] [BLUR] [GOAL_THRESHOLD] [GOAL_FRAMES]`
//! (`PRF_PROBE_NO_CROP=1`: whole frames; `PRF_PROBE_OUT=DIR`: save the templates;
//! `PRF_PROBE_ACTIONS=6,6,10`: also score that sequence)

use perceptual_goals::envs::Env;
use perceptual_goals::envs::face::{ActionUnit, Expression, FaceAction};
use perceptual_goals::prf::face_task::{FaceGoals, FaceTaskConfig, RewardKind, face_env};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let expression = match args.first().map(String::as_str) {
        Some("surprise") => Expression::Surprise,
        _ => Expression::Happiness,
    };
    let mut config = FaceTaskConfig::appendix(10);
    if let Some(fraction) = args.get(1) {
        config.cell_fraction = fraction.parse()?;
    }
    if let Some(blur) = args.get(2) {
        config.agent_template.blur_sigma = blur.parse()?;
        config.goal_template.blur_sigma = blur.parse()?;
    }
    if let Some(threshold) = args.get(3) {
        config.goal_template.threshold = threshold.parse()?;
    }
    if let Some(frames) = args.get(4) {
        config.goal_frames = frames.parse()?;
        config.goal_template.duration = config.goal_frames as f32 / 4.0;
    }
    if std::env::var_os("PRF_PROBE_NO_CROP").is_some() {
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
    // PRF_PROBE_ACTIONS="6,6,10": also score this sequence (action indices, padded with no-ops).
    if let Some(list) = std::env::var_os("PRF_PROBE_ACTIONS") {
        let mut actions = list
            .to_string_lossy()
            .split(',')
            .map(|a| a.trim().parse::<usize>())
            .collect::<Result<Vec<_>, _>>()?;
        actions.resize(steps, FaceAction::NoOp.index());
        sequences.push(("given actions".to_string(), actions));
    }
    // With PRF_PROBE_OUT set, the goal's and each sequence's last template are saved there.
    let out = std::env::var_os("PRF_PROBE_OUT").map(std::path::PathBuf::from);
    let save =
        |name: &str, observation: &perceptual_goals::envs::Observation| -> anyhow::Result<()> {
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
        &perceptual_goals::envs::Observation::Image(perceptual_goals::envs::Frame::from_gray(
            &goal,
        )),
    )?;
    for (name, actions) in sequences {
        let mut env = face_env(RewardKind::Motion, &goals, &config, true, &device)?;
        env.reset(0);
        let mut last = None;
        let rewards: Vec<f64> = actions
            .iter()
            .map(|&a| {
                let step = env.step(a);
                let reward = step.reward;
                last = Some(step.observation);
                reward
            })
            .collect();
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
