//! Imitation from observation alone with ILPO (chapter 7) on CartPole-v1: record an expert's
//! episodes, keep only the states, learn a latent policy from them (step 1, offline), then learn
//! which real action each latent stands for with a few hundred env steps (step 2, the
//! remapping).
//!
//! The expert is a hand-written balancing rule with 25% random actions (the ILPO paper's noisy
//! expert); any `Policy`, such as a trained DQN (`examples/dqn_cartpole.rs`), records the same
//! way. Runs in about 10 s on two cores:
//!
//! ```text
//! cargo run --release --example ilpo_cartpole
//! ```

use burn::prelude::Device;
use perceptual_goals::data::record_demonstrations;
use perceptual_goals::envs::{Observation, make};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, latent_usage, remap_actions, train_latent_policy,
};
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Push the cart towards where the pole is falling: a weighted sum of the state (cart position
/// and velocity, pole angle and angular velocity) decides left (0) or right (1).
struct Balancer;

impl Policy for Balancer {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let right = |s: &[f32]| 0.1 * s[0] + 0.5 * s[1] + 10.0 * s[2] + 2.0 * s[3] > 0.0;
        observations
            .iter()
            .map(|o| usize::from(right(o.as_vector().expect("CartPole states"))))
            .collect()
    }
}

fn main() -> perceptual_goals::Result<()> {
    let device = Device::flex();
    // With two latents an untrained remapping is right or wrong by chance; with seed 1 it
    // starts wrong, so the curve shows what step 2 does.
    let seed = 1;
    let make_env = || make("cartpole").expect("a known environment");
    let mut env = make_env();

    // 20 noisy expert episodes; ILPO never sees the actions.
    let recorded = record_demonstrations(env.as_mut(), &mut Balancer, 20, 0, 0.25, 0)?;
    let demos = recorded.without_actions();
    println!(
        "{} demonstration transitions, the expert's mean return {:.1}",
        demos.transitions(),
        recorded.mean_return().unwrap_or(f64::NAN)
    );

    // Step 1: a latent policy network with one latent per action, 10 epochs; step 2: 300 env
    // steps, a greedy evaluation (10 episodes) every 50.
    let config = IlpoConfig {
        epochs: 10,
        remap_env_steps: 300,
        eval_every: 50,
        ..IlpoConfig::default()
    };
    let plan = TrainingPlan {
        dir: std::env::temp_dir().join(format!("ilpo-cartpole-{}", std::process::id())),
        epochs: config.epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let latent = train_latent_policy(&demos, 2, &config, &plan, seed, &device)?;
    let _ = std::fs::remove_dir_all(&plan.dir);
    let usage = latent_usage(&latent, &demos, &device);
    println!(
        "latent usage: closest prediction {:.2?}, the prior's choice {:.2?}",
        usage.closest, usage.prior
    );

    // Step 2: act, label each transition with the latent it looks like, learn latent -> action.
    let outcome = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
        seed,
        &device,
        &mut StepProgress::silent(),
    )?;
    for point in &outcome.curve {
        println!(
            "after {:>4} env steps: greedy return {:6.1} ± {:5.1}",
            point.env_steps, point.eval_return_mean, point.eval_return_std
        );
    }
    Ok(())
}
