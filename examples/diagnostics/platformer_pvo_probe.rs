//! The platformer's PVO part alone: the value network from the expert's frames, its Spearman
//! correlation with time along the expert's path on unseen levels, then DQN with the sparse coin
//! reward against PVO shaping (or PVO value) there. Part of the platformer experiment
//! (`pgs reproduce platformer`, its PVO figures); see `docs/notes/diagnostics.md`. Every
//! setting is the quick run's unless told otherwise.
//!
//! ```text
//! cargo run --release --example platformer_pvo_probe
//! cargo run --release --example platformer_pvo_probe -- --seeds 3 --env-steps 15000 --out runs/pvo-probe --train-freq 1
//! ```

use clap::{Parser, ValueEnum};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::dqn::TargetUpdate;
use perceptual_goals::envs::PlatformerConfig;
use perceptual_goals::experiments::RunContext;
use perceptual_goals::experiments::platformer::PlatformerExperiment;
use perceptual_goals::experiments::platformer::pvo_runs;
use perceptual_goals::experiments::split::EvalSplit;
use perceptual_goals::pvo::PvoRlMethod;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Runs the platformer's PVO comparison (value network, then DQN on unseen easy levels) alone.
#[derive(Parser)]
struct Args {
    /// DQN runs per method, seed `i` on unseen easy level `i`.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.seeds)]
    seeds: usize,
    /// Environment steps of each DQN run.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.dqn.total_env_steps)]
    env_steps: usize,
    /// Where the run writes its files.
    #[arg(long, value_name = "DIR", default_value = "runs/platformer-pvo-probe")]
    out: std::path::PathBuf,
    /// Which methods run: `both` (sparse and shaping, the quick run's), `shaping`, `value` or
    /// `all` (sparse, value and shaping).
    #[arg(long, value_enum, default_value_t = Methods::Both)]
    methods: Methods,
    /// DQN's n-step returns.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.dqn.n_step)]
    n_step: usize,
    /// Copy the target network every this many gradient steps (unset: the quick run's target
    /// update).
    #[arg(long)]
    target_every: Option<usize>,
    /// DQN's Adam learning rate.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.dqn.learning_rate)]
    learning_rate: f64,
    /// Steps after which an episode is truncated.
    #[arg(long, default_value_t = PlatformerExperiment::quick().max_steps)]
    max_steps: usize,
    /// DQN's Huber loss delta.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.dqn.huber_delta)]
    huber_delta: f64,
    /// A gradient step every this many environment steps.
    #[arg(long, default_value_t = PlatformerExperiment::quick().pvo.dqn.train_freq)]
    train_freq: usize,
}

#[derive(Clone, Copy, ValueEnum)]
enum Methods {
    Both,
    Shaping,
    Value,
    All,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let experiment = PlatformerExperiment::quick();
    let mut pvo = experiment.pvo.clone();
    pvo.seeds = args.seeds;
    pvo.dqn.total_env_steps = args.env_steps;
    let out = args.out;
    match args.methods {
        Methods::Both => {}
        Methods::Shaping => pvo.methods = vec![PvoRlMethod::Shaping],
        Methods::Value => pvo.methods = vec![PvoRlMethod::Value],
        Methods::All => pvo.methods = PvoRlMethod::ALL.to_vec(),
    }
    pvo.dqn.n_step = args.n_step;
    if let Some(every) = args.target_every {
        pvo.dqn.target_update = TargetUpdate::Hard { every };
    }
    pvo.dqn.learning_rate = args.learning_rate;
    pvo.dqn.huber_delta = args.huber_delta;
    pvo.dqn.train_freq = args.train_freq;
    let game = PlatformerConfig {
        image_side: experiment.image_side,
        max_steps: args.max_steps,
        velocity_patch: experiment.velocity_patch,
        ..PlatformerConfig::default()
    };
    let device = DeviceChoice::Flex.device()?;
    let started = std::time::Instant::now();
    let summary = pvo_runs::run(
        &pvo,
        &game,
        EvalSplit::Validation,
        experiment.workers,
        &mut RunContext::new(&out, &device),
    )?;
    println!(
        "{}\n{:.0} s",
        serde_json::to_string_pretty(&summary)?,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
