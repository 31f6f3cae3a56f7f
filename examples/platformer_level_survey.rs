//! Which training level suits an imitation experiment: for each of the first `LEVELS` levels of
//! a difficulty, how often the expert reaches the coin with a share of random actions (the
//! evaluations' noise) and in how many steps, and the optimal expert's path length.
//!
//! ```text
//! cargo run --release --example platformer_level_survey -- easy|hard LEVELS EPISODES RANDOM
//! ```
//! `platformer::PlatformerExperiment::full()`'s hard level was chosen with
//! `-- hard 40 20 0.1`.

use perceptual_goals::envs::platformer::{
    LevelSplit, PlatformerExpertOptions, record_demonstration,
};
use perceptual_goals::envs::{Difficulty, Platformer, PlatformerConfig};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let [_, difficulty, levels, episodes, random] = args.as_slice() else {
        anyhow::bail!("usage: platformer_level_survey easy|hard LEVELS EPISODES RANDOM");
    };
    let difficulty = match difficulty.as_str() {
        "easy" => Difficulty::Easy,
        "hard" => Difficulty::Hard,
        other => anyhow::bail!("the difficulty is easy or hard, got {other}"),
    };
    let (levels, episodes): (u64, u64) = (levels.parse()?, episodes.parse()?);
    let noisy = PlatformerExpertOptions {
        random_action_share: random.parse()?,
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
