//! The state embedding E_p of the dissertation's appendix A.4.1, shared by BC, BCO and ILPO.

use crate::glorot_linear;
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear};
use burn::prelude::*;

/// Configuration of [`StateEmbedding`].
#[derive(Config, Debug)]
pub struct StateEmbeddingConfig {
    /// Size of the state vector.
    pub input_dim: usize,
    /// Width of the first layer.
    #[config(default = 128)]
    pub hidden: usize,
    /// Size of the embedding.
    #[config(default = 256)]
    pub output_dim: usize,
    /// Leak of the leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
}

/// `E_p(s) = FC_256(lrelu(FC_128(s)))`. No activation on the output: callers apply their own.
#[derive(Module, Debug)]
pub struct StateEmbedding {
    pub(crate) fc1: Linear,
    pub(crate) fc2: Linear,
    pub(crate) activation: LeakyRelu,
}

impl StateEmbeddingConfig {
    pub fn init(&self, device: &Device) -> StateEmbedding {
        StateEmbedding {
            fc1: glorot_linear(self.input_dim, self.hidden, device),
            fc2: glorot_linear(self.hidden, self.output_dim, device),
            activation: LeakyReluConfig::new()
                .with_negative_slope(self.negative_slope)
                .init(),
        }
    }
}

impl StateEmbedding {
    /// The two layers, for hand-written backward passes.
    pub(crate) fn layers(&self) -> [&Linear; 2] {
        [&self.fc1, &self.fc2]
    }

    /// `[batch, input_dim]` to `[batch, output_dim]`.
    pub fn forward(&self, states: Tensor<2>) -> Tensor<2> {
        self.fc2
            .forward(self.activation.forward(self.fc1.forward(states)))
    }
}
