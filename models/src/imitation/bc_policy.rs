//! Behavioural cloning's policy network (appendix A.4.1.2) and its loss.

use super::cross_entropy::cross_entropy;
use crate::{StateEmbedding, StateEmbeddingConfig, glorot_linear};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear};
use burn::prelude::*;

/// Configuration of [`BcPolicy`].
#[derive(Config, Debug)]
pub struct BcPolicyConfig {
    /// Size of the state vector.
    pub input_dim: usize,
    /// Number of discrete actions.
    pub num_actions: usize,
    /// The state embedding E_p.
    #[config(default = "None")]
    pub embedding: Option<StateEmbeddingConfig>,
}

/// `pi(a|s) = softmax(FC_|A|(lrelu(E_p(s))))`: the embedding of ILPO's latent policy network,
/// followed by a linear action head.
#[derive(Module, Debug)]
pub struct BcPolicy {
    pub(crate) embedding: StateEmbedding,
    pub(crate) head: Linear,
    pub(crate) activation: LeakyRelu,
}

impl BcPolicyConfig {
    pub fn init(&self, device: &Device) -> BcPolicy {
        let embedding = self
            .embedding
            .clone()
            .unwrap_or_else(|| StateEmbeddingConfig::new(self.input_dim));
        BcPolicy {
            head: glorot_linear(embedding.output_dim, self.num_actions, device),
            activation: LeakyReluConfig::new()
                .with_negative_slope(embedding.negative_slope)
                .init(),
            embedding: embedding.init(device),
        }
    }
}

impl BcPolicy {
    /// Action logits `[batch, num_actions]`.
    pub fn forward(&self, states: Tensor<2>) -> Tensor<2> {
        let e = self.activation.forward(self.embedding.forward(states));
        self.head.forward(e)
    }

    /// Mean cross-entropy between the logits and the demonstrated actions.
    pub fn loss(&self, logits: Tensor<2>, actions: Tensor<1, Int>) -> Tensor<1> {
        cross_entropy(logits, actions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[test]
    #[allow(deprecated)]
    fn cross_entropy_falls_on_a_separable_batch() {
        let device = Device::ndarray().autodiff();
        device.seed(0);
        let mut policy = BcPolicyConfig::new(2, 2).init(&device);
        let states =
            Tensor::<2>::from_floats([[1.0, 0.0], [0.0, 1.0], [0.9, 0.1], [0.1, 0.8]], &device);
        let actions = Tensor::<1, Int>::from_ints([0, 1, 0, 1], &device);
        let mut optim = AdamConfig::new().init();
        let mut losses = Vec::new();
        for _ in 0..50 {
            let loss = policy.loss(policy.forward(states.clone()), actions.clone());
            losses.push(loss.clone().into_scalar::<f32>());
            let grads = GradientsParams::from_grads(loss.backward(), &policy);
            policy = optim.step(1e-2, policy, grads);
        }
        assert!(
            losses[49] < 0.1 * losses[0],
            "loss {} -> {}",
            losses[0],
            losses[49]
        );
    }
}
