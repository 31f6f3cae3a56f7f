//! ILPO's latent policy network (dissertation §7.2.2, appendices A.4.1.1 and A.4.2.1): a latent
//! forward model `G(E_p(s), z)` and a latent prior `pi(z|s)`, learned from observations alone.

use super::image_generator::{ImageGeneratorShape, ImageLatentGenerator};
use super::one_hot::one_hot;
use crate::{
    ConvEncoderConfig, ObservationEncoder, StateEmbeddingConfig, glorot_linear, glorot_part,
};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear};
use burn::prelude::*;
use burn::tensor::activation::softmax;
use serde::{Deserialize, Serialize};

/// Where step 2 measures which latent a transition looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LatentDistance {
    /// Eq. 43: `||s' - G(s, z)||` in state space.
    State,
    /// Eq. 44: `||E_p(s') - E_p(G(s, z))||` in the learned embedding.
    Embedding,
}

pub(crate) mod gradients;

/// Configuration of [`LatentPolicyNetwork`].
#[derive(Config, Debug)]
pub struct LatentPolicyNetworkConfig {
    /// Size of the state vector (of the flat picture, for pictures).
    pub state_dim: usize,
    /// Number of latent actions |Z| (independent of the number of real actions).
    pub num_latents: usize,
    /// Width of the one-hot latent's encoding and of the generator's first layer.
    #[config(default = 256)]
    pub latent_width: usize,
    /// Width of the generator's second layer.
    #[config(default = 128)]
    pub generator_hidden: usize,
    /// Leak of every leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
    /// For pictures: the convolutional `E_p`, mirrored by the generator's transposed
    /// convolutions; `None` for vector states.
    pub image: Option<ConvEncoderConfig>,
}

/// `G(s, z) = FC_dim(lrelu(FC_128(lrelu(FC_256([lrelu(FC_256(onehot z)), lrelu(E_p(s))])))))`,
/// one generator shared by all latents, as the dissertation's code builds it (every layer
/// initialised as TF-slim's). It predicts the state difference `s' - s`.
///
/// The first layer on the concatenation is computed as `W_z c(z) + W_s e(s) + b`, the same
/// function: each half is multiplied once per latent or once per state instead of once per
/// (state, latent) pair.
#[derive(Module, Debug)]
pub struct LatentGenerator {
    pub(crate) latent_encoder: Linear,
    pub(crate) fc1_latent: Linear,
    pub(crate) fc1_state: Linear,
    pub(crate) fc2: Linear,
    pub(crate) output: Linear,
    pub(crate) activation: LeakyRelu,
}

/// The generator's activations on the way to its predictions, which the hand-written backward
/// pass (`gradients.rs`) reads.
struct GeneratorPass {
    /// `FC_256(onehot z)` and its leaky ReLU, `[Z, h]`.
    latent_pre: Tensor<2>,
    latent_codes: Tensor<2>,
    /// The first layer on the concatenation, before its leaky ReLU, `[B * Z, h]` (row
    /// `b * Z + z` is state `b` with latent `z`).
    first_pre: Tensor<2>,
    first: Tensor<2>,
    /// The second layer before and after its leaky ReLU, `[B * Z, 128]`.
    second_pre: Tensor<2>,
    second: Tensor<2>,
    /// Predicted differences `[B, Z, dim]`.
    deltas: Tensor<3>,
}

impl LatentGenerator {
    /// Predicted differences `[batch, |Z|, dim]` for every latent, from `lrelu(E_p(s))`.
    fn forward(&self, embedded: Tensor<2>, num_latents: usize) -> Tensor<3> {
        self.pass(embedded, num_latents).deltas
    }

