//! BCO's two networks (appendices A.4.1.3 and A.4.2.2): an inverse dynamics model that labels
//! expert transitions with actions, and the policy cloned from those labels.

use super::cross_entropy::cross_entropy;
use crate::{ConvEncoderConfig, ObservationEncoder, glorot_linear};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear};
use burn::prelude::*;

/// Configuration of [`InverseDynamics`] and [`BcoPolicy`].
#[derive(Config, Debug)]
pub struct BcoNetworksConfig {
    /// Size of the state vector (of the flat picture, for pictures).
    pub state_dim: usize,
    /// Number of discrete actions.
    pub num_actions: usize,
    /// The policy's hidden widths after `E_p`.
    #[config(default = "[64, 32]")]
    pub policy_hidden: [usize; 2],
    /// Leak of every leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
    /// For pictures: the convolutional embedding; `None` for vector states.
    pub image: Option<ConvEncoderConfig>,
}

/// `f(a|s, s') = softmax(FC_|A|(lrelu([E_p(s), E_p(s')])))`: one embedding for both states.
#[derive(Module, Debug)]
pub struct InverseDynamics {
    pub(crate) embedding: ObservationEncoder,
    pub(crate) output: Linear,
    pub(crate) activation: LeakyRelu,
}

/// `pi(a|s) = softmax(FC_|A|(FC_32(lrelu(FC_64(E_p(s))))))`.
#[derive(Module, Debug)]
pub struct BcoPolicy {
    pub(crate) embedding: ObservationEncoder,
    pub(crate) fc1: Linear,
    pub(crate) fc2: Linear,
    pub(crate) output: Linear,
    pub(crate) activation: LeakyRelu,
}

impl BcoNetworksConfig {
    /// The A.4.2.2 networks for pictures: a small embedding `Conv_15 -> lrelu -> Conv_30`
    /// (BCO overfit with ILPO's), policy layers of 64 and 64.
    pub fn image(channels: usize, height: usize, width: usize, num_actions: usize) -> Self {
        Self::new(channels * height * width, num_actions)
            .with_policy_hidden([64, 64])
            .with_image(Some(ConvEncoderConfig::new(
                channels,
                height,
                width,
                vec![15, 30],
            )))
    }

    /// The embedding and its output size; panics for pictures the layers do not fit.
    fn embedding(&self, device: &Device) -> (ObservationEncoder, usize) {
        ObservationEncoder::build(
            self.state_dim,
            self.image.as_ref(),
            self.negative_slope,
            device,
        )
    }

    fn activation(&self) -> LeakyRelu {
        LeakyReluConfig::new()
            .with_negative_slope(self.negative_slope)
            .init()
    }

    pub fn init_inverse(&self, device: &Device) -> InverseDynamics {
        let (embedding, dim) = self.embedding(device);
        InverseDynamics {
            output: glorot_linear(2 * dim, self.num_actions, device),
            embedding,
            activation: self.activation(),
        }
    }

    pub fn init_policy(&self, device: &Device) -> BcoPolicy {
        let (embedding, dim) = self.embedding(device);
        let [h1, h2] = self.policy_hidden;
        BcoPolicy {
            fc1: glorot_linear(dim, h1, device),
            fc2: glorot_linear(h1, h2, device),
            output: glorot_linear(h2, self.num_actions, device),
            embedding,
            activation: self.activation(),
        }
    }
}

impl InverseDynamics {
    /// Action logits `[batch, |A|]` for the transitions `s -> s'`.
    pub fn forward(&self, states: Tensor<2>, next_states: Tensor<2>) -> Tensor<2> {
        let x = Tensor::cat(
            vec![
                self.embedding.forward(states),
                self.embedding.forward(next_states),
            ],
            1,
        );
        self.output.forward(self.activation.forward(x))
    }

    pub fn loss(
        &self,
        states: Tensor<2>,
        next_states: Tensor<2>,
        actions: Tensor<1, Int>,
    ) -> Tensor<1> {
        cross_entropy(self.forward(states, next_states), actions)
    }
}

impl BcoPolicy {
    /// Action logits `[batch, |A|]`.
    pub fn forward(&self, states: Tensor<2>) -> Tensor<2> {
        let x = self.embedding.forward(states);
        let x = self.activation.forward(self.fc1.forward(x));
        self.output.forward(self.fc2.forward(x))
    }

    pub fn loss(&self, states: Tensor<2>, actions: Tensor<1, Int>) -> Tensor<1> {
        cross_entropy(self.forward(states), actions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[test]
    #[allow(deprecated)]
    fn inverse_model_recovers_the_action_from_the_state_change() {
        let device = Device::ndarray().autodiff();
        device.seed(2);
        let config = BcoNetworksConfig::new(1, 2);
        let mut inverse = config.init_inverse(&device);
        let s = Tensor::<2>::from_floats([[0.0], [0.5], [-0.5], [1.0]], &device);
        let moves = Tensor::<2>::from_floats([[1.0], [-1.0], [1.0], [-1.0]], &device);
        let actions = Tensor::<1, Int>::from_ints([1, 0, 1, 0], &device);
        let mut optim = AdamConfig::new().init();
        for _ in 0..100 {
            let loss = inverse.loss(s.clone(), s.clone() + moves.clone(), actions.clone());
            let grads = GradientsParams::from_grads(loss.backward(), &inverse);
            inverse = optim.step(2e-3, inverse, grads);
        }
        let logits = inverse
            .valid()
            .forward(s.clone().inner(), (s + moves).inner());
        let picked: Vec<i64> = logits
            .argmax(1)
            .squeeze_dim::<1>(1)
            .try_to_vec_as::<i64>()
            .unwrap();
        assert_eq!(picked, vec![1, 0, 1, 0]);
        let policy = config.init_policy(&device);
        assert_eq!(
            policy.forward(Tensor::zeros([3, 1], &device)).dims(),
            [3, 2]
        );
    }
}
