//! Demonstration episodes from the platformer's planning expert.

use super::{Demonstrations, Episode};
use crate::Result;
use perceptual_goals_envs::platformer::{PlatformerExpertOptions, record_demonstration};
use perceptual_goals_envs::{Env, Observation, Platformer};
use std::path::PathBuf;

/// `episodes` expert episodes on the levels `env.reset(seed + i)` starts (one level, if the
/// environment's set has one). Actions and returns are kept beside the frames; only BC reads
/// the actions.
pub fn record_platformer_demonstrations(
    env: &mut Platformer,
    episodes: usize,
    options: PlatformerExpertOptions,
    seed: u64,
) -> Result<Demonstrations> {
    let recorded = (0..episodes as u64)
        .map(|i| {
            let demo = record_demonstration(env, seed.wrapping_add(i), options)?;
            Ok(Episode {
                observations: demo
                    .observations
                    .into_iter()
                    .map(Observation::Image)
                    .collect(),
                episode_return: Some(if demo.collected_coin { 10.0 } else { 0.0 }),
                actions: Some(demo.actions),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Demonstrations::new(recorded, Some(env.spec().name), &|i| {
        PathBuf::from(format!("platformer expert episode {i}"))
    })
}