    fn pass(&self, embedded: Tensor<2>, num_latents: usize) -> GeneratorPass {
        let batch = embedded.dims()[0];
        let latents = Tensor::<1, Int>::arange(0..num_latents as i64, &embedded.device());
        let latent_pre = self.latent_encoder.forward(one_hot(latents, num_latents));
        let latent_codes = self.activation.forward(latent_pre.clone());
        let codes = self.fc1_latent.forward(latent_codes.clone()); // [Z, h]
        let states = self.fc1_state.forward(embedded); // [B, h]
        let x: Tensor<3> = states.unsqueeze_dim::<3>(1) + codes.unsqueeze_dim::<3>(0); // [B, Z, h]
        let width = x.dims()[2];
        let first_pre = x.reshape([batch * num_latents, width]);
        let first = self.activation.forward(first_pre.clone());
        let second_pre = self.fc2.forward(first.clone());
        let second = self.activation.forward(second_pre.clone());
        let out = self.output.forward(second.clone());
        let dim = out.dims()[1];
        GeneratorPass {
            latent_pre,
            latent_codes,
            first_pre,
            first,
            second_pre,
            second,
            deltas: out.reshape([batch, num_latents, dim]),
        }
    }
}

/// The generator that fits the observations.
#[derive(Module, Debug)]
#[allow(clippy::large_enum_variant)] // built once per network; no boxing needed
pub(crate) enum Generator {
    Vector(LatentGenerator),
    Image(ImageLatentGenerator),
}

/// The latent policy network: embedding `E_p`, generator `G` and prior `pi(z|s)`. For pictures
/// every tensor of states is flat, `[batch, C * H * W]`, and so are the predicted differences.
#[derive(Module, Debug)]
pub struct LatentPolicyNetwork {
    pub(crate) embedding: ObservationEncoder,
    pub(crate) generator: Generator,
    pub(crate) prior: Linear,
    pub(crate) activation: LeakyRelu,
    pub(crate) num_latents: usize,
    pub(crate) state_dim: usize,
}

/// What the network predicts for a batch of states.
#[derive(Debug, Clone)]
pub struct LatentPrediction {
    /// `G(s, z)`: predicted `s' - s`, `[batch, |Z|, dim]`.
    pub deltas: Tensor<3>,
    /// Logits of `pi(z|s)`, `[batch, |Z|]`.
    pub prior_logits: Tensor<2>,
}

/// The two losses of eq. 42 (each `[1]`; `[S]`, one per member, from an ensemble).
#[derive(Debug, Clone)]
pub struct LatentPolicyLosses {
    /// Eq. 38: batch mean of `min_z ||Delta - G(s, z)||^2`; trains the generator and `E_p`.
    pub min: Tensor<1>,
    /// Eq. 41: batch mean of `||Delta - sum_z pi(z|s) stopgrad(G(s, z))||^2`; trains the prior
    /// (and `E_p` through it), never the generator.
    pub expectation: Tensor<1>,
}

impl LatentPolicyNetworkConfig {
    /// The A.4.2.1 network for pictures: `E_p` as [`ConvEncoderConfig::ilpo`], a 120-wide
    /// latent code, and transposed convolutions mirroring `E_p` back to the picture's size.
    pub fn image(encoder: ConvEncoderConfig, num_latents: usize) -> Self {
        Self::new(
            encoder.channels * encoder.height * encoder.width,
            num_latents,
        )
        .with_latent_width(120)
        .with_image(Some(encoder))
    }

    /// Panics for |Z| = 0 or pictures the encoder's layers do not fit (callers check both).
    pub fn init(&self, device: &Device) -> LatentPolicyNetwork {
        assert!(
            self.num_latents > 0,
            "ILPO needs at least one latent action"
        );
        let activation = LeakyReluConfig::new()
            .with_negative_slope(self.negative_slope)
            .init();
        if let Some(encoder) = &self.image {
            return self.init_image(encoder, activation, device);
        }
        let embedding =
            StateEmbeddingConfig::new(self.state_dim).with_negative_slope(self.negative_slope);
        let concatenated = self.latent_width + embedding.output_dim;
        LatentPolicyNetwork {
            generator: Generator::Vector(LatentGenerator {
                latent_encoder: glorot_linear(self.num_latents, self.latent_width, device),
                fc1_latent: glorot_part(
                    self.latent_width,
                    concatenated,
                    self.latent_width,
                    false,
                    device,
                ),
                fc1_state: glorot_part(
                    embedding.output_dim,
                    concatenated,
                    self.latent_width,
                    true,
                    device,
                ),
                fc2: glorot_linear(self.latent_width, self.generator_hidden, device),
                output: glorot_linear(self.generator_hidden, self.state_dim, device),
                activation: activation.clone(),
            }),
            prior: glorot_linear(embedding.output_dim, self.num_latents, device),
            embedding: embedding.init(device).into(),
            activation,
            num_latents: self.num_latents,
            state_dim: self.state_dim,
        }
    }

