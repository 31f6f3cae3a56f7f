//! Image ILPO (chapter 7.3.5) on one platformer level with appendix A.4.2's networks: the
//! planning expert's frames (10% random actions) are all ILPO's step 1 sees; step 2 remaps its
//! latents to the game's actions in 2,200 env steps. The same calls as on CartPole
//! (`examples/ilpo_cartpole.rs`), on 32x32 pictures:
//!
//! ```text
//! cargo run --release --example ilpo_platformer
//! ```

use perceptual_goals::data::record_platformer_demonstrations;
use perceptual_goals::envs::platformer::PlatformerExpertOptions;
use perceptual_goals::envs::{Env, Platformer, PlatformerConfig};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, LatentDistance, remap_actions, train_latent_policy,
};
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> perceptual_goals::Result<()> {
    let device = burn::prelude::Device::flex();
    let level = PlatformerConfig {
        levels: 1,
        image_side: 32,
        velocity_patch: 4,
        ..PlatformerConfig::default()
    };
    let mut env = Platformer::new(level.clone())?;
    let expert = PlatformerExpertOptions {
        random_action_share: 0.1,
    };
    let demos = record_platformer_demonstrations(&mut env, 30, expert, 0)?; // frames only reach ILPO
    let config = IlpoConfig {
        num_latents: Some(5),
        epochs: 3,
        remap_env_steps: 2200,
        remap_learning_rate: 1e-3,
        eval_exploration: 0.1,
        latent_distance: LatentDistance::State,
        eval_every: 550,
        ..IlpoConfig::default()
    };
    let plan = TrainingPlan {
        dir: "runs/ilpo-platformer/latent".into(),
        epochs: config.epochs,
        dashboard: Dashboard::detect(false),
        checkpoints: true,
        resume: false,
    };
    let latent = train_latent_policy(&demos, 7, &config, &plan, 0, &device)?;
    let make_env =
        || -> Box<dyn Env> { Box::new(Platformer::new(level.clone()).expect("a valid level")) };
    let outcome = remap_actions(
        &latent,
        &mut env,
        &make_env,
        &config,
        0,
        &device,
        &mut StepProgress::silent(),
    )?;
    let success = outcome
        .curve
        .last()
        .map_or(0.0, |p| p.eval_return_mean / 10.0); // the coin pays 10
    println!("success with 10% random actions: {success:.2}");
    Ok(())
}
