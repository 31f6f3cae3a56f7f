//! The pouring videos (Fig. 21), rendered, as observation-only demonstrations.

use crate::data::{Demonstrations, Episode};
use crate::{Error, Result};
use perceptual_goals_envs::Observation;
use perceptual_goals_envs::pouring::{PouringConfig, render_pouring_video};
use std::ops::Range;

/// The pouring videos of `seeds` as observation-only demonstrations, one episode per video.
pub fn pouring_demonstrations(config: &PouringConfig, seeds: Range<u64>) -> Result<Demonstrations> {
    let episodes = seeds
        .clone()
        .map(|seed| {
            let video = render_pouring_video(config, seed)
                .map_err(|e| Error::Config(format!("pouring video {seed}: {e}")))?;
            Ok(Episode {
                observations: video.frames.into_iter().map(Observation::Image).collect(),
                actions: None,
                episode_return: None,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let first = seeds.start;
    Demonstrations::new(episodes, None, &|i| {
        format!("pouring video {}", first + i as u64).into()
    })
}