    fn init_image(
        &self,
        encoder: &ConvEncoderConfig,
        activation: LeakyRelu,
        device: &Device,
    ) -> LatentPolicyNetwork {
        let encoder = encoder.clone().with_negative_slope(self.negative_slope);
        let dim = encoder
            .output_dim()
            .unwrap_or_else(|reason| panic!("{reason}"));
        let shape = ImageGeneratorShape {
            num_latents: self.num_latents,
            latent_width: self.latent_width,
            encoder_widths: encoder.widths.clone(),
            channels: encoder.channels,
        };
        LatentPolicyNetwork {
            generator: Generator::Image(shape.init(activation.clone(), device)),
            prior: glorot_linear(dim, self.num_latents, device),
            embedding: encoder.init(device).into(),
            activation,
            num_latents: self.num_latents,
            state_dim: self.state_dim,
        }
    }
}

impl LatentPolicyNetwork {
    pub fn num_latents(&self) -> usize {
        self.num_latents
    }

    /// Size of the (flat) states it takes.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// Generator outputs and prior logits for `[batch, dim]` states.
    pub fn forward(&self, states: Tensor<2>) -> LatentPrediction {
        match (&self.embedding, &self.generator) {
            (ObservationEncoder::Image(encoder), Generator::Image(generator)) => {
                let maps = encoder.feature_maps(encoder.unflatten(states));
                let last = maps.last().expect("at least one layer").clone();
                let embedded = self.activation.forward(last.flatten(1, 3));
                LatentPrediction {
                    deltas: generator.forward(maps, self.num_latents),
                    prior_logits: self.prior.forward(embedded),
                }
            }
            (_, Generator::Vector(generator)) => {
                let embedded = self.activation.forward(self.embedding.forward(states));
                LatentPrediction {
                    deltas: generator.forward(embedded.clone(), self.num_latents),
                    prior_logits: self.prior.forward(embedded),
                }
            }
            (ObservationEncoder::Vector(_), Generator::Image(_)) => {
                unreachable!("the config builds an image generator with an image encoder")
            }
        }
    }

    /// `E_p(s)`, the embedding eq. 44 measures distances in.
    pub fn embed(&self, states: Tensor<2>) -> Tensor<2> {
        self.embedding.forward(states)
    }

    /// The losses of eq. 38 and 41 for `(s, s')` pairs.
    pub fn losses(&self, states: Tensor<2>, next_states: Tensor<2>) -> LatentPolicyLosses {
        let prediction = self.forward(states.clone());
        let delta = (next_states - states).unsqueeze_dim::<3>(1); // [B, 1, D]
        let errors: Tensor<2> = (delta.clone() - prediction.deltas.clone())
            .powf_scalar(2.0)
            .sum_dim(2)
            .squeeze_dim(2); // [B, Z]
        let min = errors.min_dim(1).mean();
        let probs = softmax(prediction.prior_logits, 1).unsqueeze_dim::<3>(2); // [B, Z, 1]
        let expected = (probs * prediction.deltas.detach()).sum_dim(1); // [B, 1, D]
        let expectation = (delta - expected).powf_scalar(2.0).sum_dim(2).mean();
        LatentPolicyLosses { min, expectation }
    }

