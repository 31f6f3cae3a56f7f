//! Running a value network over observations: in batches, checked against the image size it
//! was built for, the one way value maps, video values and the DQN plug-ins feed it.

use crate::rl::observations::stack;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{ObservationBatch, ValueNetwork};

/// Observations valued per forward pass.
const CHUNK: usize = 256;

/// The image space `value` takes.
pub(crate) fn input_space(value: &ValueNetwork) -> ObservationSpace {
    let (channels, height, width) = value.input_size();
    ObservationSpace::Image {
        height,
        width,
        channels,
    }
}

/// The value of each of `observations`, in order; an error naming the network's image size if
/// one of them has another shape.
pub fn values_of(
    value: &ValueNetwork,
    observations: &[Observation],
    device: &Device,
) -> Result<Vec<f32>> {
    let space = input_space(value);
    let mut values = Vec::with_capacity(observations.len());
    for chunk in observations.chunks(CHUNK) {
        let Some(ObservationBatch::Image(images)) = stack(chunk, space, device) else {
            let (channels, height, width) = value.input_size();
            return Err(Error::Config(format!(
                "the value network takes {width}x{height} images with {channels} channels; \
                 an observation has another shape"
            )));
        };
        values.extend(value.forward(images).into_data().iter::<f32>());
    }
    Ok(values)
}
