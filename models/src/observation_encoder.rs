//! The state embedding a network uses, chosen by what it observes: vectors (A.4.1) or
//! pictures (A.4.2). Both take observations flat (see [`crate::ObservationBatch::flatten`]).

use crate::{ConvEncoder, StateEmbedding};
use burn::prelude::*;

/// `E(s)`: fully connected for vector states, convolutional for pictures.
#[derive(Module, Debug)]
#[allow(clippy::large_enum_variant)] // built once per network; no boxing needed
pub enum ObservationEncoder {
    Vector(StateEmbedding),
    Image(ConvEncoder),
}

impl ObservationEncoder {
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
