//! PVO on pouring videos (Fig. 21): values learned from 10 rendered videos, scored on an
//! unseen one by `value_spearman` against time.
//!
//! ```text
//! cargo run --release --example pvo_pouring_values -- STEPS LEARNING_RATE
//! ```

use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::Observation;
use perceptual_goals::envs::pouring::{PouringConfig, render_pouring_video};
use perceptual_goals::learner::{Dashboard, TrainingPlan};
use perceptual_goals::pvo::{PvoConfig, pouring_demonstrations, train_value_network, video_values};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, steps, learning_rate] = args.as_slice() else {
        anyhow::bail!("usage: pvo_pouring_values STEPS LEARNING_RATE");
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();
    let video = PouringConfig::default();
    let demos = pouring_demonstrations(&video, 0..10)?;
    let pvo = PvoConfig {
        steps: steps.parse()?,
        learning_rate: learning_rate.parse()?,
        filters: [16, 32, 32, 32, 32],
        validation_share: 0.0,
        ..PvoConfig::default()
    };
    let scratch = std::env::temp_dir().join(format!("pvo-pouring-{}", std::process::id()));
    let plan = TrainingPlan {
        dir: scratch.clone(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let value = train_value_network(&demos, &pvo, &plan, 0, &device)?;
    let _ = std::fs::remove_dir_all(scratch);
    println!(
        "{} frames from 10 videos, {} steps at lr {}, trained in {:.0} s",
        demos.transitions() + demos.episodes.len(),
        pvo.steps,
        pvo.learning_rate,
        started.elapsed().as_secs_f64()
    );
    for seed in [1000, 1001, 1002] {
        let frames: Vec<Observation> = render_pouring_video(&video, seed)?
            .frames
            .into_iter()
            .map(Observation::Image)
            .collect();
        let scored = video_values(&value, &frames, &device)?;
        println!(
            "unseen video {seed}: value_spearman {:.3}, values {:.3?}",
            scored.spearman.unwrap_or(0.0),
            scored.values
        );
    }
    Ok(())
}
