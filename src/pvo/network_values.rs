//! Running a value network over observations: in batches, checked against the observations it
//! was built for, the one way value maps, video values and the DQN plug-ins feed it.

use crate::rl::observations::stack;
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::ValueNetwork;

/// Observations valued per forward pass.
const CHUNK: usize = 256;

/// The observation space `value` takes: vectors for its MLP, images otherwise.
pub(crate) fn input_space(value: &ValueNetwork) -> ObservationSpace {
    if let Some(dim) = value.vector_dim() {
        return ObservationSpace::Vector { dim };
    }
    let (channels, height, width) = value.input_size();
    ObservationSpace::Image {
        height,
        width,
        channels,
    }
}

/// What `space` is, in words, for errors: "vectors of 6 values", "10x10x3 images".
pub(crate) fn describe(space: ObservationSpace) -> String {
    match space {
        ObservationSpace::Vector { dim } => format!("vectors of {dim} values"),
        ObservationSpace::Image {
            height,
            width,
            channels,
        } => format!("{height}x{width}x{channels} images"),
    }
}

/// The value of each of `observations`, in order; an error naming the observations the network
/// takes if one of them has another shape.
pub fn values_of(
    value: &ValueNetwork,
    observations: &[Observation],
    device: &Device,
) -> Result<Vec<f32>> {
    let space = input_space(value);
    let mut values = Vec::with_capacity(observations.len());
    for chunk in observations.chunks(CHUNK) {
        let Some(batch) = stack(chunk, space, device) else {
            return Err(Error::Config(format!(
                "the value network takes {}; an observation has another shape",
                describe(space)
            )));
        };
        values.extend(value.forward_observations(batch).into_data().iter::<f32>());
    }
    Ok(values)
}
