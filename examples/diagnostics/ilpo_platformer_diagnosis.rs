//! Where does image ILPO lose the platformer expert: in step 1 (do the latents tell the
//! expert's actions apart, does the prior pick the right one?) or in step 2 (the remapping)?
//! Part of the platformer experiment (`pgs reproduce platformer`, image ILPO); see
//! `docs/notes/diagnostics.md`. The demonstrations' actions are read only to score the latent
//! network, never to train it.
//!
//! ```text
//! cargo run --release --example ilpo_platformer_diagnosis -- --difficulty easy --level 0 --side 32 --episodes 30 --random 0.1 --epochs 3 --batch 32 --latents 5 --distance state
//! cargo run --release --example ilpo_platformer_diagnosis -- --difficulty easy --level 0 --side 32 --episodes 30 --random 0.1 --epochs 3 --batch 32 --latents 5 --distance state --step1-learning-rate 0.0002 --weighted
//! ```
//! It prints, on the demonstrated transitions, how the closest latent (eq. 44, in the
//! embedding; and eq. 43, in pixels) and the prior's latent spread over each demonstrated
//! action; the success of a "majority remapping" (each latent plays the action most often
//! demonstrated where it was the closest by the chosen distance), the ceiling of a remapping
//! that ignores the state; and the learned remapping's success curves for the quick run's two
//! seeds.

use burn::prelude::*;
use clap::{Parser, ValueEnum};
use perceptual_goals::data::record_platformer_demonstrations;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::platformer::{LevelSplit, PlatformerExpertOptions};
use perceptual_goals::envs::{Difficulty, Env, Observation, Platformer, PlatformerConfig};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, LatentDistance, latent_usage, remap_actions, train_latent_policy,
};
use perceptual_goals::models::{LatentPolicyNetwork, ObservationBatch};
use perceptual_goals::rl::evaluation::evaluate_exploring;
use perceptual_goals::rl::observations::stack;
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const ACTIONS: usize = 7;

/// The prior's latent, then a fixed action per latent.
struct MajorityRemap {
    latent: LatentPolicyNetwork,
    actions: Vec<usize>,
    device: Device,
}

impl Policy for MajorityRemap {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let space = observations[0].space();
        let states = stack(observations.iter().copied(), space, &self.device)
            .map(ObservationBatch::flatten)
            .expect("one space");
        self.latent
            .greedy_latent(states)
            .into_data()
            .iter::<i64>()
            .map(|z| self.actions[z as usize])
            .collect()
    }
}

