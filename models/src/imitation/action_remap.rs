//! ILPO's action remapping network (§7.2.3, appendices A.4.1.1 and A.4.2.1):
//! `pi_xi(a | z, E_a(s))`, which turns the latent policy's choice into an action of the real
//! environment.

use super::cross_entropy::{cross_entropy, weighted_cross_entropy};
use super::one_hot::one_hot;
use crate::{ConvEncoderConfig, ObservationEncoder, glorot_linear};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear};
use burn::prelude::*;

/// Configuration of [`ActionRemapNetwork`].
#[derive(Config, Debug)]
pub struct ActionRemapNetworkConfig {
    /// Size of the state vector (of the flat picture, for pictures).
    pub state_dim: usize,
    /// Number of latent actions |Z|.
    pub num_latents: usize,
    /// Number of real actions |A|.
    pub num_actions: usize,
    /// Width of the one-hot latent's encoding.
    #[config(default = 256)]
    pub latent_width: usize,
    /// Widths of the two hidden layers.
    #[config(default = "[64, 32]")]
    pub hidden: [usize; 2],
    /// Leak of every leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
    /// A leaky ReLU after the second hidden layer too: the dissertation's code has one,
    /// A.4.1.1's text does not.
    #[config(default = false)]
    pub activate_second_hidden: bool,
    /// For pictures: the convolutional `E_a`; `None` for vector states.
    pub image: Option<ConvEncoderConfig>,
}

/// `pi_xi(a|z, s) = softmax(FC_|A|(FC_32(lrelu(FC_64(lrelu([FC_256(onehot z), E_a(s)]))))))`, with its
/// own state embedding `E_a` shaped like `E_p` (and `lrelu` after `FC_32` when
/// `activate_second_hidden`).
#[derive(Module, Debug)]
pub struct ActionRemapNetwork {
    pub(crate) embedding: ObservationEncoder,
    pub(crate) latent_encoder: Linear,
    pub(crate) fc1: Linear,
    pub(crate) fc2: Linear,
    pub(crate) output: Linear,
    pub(crate) activation: LeakyRelu,
    pub(crate) num_latents: usize,
    pub(crate) activate_second_hidden: bool,
}

impl ActionRemapNetworkConfig {
    /// The A.4.2.1 network for pictures: `E_a` as `encoder` (the same layers as `E_p`) and
    /// hidden layers of 64 and 64.
    pub fn image(encoder: ConvEncoderConfig, num_latents: usize, num_actions: usize) -> Self {
        Self::new(
            encoder.channels * encoder.height * encoder.width,
            num_latents,
            num_actions,
        )
        .with_hidden([64, 64])
        .with_image(Some(encoder))
    }

    /// Panics for pictures the encoder's layers do not fit (callers check).
    pub fn init(&self, device: &Device) -> ActionRemapNetwork {
        let (embedding, embedding_dim) = ObservationEncoder::build(
            self.state_dim,
            self.image.as_ref(),
            self.negative_slope,
            device,
        );
        ActionRemapNetwork {
            latent_encoder: glorot_linear(self.num_latents, self.latent_width, device),
            fc1: glorot_linear(self.latent_width + embedding_dim, self.hidden[0], device),
            fc2: glorot_linear(self.hidden[0], self.hidden[1], device),
            output: glorot_linear(self.hidden[1], self.num_actions, device),
            embedding,
            activation: LeakyReluConfig::new()
                .with_negative_slope(self.negative_slope)
                .init(),
            num_latents: self.num_latents,
            activate_second_hidden: self.activate_second_hidden,
        }
    }
}

impl ActionRemapNetwork {
    /// Action logits `[batch, |A|]` for states `[batch, dim]` and latents `[batch]`.
    pub fn forward(&self, states: Tensor<2>, latents: Tensor<1, Int>) -> Tensor<2> {
        let codes = self
            .latent_encoder
            .forward(one_hot(latents, self.num_latents));
        let x = Tensor::cat(vec![codes, self.embedding.forward(states)], 1);
        let x = self.activation.forward(x);
        let x = self.activation.forward(self.fc1.forward(x));
        let x = self.fc2.forward(x);
        let x = if self.activate_second_hidden {
            self.activation.forward(x)
        } else {
            x
        };
        self.output.forward(x)
    }