    /// The latent whose predicted next state is closest to the observed one, per transition,
    /// measured as `distance` says.
    pub fn closest_latent(
        &self,
        states: Tensor<2>,
        next_states: Tensor<2>,
        distance: LatentDistance,
    ) -> Tensor<1, Int> {
        let [batch, dim] = states.dims();
        let z = self.num_latents;
        let predicted = self.forward(states.clone()).deltas + states.unsqueeze_dim::<3>(1); // [B, Z, D]
        let distances: Tensor<2> = if distance == LatentDistance::Embedding {
            let predicted = self.embed(predicted.reshape([batch * z, dim]));
            let width = predicted.dims()[1];
            let observed = self.embed(next_states).unsqueeze_dim::<3>(1);
            (predicted.reshape([batch, z, width]) - observed)
                .powf_scalar(2.0)
                .sum_dim(2)
                .squeeze_dim(2)
        } else {
            (predicted - next_states.unsqueeze_dim::<3>(1))
                .powf_scalar(2.0)
                .sum_dim(2)
                .squeeze_dim(2)
        };
        distances.argmin(1).squeeze_dim(1)
    }

    /// Logits of `pi(z|s)`, `[batch, |Z|]` (the generator is not run).
    pub fn prior_logits(&self, states: Tensor<2>) -> Tensor<2> {
        let embedded = self.activation.forward(self.embedding.forward(states));
        self.prior.forward(embedded)
    }

