//! A batch of observations as a tensor, in the layout the networks expect.

use burn::prelude::*;

/// Vector observations `[batch, dim]` or images `[batch, channels, height, width]` scaled to [0, 1].
#[derive(Debug, Clone)]
pub enum ObservationBatch {
    Vector(Tensor<2>),
    Image(Tensor<4>),
}

impl ObservationBatch {
    /// Number of observations in the batch.
    pub fn len(&self) -> usize {
        match self {
            ObservationBatch::Vector(t) => t.dims()[0],
            ObservationBatch::Image(t) => t.dims()[0],
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The same values on the autodiff device (as constants: no gradient is required).
    pub fn autodiff(self) -> Self {
        match self {
            ObservationBatch::Vector(t) => ObservationBatch::Vector(t.autodiff()),
            ObservationBatch::Image(t) => ObservationBatch::Image(t.autodiff()),
        }
    }

    /// The same values off the autodiff device, for inference.
    pub fn inner(self) -> Self {
        match self {
            ObservationBatch::Vector(t) => ObservationBatch::Vector(t.inner()),
            ObservationBatch::Image(t) => ObservationBatch::Image(t.inner()),
        }
    }

    /// Every observation as one row `[batch, dim]`; pictures channel by channel (`C * H * W`),
    /// the layout [`crate::ConvEncoder::forward`] reads.
    pub fn flatten(self) -> Tensor<2> {
        match self {
            ObservationBatch::Vector(t) => t,
            ObservationBatch::Image(t) => t.flatten(1, 3),
        }
    }

    /// The `[batch, dim]` tensor of a vector batch; `None` for images.
    pub fn into_vectors(self) -> Option<Tensor<2>> {
        match self {
            ObservationBatch::Vector(t) => Some(t),
            ObservationBatch::Image(_) => None,
        }
    }
}