    /// Eq. 45: cross-entropy of the actions taken, given the latent each transition looked like.
    pub fn loss(
        &self,
        states: Tensor<2>,
        latents: Tensor<1, Int>,
        actions: Tensor<1, Int>,
    ) -> Tensor<1> {
        cross_entropy(self.forward(states, latents), actions)
    }

    /// Eq. 45 with a weight per transition. With weights `1 / p(a_i | s_i)` of the policy that
    /// acted, it is the cross-entropy the same transitions would give had every action been
    /// equally likely (see `ilpo::remap_actions`).
    pub fn weighted_loss(
        &self,
        states: Tensor<2>,
        latents: Tensor<1, Int>,
        actions: Tensor<1, Int>,
        weights: Tensor<1>,
    ) -> Tensor<1> {
        weighted_cross_entropy(self.forward(states, latents), actions, weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[test]
    #[allow(deprecated)]
    fn weighted_loss_with_equal_weights_is_the_loss_and_zero_weights_drop_transitions() {
        let device = Device::ndarray();
        let net = ActionRemapNetworkConfig::new(2, 3, 3).init(&device);
        let states = Tensor::<2>::from_floats([[0.5, -1.0], [1.0, 0.0], [0.0, 2.0]], &device);
        let latents = Tensor::<1, Int>::from_ints([0, 2, 1], &device);
        let actions = Tensor::<1, Int>::from_ints([1, 0, 2], &device);
        let value = |t: Tensor<1>| t.into_scalar::<f32>();
        let plain = value(net.loss(states.clone(), latents.clone(), actions.clone()));
        let equal = net.weighted_loss(
            states.clone(),
            latents.clone(),
            actions.clone(),
            Tensor::from_floats([2.0, 2.0, 2.0], &device),
        );
        assert!((value(equal) - plain).abs() < 1e-5);
        let first_only = net.weighted_loss(
            states.clone(),
            latents.clone(),
            actions.clone(),
            Tensor::from_floats([1.0, 0.0, 0.0], &device),
        );
        let alone = net.loss(
            states.narrow(0, 0, 1),
            latents.narrow(0, 0, 1),
            actions.narrow(0, 0, 1),
        );
        assert!((value(first_only) - value(alone)).abs() < 1e-5);
    }

    #[test]
    #[allow(deprecated)]
    fn learns_a_latent_to_action_mapping() {
        let device = Device::ndarray().autodiff();
        device.seed(1);
        let mut net = ActionRemapNetworkConfig::new(2, 3, 3).init(&device);
        let states =
            Tensor::<2>::from_floats([[0.1, 0.2], [0.3, -0.1], [-0.5, 0.5], [0.0, 0.0]], &device);
        let latents = Tensor::<1, Int>::from_ints([0, 1, 2, 1], &device);
        let actions = Tensor::<1, Int>::from_ints([2, 0, 1, 0], &device); // a = (z + 2) mod 3
        let mut optim = AdamConfig::new().init();
        for _ in 0..100 {
            let loss = net.loss(states.clone(), latents.clone(), actions.clone());
            let grads = GradientsParams::from_grads(loss.backward(), &net);
            net = optim.step(2e-3, net, grads);
        }
        let logits = net.valid().forward(states.inner(), latents.inner());
        let picked: Vec<i64> = logits
            .argmax(1)
            .squeeze_dim::<1>(1)
            .try_to_vec_as::<i64>()
            .unwrap();
        assert_eq!(picked, vec![2, 0, 1, 0]);
        // A single latent (|Z| = 1) works too.
        let single = ActionRemapNetworkConfig::new(2, 1, 3).init(&device);
        let logits = single.forward(Tensor::zeros([4, 2], &device), Tensor::zeros([4], &device));
        assert_eq!(logits.dims(), [4, 3]);
    }
}
