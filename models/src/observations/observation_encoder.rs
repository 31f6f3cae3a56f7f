//! The state embedding a network uses, chosen by what it observes: vectors (A.4.1) or
//! pictures (A.4.2). Both take observations flat (see [`crate::ObservationBatch::flatten`]).

use crate::{ConvEncoder, ConvEncoderConfig, StateEmbedding, StateEmbeddingConfig};
use burn::prelude::*;

/// `E(s)`: fully connected for vector states, convolutional for pictures.
#[derive(Module, Debug)]
#[allow(clippy::large_enum_variant)] // built once per network; no boxing needed
pub enum ObservationEncoder {
    Vector(StateEmbedding),
    Image(ConvEncoder),
}

impl ObservationEncoder {
    /// The embedding of flat states of `state_dim` values, convolutional when `image` is
    /// given, and its output size; panics for pictures the layers do not fit (callers check).
    pub fn build(
        state_dim: usize,
        image: Option<&ConvEncoderConfig>,
        negative_slope: f64,
        device: &Device,
    ) -> (Self, usize) {
        match image {
            Some(encoder) => {
                let encoder = encoder.clone().with_negative_slope(negative_slope);
                let dim = encoder
                    .output_dim()
                    .unwrap_or_else(|reason| panic!("{reason}"));
                (encoder.init(device).into(), dim)
            }
            None => {
                let embedding =
                    StateEmbeddingConfig::new(state_dim).with_negative_slope(negative_slope);
                (embedding.init(device).into(), embedding.output_dim)
            }
        }
    }

    /// Flat observations `[batch, dim]` to embeddings `[batch, output_dim]`.
    pub fn forward(&self, flat: Tensor<2>) -> Tensor<2> {
        match self {
            ObservationEncoder::Vector(embedding) => embedding.forward(flat),
            ObservationEncoder::Image(encoder) => encoder.forward(flat),
        }
    }
}

impl From<StateEmbedding> for ObservationEncoder {
    fn from(embedding: StateEmbedding) -> Self {
        ObservationEncoder::Vector(embedding)
    }
}

impl From<ConvEncoder> for ObservationEncoder {
    fn from(encoder: ConvEncoder) -> Self {
        ObservationEncoder::Image(encoder)
    }
}
