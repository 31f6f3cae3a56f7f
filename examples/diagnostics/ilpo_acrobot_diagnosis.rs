//! Where does ILPO lose the expert on Acrobot: in step 1 (the latent policy) or in step 2 (the
//! remapping)? Acrobot's simulator can be set to any observed state, so the true next state of
//! every action is known and each latent can be matched with the action it predicts. Part of the
//! ILPO experiment (`pgs reproduce ilpo`, chapter 7); see `docs/notes/diagnostics.md`.
//!
//! ```text
//! cargo run --release --example ilpo_acrobot_diagnosis -- --demos DIR/ilpo/acrobot/optimal/demos --seed 3 --epochs 10
//! cargo run --release --example ilpo_acrobot_diagnosis -- --demos DIR/ilpo/acrobot/optimal/demos --seed 0 --epochs 100
//! ```
//! `--demos` is a dataset directory with actions (as `pgs demos` or `pgs reproduce` write);
//! the actions are only read to score the latent policy, never to train it. It prints:
//! - `closest_accuracy`: the share of demonstration transitions whose closest latent (eq. 43)
//!   predicts the next state of the demonstrated action (does the generator tell actions apart?);
//! - `prior_accuracy` and its confusion matrix: the same for the prior's latent (does the prior
//!   pick what the expert did?);
//! - `perfect_remap_return`: the return of the latent policy with a perfect remapping, the
//!   ceiling of step 2; and the return the learned remapping reached.

use burn::prelude::*;
use clap::Parser;
use perceptual_goals::data::dataset_dir;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::{Acrobot, AcrobotState, Env, Observation, make};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, latent_usage, remap_actions, train_latent_policy,
};
use perceptual_goals::models::LatentPolicyNetwork;
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const DIM: usize = 6;
const ACTIONS: usize = 3;

fn vector(observation: &Observation) -> &[f32] {
    observation.as_vector().expect("Acrobot states are vectors")
}

/// The next observation of each action from observation `o`.
fn successors(o: &[f32]) -> Vec<Vec<f32>> {
    let state = AcrobotState {
        theta1: (o[1] as f64).atan2(o[0] as f64),
        theta2: (o[3] as f64).atan2(o[2] as f64),
        dtheta1: o[4] as f64,
        dtheta2: o[5] as f64,
    };
    (0..ACTIONS)
        .map(|a| {
            let mut env = Acrobot::new();
            env.set_state(state);
            vector(&env.step(a).observation).to_vec()
        })
        .collect()
}

fn squared_distance(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

fn nearest(candidates: &[Vec<f32>], target: &[f32]) -> usize {
    (0..candidates.len())
        .min_by(|&i, &j| {
            squared_distance(&candidates[i], target)
                .total_cmp(&squared_distance(&candidates[j], target))
        })
        .expect("at least one candidate")
}

/// The latent policy with a perfect remapping: the action whose true next state is nearest the
/// prior's latent's prediction.
struct PerfectRemap {
    latent: LatentPolicyNetwork,
    device: Device,
}

impl PerfectRemap {
    /// Predicted next states per latent, and the prior's latent.
    fn predictions(&self, o: &[f32]) -> (Vec<Vec<f32>>, usize) {
        let state = Tensor::<2>::from_data(TensorData::new(o.to_vec(), [1, DIM]), &self.device);
        let prediction = self.latent.forward(state);
        let deltas: Vec<f32> = prediction.deltas.into_data().iter::<f32>().collect();
        let next = deltas
            .chunks(DIM)
            .map(|d| o.iter().zip(d).map(|(s, d)| s + d).collect())
            .collect();
        let logits: Vec<f32> = prediction.prior_logits.into_data().iter::<f32>().collect();
        let chosen = (0..logits.len())
            .max_by(|&i, &j| logits[i].total_cmp(&logits[j]))
            .expect("at least one latent");
        (next, chosen)
    }

    fn action_for(&self, o: &[f32], predicted: &[f32]) -> usize {
        nearest(&successors(o), predicted)
    }
}

impl Policy for PerfectRemap {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        observations
            .iter()
            .map(|o| {
                let (next, chosen) = self.predictions(vector(o));
                self.action_for(vector(o), &next[chosen])
            })
            .collect()
    }
}

/// Scores ILPO's step 1 on Acrobot against the demonstrated actions, and the remapping's ceiling.
#[derive(Parser)]
struct Args {
    /// Dataset directory of Acrobot demonstrations with actions (`pgs demos` writes one).
    #[arg(long, value_name = "DIR")]
    demos: std::path::PathBuf,
    /// Seed of the latent policy network, its evaluations and the remapping.
    #[arg(long)]
    seed: u64,
    /// Epochs of ILPO step 1.
    #[arg(long)]
    epochs: usize,
}

fn main() -> anyhow::Result<()> {
    let Args {
        demos: demos_dir,
        seed,
        epochs,
    } = Args::parse();
    let demos = dataset_dir::load_with_actions(&demos_dir)?;
    demos.check_space(make("acrobot")?.spec().observation, "acrobot")?;
    let observed = demos.without_actions();
    let device = DeviceChoice::Flex.device()?;
    let config = IlpoConfig {
        epochs,
        ..IlpoConfig::default()
    };
    let scratch = std::env::temp_dir().join(format!("ilpo-diagnosis-{}", std::process::id()));
    let plan = TrainingPlan {
        dir: scratch.clone(),
        epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let latent = train_latent_policy(&observed, ACTIONS, &config, &plan, seed, &device)?;
    let _ = std::fs::remove_dir_all(scratch);
    let mut perfect = PerfectRemap {
        latent: latent.valid(),
        device: device.clone(),
    };

    // Every 5th transition of every episode.
    let (mut total, mut closest_right, mut prior_right) = (0, 0, 0);
    let mut confusion = [[0usize; ACTIONS]; ACTIONS];
    for episode in &demos.episodes {
        let actions = episode.actions.as_ref().expect("loaded with actions");
        for (pair, &action) in episode.observations.windows(2).zip(actions).step_by(5) {
            let (s, next) = (vector(&pair[0]), vector(&pair[1]));
            let (predicted, chosen) = perfect.predictions(s);
            let closest = nearest(&predicted, next);
            let prior_action = perfect.action_for(s, &predicted[chosen]);
            total += 1;
            closest_right += (perfect.action_for(s, &predicted[closest]) == action) as usize;
            prior_right += (prior_action == action) as usize;
            confusion[action][prior_action] += 1;
        }
    }
    let make_env = || make("acrobot").expect("a known environment");
    let perfect_return = evaluate(&make_env, &mut perfect, 10, seed).mean();
    let mut env = make_env();
    let remapped = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
        seed,
        &device,
        &mut StepProgress::silent(),
    )?;
    let curve: Vec<i64> = remapped
        .curve
        .iter()
        .map(|p| p.eval_return_mean.round() as i64)
        .collect();
    let usage = latent_usage(&latent, &observed, &device);
    println!("seed {seed}, {epochs} epochs, {total} transitions scored");
    println!(
        "closest_accuracy {:.3}  prior_accuracy {:.3}",
        closest_right as f64 / total as f64,
        prior_right as f64 / total as f64
    );
    println!("confusion (rows: demonstrated action, columns: the prior's action) {confusion:?}");
    println!(
        "latent usage: closest {:.2?}, prior {:.2?}",
        usage.closest, usage.prior
    );
    println!("perfect_remap_return {perfect_return:.1}");
    println!("learned remapping, return every 50 env steps: {curve:?}");
    Ok(())
}
