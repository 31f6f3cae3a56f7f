//! The platformer's PVO part alone: the value network from the expert's frames, its Spearman
//! correlation with time along the expert's path on unseen levels, then DQN with the sparse coin
//! reward against PVO shaping (or PVO value) there. The quick run's settings unless told
//! otherwise:
//!
//! cargo run --release --example platformer_pvo_probe -- [SEEDS] [ENV_STEPS] [OUT]
//!     [both|shaping|value|all] [N_STEP] [TARGET_EVERY] [LEARNING_RATE] [MAX_STEPS]
//!     [HUBER_DELTA] [TRAIN_FREQ]

use anyhow::Context;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::dqn::TargetUpdate;
use perceptual_goals::envs::PlatformerConfig;
use perceptual_goals::experiments::Report;
use perceptual_goals::experiments::platformer::PlatformerExperiment;
use perceptual_goals::experiments::platformer_pvo;
use perceptual_goals::pvo::PvoRlMethod;
use std::str::FromStr;

/// Positional argument `index` parsed, or `default` where it is absent.
fn arg<T: FromStr>(args: &[String], index: usize, default: T) -> anyhow::Result<T>
where
    T::Err: std::error::Error + Send + Sync + 'static,
{
    args.get(index).map_or(Ok(default), |a| {
        a.parse()
            .with_context(|| format!("argument {index}: {a:?}"))
    })
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let experiment = PlatformerExperiment::quick();
    let mut pvo = experiment.pvo.clone();
    pvo.seeds = arg(&args, 1, pvo.seeds)?;
    pvo.dqn.total_env_steps = arg(&args, 2, pvo.dqn.total_env_steps)?;
    let out: std::path::PathBuf = arg(&args, 3, "runs/platformer-pvo-probe".into())?;
    match args.get(4).map(String::as_str) {
        None | Some("both") => {}
        Some("shaping") => pvo.methods = vec![PvoRlMethod::Shaping],
        Some("value") => pvo.methods = vec![PvoRlMethod::Value],
        Some("all") => pvo.methods = PvoRlMethod::ALL.to_vec(),
        Some(other) => {
            anyhow::bail!("methods: `both`, `shaping`, `value` or `all`, got {other:?}")
        }
    }
    pvo.dqn.n_step = arg(&args, 5, pvo.dqn.n_step)?;
    if let Some(every) = args.get(6) {
        pvo.dqn.target_update = TargetUpdate::Hard {
            every: every.parse().context("argument 6")?,
        };
    }
    pvo.dqn.learning_rate = arg(&args, 7, pvo.dqn.learning_rate)?;
    pvo.dqn.huber_delta = arg(&args, 9, pvo.dqn.huber_delta)?;
    pvo.dqn.train_freq = arg(&args, 10, pvo.dqn.train_freq)?;
    let game = PlatformerConfig {
        image_side: experiment.image_side,
        max_steps: arg(&args, 8, experiment.max_steps)?,
        velocity_patch: experiment.velocity_patch,
        ..PlatformerConfig::default()
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();
    let summary = platformer_pvo::run(
        &pvo,
        &game,
        experiment.workers,
        &out,
        &device,
        &mut Report::default(),
    )?;
    println!("{summary:#}\n{:.0} s", started.elapsed().as_secs_f64());
    Ok(())
}
