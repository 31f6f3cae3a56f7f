//! Which training level suits an imitation experiment: for each of the first `--levels` levels
//! of a difficulty, how often the expert reaches the coin with a share of random actions (the
//! evaluations' noise) and in how many steps, and the optimal expert's path length. Part of the
//! platformer experiment (`pgs reproduce platformer`); see `docs/notes/diagnostics.md`.
//!
//! ```text
//! cargo run --release --example platformer_level_survey -- --difficulty hard --levels 40 --episodes 20 --random 0.1
//! cargo run --release --example platformer_level_survey -- --difficulty easy --levels 10 --episodes 20 --random 0.1
//! ```
//! `platformer::PlatformerExperiment::full()`'s hard level was chosen with
//! `--difficulty hard --levels 40 --episodes 20 --random 0.1`.

use clap::{Parser, ValueEnum};
use perceptual_goals::envs::platformer::{
    LevelSplit, PlatformerExpertOptions, record_demonstration,
};
use perceptual_goals::envs::{Difficulty, Platformer, PlatformerConfig};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Surveys the expert's success on the first training levels of a difficulty.
#[derive(Parser)]
struct Args {
    /// Difficulty of the levels.
    #[arg(long, value_enum)]
    difficulty: DifficultyName,
    /// How many training levels to survey, from level 0.
    #[arg(long)]
    levels: u64,
    /// Episodes with random actions on each level.
    #[arg(long)]
    episodes: u64,
    /// The expert's share of random actions in those episodes.
    #[arg(long)]
    random: f64,
}

#[derive(Clone, Copy, ValueEnum)]
enum DifficultyName {
    Easy,
    Hard,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let difficulty = match args.difficulty {
        DifficultyName::Easy => Difficulty::Easy,
        DifficultyName::Hard => Difficulty::Hard,
    };
    let (levels, episodes) = (args.levels, args.episodes);
    let noisy = PlatformerExpertOptions {
        random_action_share: args.random,
    };
    let mut env = Platformer::new(PlatformerConfig {
        difficulty,
        split: LevelSplit::Train,
        levels,
        ..PlatformerConfig::default()
    })?;
    println!("level  width  coin with random actions  mean steps  optimal steps");
    for level in 0..levels {
        // Reset seed `level + levels * k` plays level `level` with its own random actions.
        let wins: Vec<usize> = (0..episodes)
            .map(|k| record_demonstration(&mut env, level + levels * k, noisy))
            .filter_map(|episode| match episode {
                Ok(episode) => episode.collected_coin.then_some(Ok(episode.actions.len())),
                Err(error) => Some(Err(error)),
            })
            .collect::<Result<_, _>>()?;
        let optimal = record_demonstration(&mut env, level, PlatformerExpertOptions::OPTIMAL)?;
        println!(
            "{level:>5}  {:>5}  {:>13} of {episodes:<10}  {:>10}  {:>13}",
            env.level().width(),
            wins.len(),
            wins.iter().sum::<usize>() / wins.len().max(1),
            if optimal.collected_coin {
                optimal.actions.len().to_string()
            } else {
                "no coin".into()
            }
        );
    }
    Ok(())
}