    /// The most likely latent `argmax_z pi(z|s)` per state (the generator is not run).
    pub fn greedy_latent(&self, states: Tensor<2>) -> Tensor<1, Int> {
        self.prior_logits(states).argmax(1).squeeze_dim(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray().autodiff()
    }

    #[test]
    fn shapes_follow_the_latent_count() {
        let device = device();
        for latents in [1, 3] {
            let net = LatentPolicyNetworkConfig::new(4, latents).init(&device);
            let p = net.forward(Tensor::zeros([5, 4], &device));
            assert_eq!(p.deltas.dims(), [5, latents, 4]);
            assert_eq!(p.prior_logits.dims(), [5, latents]);
            let (s, next) = (
                Tensor::zeros([5, 4], &device),
                Tensor::ones([5, 4], &device),
            );
            assert_eq!(
                net.closest_latent(s, next, LatentDistance::Embedding)
                    .dims(),
                [5]
            );
        }
    }

    /// 3x8x8 pictures with one lit pixel on row 4 at `column`.
    fn dot_picture(column: usize) -> Vec<f32> {
        let mut picture = vec![0.0; 3 * 8 * 8];
        picture[4 * 8 + column] = 1.0;
        picture
    }

    #[test]
    fn picture_networks_predict_frame_differences_of_the_picture_size() {
        let device = device();
        let encoder = ConvEncoderConfig::new(3, 8, 8, vec![4, 8, 8]);
        let net = LatentPolicyNetworkConfig::image(encoder, 3).init(&device);
        let p = net.forward(Tensor::zeros([2, 3 * 8 * 8], &device));
        assert_eq!(p.deltas.dims(), [2, 3, 3 * 8 * 8]);
        assert_eq!(p.prior_logits.dims(), [2, 3]);
        assert_eq!(net.embed(Tensor::zeros([2, 192], &device)).dims(), [2, 8]);
    }

    #[test]
    fn a_picture_network_learns_where_a_dot_moves() {
        // A dot left of the middle steps left, one right of it steps right.
        let device = device();
        device.seed(2);
        let columns = [1usize, 2, 3, 4, 5, 6];
        let next_column = |c: usize| if c < 4 { c - 1 } else { c + 1 };
        let stack = |f: &dyn Fn(usize) -> Vec<f32>| {
            let values: Vec<f32> = columns.iter().flat_map(|&c| f(c)).collect();
            Tensor::<1>::from_floats(values.as_slice(), &device).reshape([6, 192])
        };
        let states = stack(&dot_picture);
        let next = stack(&|c| dot_picture(next_column(c)));
        let encoder = ConvEncoderConfig::new(3, 8, 8, vec![8, 16, 16]);
        let mut net = LatentPolicyNetworkConfig::image(encoder, 2).init(&device);
        let mut optim = AdamConfig::new().with_beta_1(0.5).init();
        for _ in 0..300 {
            let losses = net.losses(states.clone(), next.clone());
            let grads =
                GradientsParams::from_grads((losses.min + losses.expectation).backward(), &net);
            net = optim.step(2e-3, net, grads);
        }
        let net = net.valid();
        let (s, next) = (states.inner(), next.inner());
        // Predicting "the dot leaves" without where it goes would leave an error of 1.
        let losses = net.losses(s.clone(), next.clone());
        assert!(losses.min.into_scalar::<f32>() < 0.1);
        assert!(losses.expectation.into_scalar::<f32>() < 0.2);
        let picked: Vec<i64> = net.greedy_latent(s.clone()).try_to_vec_as::<i64>().unwrap();
        let closest: Vec<i64> = net
            .closest_latent(s, next, LatentDistance::Embedding)
            .try_to_vec_as::<i64>()
            .unwrap();
        assert_eq!(picked, closest);
    }

    #[test]
    fn expectation_loss_gives_the_generator_no_gradient() {
        let device = device();
        let net = LatentPolicyNetworkConfig::new(3, 2).init(&device);
        let s = Tensor::<2>::from_floats([[0.1, 0.2, 0.3], [1.0, -1.0, 0.5]], &device);
        let next = s.clone() + 0.5;
        let mut grads = net.losses(s.clone(), next.clone()).expectation.backward();
        let generator = GradientsParams::from_module(&mut grads, &net.generator);
        assert_eq!(generator.len(), 0, "L_exp reached the generator");
        let prior = GradientsParams::from_module(&mut grads, &net.prior);
        assert!(!prior.is_empty(), "L_exp trains the prior");
        let embedding = GradientsParams::from_module(&mut grads, &net.embedding);
        assert!(!embedding.is_empty(), "L_exp trains E_p through the prior");

        let mut grads = net.losses(s, next).min.backward();
        assert!(!GradientsParams::from_module(&mut grads, &net.generator).is_empty());
        assert_eq!(
            GradientsParams::from_module(&mut grads, &net.prior).len(),
            0
        );
    }

    #[test]
    fn learns_two_transition_modes_and_which_one_each_state_takes() {
        // States on a line; state x > 0 always moves +1, x < 0 always moves -1.
        let device = device();
        device.seed(0);
        let xs: Vec<f32> = (0..32)
            .map(|i| i as f32 / 16.0 - 1.0 + 1.0 / 32.0)
            .collect();
        let states = Tensor::<1>::from_floats(xs.as_slice(), &device).reshape([32, 1]);
        let moves = states.clone().sign();
        let next = states.clone() + moves.clone();
        let mut net = LatentPolicyNetworkConfig::new(1, 2).init(&device);
        let mut optim = AdamConfig::new().with_beta_1(0.5).init();
        for _ in 0..400 {
            let losses = net.losses(states.clone(), next.clone());
            let grads =
                GradientsParams::from_grads((losses.min + losses.expectation).backward(), &net);
            net = optim.step(1e-3, net, grads);
        }
        let net = net.valid();
        let (s, next) = (states.inner(), next.inner());
        let losses = net.losses(s.clone(), next.clone());
        assert!(losses.min.into_scalar::<f32>() < 0.01);
        assert!(losses.expectation.into_scalar::<f32>() < 0.05);
        // The latent the prior picks is the one whose prediction matches the observed move.
        let picked: Vec<i64> = net.greedy_latent(s.clone()).try_to_vec_as::<i64>().unwrap();
        let closest: Vec<i64> = net
            .closest_latent(s, next, LatentDistance::State)
            .try_to_vec_as::<i64>()
            .unwrap();
        assert_eq!(picked, closest);
        assert!(
            picked.contains(&0) && picked.contains(&1),
            "both latents in use: {picked:?}"
        );
    }
}
