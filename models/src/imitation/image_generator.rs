//! ILPO's generator for pictures (appendix A.4.2.1): the latent's code joins the embedding's
//! last feature map and transposed convolutions paint the predicted frame difference, each
//! reading the encoder's map of its size too (U-Net skip connections).

use super::one_hot::one_hot;
use crate::MatmulConv;
use crate::glorot::glorot_conv;
use crate::glorot_linear;
use burn::nn::conv::{ConvTranspose2d, ConvTranspose2dConfig};
use burn::nn::{LeakyRelu, Linear};
use burn::prelude::*;

/// `G(s, z)`: `d_1 = Deconv([lrelu(FC_120(onehot z)), lrelu(E_p(s))])`, then
/// `d_k = Deconv(lrelu([d_(k-1), e_(L-k+1)]))` where `e_i` is the encoder's i-th map; one
/// generator shared by all latents. Every 4x4 stride-2 layer doubles the side, so as many
/// layers as the encoder has take its last map back to the picture's size.
///
/// The skip connections go beyond A.4.2.1's plain stack (U-Net style): through a
/// one-pixel bottleneck alone, a transposed convolution cannot place a small sprite where it
/// moved (tested on a moving dot, which the plain stack averaged over both moves).
#[derive(Module, Debug)]
pub struct ImageLatentGenerator {
    latent_encoder: Linear,
    deconvs: Vec<ConvTranspose2d>,
    activation: LeakyRelu,
}

/// The shapes an [`ImageLatentGenerator`] joins.
#[derive(Debug, Clone)]
pub(crate) struct ImageGeneratorShape {
    pub num_latents: usize,
    pub latent_width: usize,
    /// Channels of the encoder's maps, first to last.
    pub encoder_widths: Vec<usize>,
    /// Channels of the picture, the last layer's output.
    pub channels: usize,
}

impl ImageGeneratorShape {
    pub(crate) fn init(&self, activation: LeakyRelu, device: &Device) -> ImageLatentGenerator {
        let layers = self.encoder_widths.len();
        // Layer k outputs the size of encoder map L-1-k: its width mirrors the encoder's.
        let outputs: Vec<usize> = (0..layers)
            .map(|k| match layers - 1 - k {
                0 => self.channels,
                i => self.encoder_widths[i - 1],
            })
            .collect();
        let deconvs = (0..layers)
            .map(|k| {
                let inputs = if k == 0 {
                    self.encoder_widths[layers - 1] + self.latent_width
                } else {
                    outputs[k - 1] + self.encoder_widths[layers - 1 - k]
                };
                ConvTranspose2dConfig::new([inputs, outputs[k]], [4, 4])
                    .with_stride([2, 2])
                    .with_padding([1, 1])
                    .with_initializer(glorot_conv(inputs, outputs[k], 4))
                    .init(device)
            })
            .collect();
        ImageLatentGenerator {
            latent_encoder: glorot_linear(self.num_latents, self.latent_width, device),
            deconvs,
            activation,
        }
    }
}

/// `[batch, c, h, w]` repeated for each of `n` latents: `[batch * n, c, h, w]`, latent-minor.
fn per_latent(maps: Tensor<4>, n: usize) -> Tensor<4> {
    let [batch, c, h, w] = maps.dims();
    maps.unsqueeze_dim::<5>(1)
        .repeat_dim(1, n)
        .reshape([batch * n, c, h, w])
}

impl ImageLatentGenerator {
    /// Predicted differences `[batch, |Z|, C * H * W]` (flat, as the pictures are) for every
    /// latent, from the encoder's maps ([`crate::ConvEncoder::feature_maps`]).
    pub(crate) fn forward(&self, maps: Vec<Tensor<4>>, num_latents: usize) -> Tensor<3> {
        let mut maps = maps;
        let bottleneck = self
            .activation
            .forward(maps.pop().expect("the encoder has at least one layer"));
        let [batch, _, h, w] = bottleneck.dims();
        let latents = Tensor::<1, Int>::arange(0..num_latents as i64, &bottleneck.device());
        let codes = self
            .activation
            .forward(self.latent_encoder.forward(one_hot(latents, num_latents)));
        let code_width = codes.dims()[1];
        let codes: Tensor<4> = codes
            .reshape([1, num_latents, code_width, 1, 1])
            .repeat_dim(0, batch)
            .repeat_dim(3, h)
            .repeat_dim(4, w)
            .reshape([batch * num_latents, code_width, h, w]);
        let mut x = self.deconvs[0].matmul_forward(Tensor::cat(
            vec![per_latent(bottleneck, num_latents), codes],
            1,
        ));
        for layer in &self.deconvs[1..] {
            let skip = per_latent(maps.pop().expect("one map per layer"), num_latents);
            x = layer.matmul_forward(self.activation.forward(Tensor::cat(vec![x, skip], 1)));
        }
        let [_, channels, height, width] = x.dims();
        x.reshape([batch, num_latents, channels * height * width])
    }
}
