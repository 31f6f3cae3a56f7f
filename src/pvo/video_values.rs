//! Values along a video (Fig. 21): the learned value of every frame, and how well it follows
//! time, for rendered pouring videos or any folder of frames.

use super::network_values::values_of;
use crate::Result;
use crate::data::Demonstrations;
use crate::stats::rank_correlation::spearman;
use burn::prelude::*;
use perceptual_goals_envs::Observation;
use perceptual_goals_models::ValueNetwork;

/// The value of each frame of one video, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct VideoValues {
    pub values: Vec<f32>,
    /// Spearman's rho between the values and the frame index; `None` if undefined.
    pub spearman: Option<f64>,
}

/// Values every frame of `frames` with `value`; the frames must be images of the size the
/// network was built for.
pub fn video_values(
    value: &ValueNetwork,
    frames: &[Observation],
    device: &Device,
) -> Result<VideoValues> {
    let values = values_of(value, frames, device)?;
    let as_f64: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
    let time: Vec<f64> = (0..values.len()).map(|t| t as f64).collect();
    Ok(VideoValues {
        spearman: spearman(&as_f64, &time),
        values,
    })
}

/// [`video_values`] of every episode of `videos`, in order.
pub fn videos_values(
    value: &ValueNetwork,
    videos: &Demonstrations,
    device: &Device,
) -> Result<Vec<VideoValues>> {
    videos
        .episodes
        .iter()
        .map(|video| video_values(value, &video.observations, device))
        .collect()
}