/// Scores image ILPO's step 1 on one platformer training level against the expert's actions.
#[derive(Parser)]
struct Args {
    /// Difficulty of the level.
    #[arg(long, value_enum)]
    difficulty: DifficultyName,
    /// The training level's index in its split.
    #[arg(long)]
    level: u64,
    /// Side of the square pictures, in pixels.
    #[arg(long)]
    side: usize,
    /// Demonstrations the expert records on the level.
    #[arg(long)]
    episodes: usize,
    /// The demonstrations' share of random actions.
    #[arg(long)]
    random: f64,
    /// Epochs of step 1.
    #[arg(long)]
    epochs: usize,
    /// Batch size of step 1 and of the remapping.
    #[arg(long)]
    batch: usize,
    /// Number of latent actions.
    #[arg(long)]
    latents: usize,
    /// The distance the remapping labels transitions by: `state` (eq. 43, in pixels) or
    /// `embedding` (eq. 44).
    #[arg(long, value_enum)]
    distance: Distance,
    /// Step 1's learning rate.
    #[arg(long, default_value_t = IlpoConfig::default().learning_rate)]
    step1_learning_rate: f64,
    /// Weight the remapping's transitions by `1 / p(a | s)`
    /// (`IlpoConfig::remap_importance_weights`).
    #[arg(long)]
    weighted: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum DifficultyName {
    Easy,
    Hard,
}

#[derive(Clone, Copy, ValueEnum)]
enum Distance {
    State,
    Embedding,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let (learning_rate, remap_importance_weights) = (args.step1_learning_rate, args.weighted);
    let latent_distance = match args.distance {
        Distance::State => LatentDistance::State,
        Distance::Embedding => LatentDistance::Embedding,
    };
    let difficulty = match args.difficulty {
        DifficultyName::Hard => Difficulty::Hard,
        DifficultyName::Easy => Difficulty::Easy,
    };
    let config = PlatformerConfig {
        difficulty,
        split: LevelSplit::Train,
        levels: 1,
        first_level: args.level,
        image_side: args.side,
        velocity_patch: 4,
        ..PlatformerConfig::default()
    };
    let mut env = Platformer::new(config.clone())?;
    let options = PlatformerExpertOptions {
        random_action_share: args.random,
    };
    let demos = record_platformer_demonstrations(&mut env, args.episodes, options, 0)?;
    let observed = demos.without_actions();
    let device = DeviceChoice::Flex.device()?;
    let ilpo = IlpoConfig {
        num_latents: Some(args.latents),
        epochs: args.epochs,
        batch_size: args.batch,
        remap_env_steps: 2200,
        remap_batch_size: args.batch,
        remap_learning_rate: 1e-3,
        exploration: 0.2,
        eval_exploration: 0.1,
        latent_distance,
        eval_every: 550,
        eval_episodes: 10,
        learning_rate,
        remap_importance_weights,
        ..IlpoConfig::default()
    };
    let scratch = std::env::temp_dir().join(format!("ilpo-platformer-{}", std::process::id()));
    let plan = TrainingPlan {
        dir: scratch.clone(),
        epochs: ilpo.epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let started = std::time::Instant::now();
    let latent = train_latent_policy(&observed, ACTIONS, &ilpo, &plan, 0, &device)?;
    let _ = std::fs::remove_dir_all(scratch);
    println!(
        "{} transitions, step 1 in {:.0} s",
        demos.transitions(),
        started.elapsed().as_secs_f64()
    );
    let inference = latent.valid();
    let z = inference.num_latents();
    let (mut by_embedding, mut by_pixels, mut by_prior) = (
        vec![vec![0usize; z]; ACTIONS],
        vec![vec![0usize; z]; ACTIONS],
        vec![vec![0usize; z]; ACTIONS],
    );
    for episode in &demos.episodes {
        let actions = episode.actions.as_ref().expect("recorded with actions");
        for (pair, &action) in episode.observations.windows(2).zip(actions) {
            let flat = |o: &Observation| {
                stack([o], demos.space, &device)
                    .map(ObservationBatch::flatten)
                    .expect("one space")
            };
            let (s, next) = (flat(&pair[0]), flat(&pair[1]));
            let first = |t: Tensor<1, Int>| t.into_data().iter::<i64>().next().unwrap() as usize;
            by_embedding[action][first(inference.closest_latent(
                s.clone(),
                next.clone(),
                LatentDistance::Embedding,
            ))] += 1;
            by_pixels[action]
                [first(inference.closest_latent(s.clone(), next, LatentDistance::State))] += 1;
            by_prior[action][first(inference.greedy_latent(s))] += 1;
        }
    }
    let names = env.spec().action_names;
    for (title, table) in [
        ("closest latent (embedding)", &by_embedding),
        ("closest latent (pixels)", &by_pixels),
        ("prior's latent", &by_prior),
    ] {
        println!("{title}: rows = demonstrated action, columns = latent");
        for (a, row) in table.iter().enumerate() {
            if row.iter().sum::<usize>() > 0 {
                println!("  {:>10} {row:?}", names[a]);
            }
        }
    }
    let closest = match latent_distance {
        LatentDistance::State => &by_pixels,
        LatentDistance::Embedding => &by_embedding,
    };
    let majority: Vec<usize> = (0..z)
        .map(|k| {
            (0..ACTIONS)
                .max_by_key(|&a| closest[a][k])
                .expect("seven actions")
        })
        .collect();
    let make_env = || -> Box<dyn Env> { Box::new(Platformer::new(config.clone()).unwrap()) };
    let mut policy = MajorityRemap {
        latent: inference.clone(),
        actions: majority.clone(),
        device: device.clone(),
    };
    let ceiling = evaluate_exploring(&make_env, &mut policy, 20, 0, 0.1).mean() / 10.0;
    println!("majority remapping {majority:?}: success {ceiling:.2}");
    let usage = latent_usage(&latent, &observed, &device);
    println!(
        "latent usage: closest {:.2?}, prior {:.2?}",
        usage.closest, usage.prior
    );
    // The quick run's two remapping seeds.
    for seed in 0..2 {
        let mut env = make_env();
        let remapped = remap_actions(
            &latent,
            env.as_mut(),
            &make_env,
            &ilpo,
            seed,
            &device,
            &mut StepProgress::silent(),
        )?;
        let curve: Vec<f64> = remapped
            .curve
            .iter()
            .map(|p| p.eval_return_mean / 10.0)
            .collect();
        println!("learned remapping, seed {seed}, success every 550 env steps: {curve:.2?}");
    }
    Ok(())
}
