//! The convolutional state embedding of appendix A.4.2: 4x4 stride-2 convolutions with leaky
//! ReLUs between them, each halving the picture's side.

use crate::MatmulConv;
use crate::glorot::glorot_conv;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig, PaddingConfig2d};
use burn::prelude::*;

/// Configuration of [`ConvEncoder`].
#[derive(Config, Debug)]
pub struct ConvEncoderConfig {
    /// Channels of the input pictures.
    pub channels: usize,
    /// Height of the input pictures; a multiple of `2^layers`.
    pub height: usize,
    /// Width of the input pictures; a multiple of `2^layers`.
    pub width: usize,
    /// Output channels of each convolution, first to last.
    pub widths: Vec<usize>,
    /// Leak of the leaky ReLUs.
    #[config(default = 0.2)]
    pub negative_slope: f64,
}

/// `Conv_w1 -> lrelu -> Conv_w2 -> ... -> Conv_wn` on `[batch, C, H, W]` pictures, read out
/// flat. No activation on the output: callers apply their own (as [`crate::StateEmbedding`]).
#[derive(Module, Debug)]
pub struct ConvEncoder {
    convs: Vec<Conv2d>,
    activation: LeakyRelu,
    channels: usize,
    height: usize,
    width: usize,
}

/// A 4x4 stride-2 layer with one pixel of padding maps a side `n` to `n / 2`.
const STRIDE: usize = 2;

impl ConvEncoderConfig {
    /// The A.4.2 ILPO embedding: convolutions of 30, 60, then 120 channels, as many as halve
    /// the shorter side down to one pixel (six for 64x64).
    pub fn ilpo(channels: usize, height: usize, width: usize) -> Self {
        let layers = halvings_to_one(height.min(width));
        let widths = [30, 60]
            .into_iter()
            .chain(std::iter::repeat(120))
            .take(layers)
            .collect();
        Self::new(channels, height, width, widths)
    }

    /// The side of the last feature map, or why the pictures do not fit the layers.
    pub fn output_side(&self) -> Result<[usize; 2], String> {
        if self.widths.is_empty() {
            return Err("a convolutional encoder needs at least one layer".into());
        }
        let factor = STRIDE.pow(self.widths.len() as u32);
        if !self.height.is_multiple_of(factor)
            || !self.width.is_multiple_of(factor)
            || self.height == 0
        {
            return Err(format!(
                "pictures of {}x{} do not halve evenly through {} stride-2 layers (need multiples of {factor})",
                self.height,
                self.width,
                self.widths.len()
            ));
        }
        Ok([self.height / factor, self.width / factor])
    }

    /// Size of the flat output.
    pub fn output_dim(&self) -> Result<usize, String> {
        let [h, w] = self.output_side()?;
        Ok(h * w * self.widths.last().copied().unwrap_or(0))
    }

    /// Panics if the pictures do not fit the layers: check [`Self::output_side`] first.
    pub fn init(&self, device: &Device) -> ConvEncoder {
        if let Err(reason) = self.output_side() {
            panic!("{reason}");
        }
        let mut inputs = self.channels;
        let convs = self
            .widths
            .iter()
            .map(|&out| {
                let conv = Conv2dConfig::new([inputs, out], [4, 4])
                    .with_stride([STRIDE, STRIDE])
                    .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
                    .with_initializer(glorot_conv(inputs, out, 4))
                    .init(device);
                inputs = out;
                conv
            })
            .collect();
        ConvEncoder {
            convs,
            activation: LeakyReluConfig::new()
                .with_negative_slope(self.negative_slope)
                .init(),
            channels: self.channels,
            height: self.height,
            width: self.width,
        }
    }
}

/// How many halvings take `side` to 1 (at least one).
fn halvings_to_one(side: usize) -> usize {
    (side.max(2) as f64).log2().floor() as usize
}

impl ConvEncoder {
    /// `[batch, C, H, W]` pictures to the last layer's features `[batch, C', H', W']`.
    pub fn features(&self, images: Tensor<4>) -> Tensor<4> {
        self.feature_maps(images).pop().expect("at least one layer")
    }

    /// Every layer's output, first to last: the activated maps a generator's skip connections
    /// read, then the last layer's features (not activated).
    pub fn feature_maps(&self, images: Tensor<4>) -> Vec<Tensor<4>> {
        let last = self.convs.len() - 1;
        let mut maps: Vec<Tensor<4>> = Vec::with_capacity(self.convs.len());
        for (i, conv) in self.convs.iter().enumerate() {
            let x = conv.matmul_forward(maps.last().cloned().unwrap_or_else(|| images.clone()));
            maps.push(if i < last {
                self.activation.forward(x)
            } else {
                x
            });
        }
        maps
    }

    /// `[batch, C * H * W]` flat pictures as `[batch, C, H, W]`.
    pub fn unflatten(&self, flat: Tensor<2>) -> Tensor<4> {
        let batch = flat.dims()[0];
        flat.reshape([batch, self.channels, self.height, self.width])
    }

    /// Pictures flattened to `[batch, C * H * W]` (as [`crate::ObservationBatch::flatten`]
    /// lays them out) to flat features `[batch, output_dim]`.
    pub fn forward(&self, flat: Tensor<2>) -> Tensor<2> {
        self.features(self.unflatten(flat)).flatten(1, 3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    #[test]
    fn the_ilpo_stack_halves_to_one_pixel() {
        let config = ConvEncoderConfig::ilpo(3, 64, 64);
        assert_eq!(config.widths, vec![30, 60, 120, 120, 120, 120]);
        assert_eq!(config.output_side().unwrap(), [1, 1]);
        assert_eq!(ConvEncoderConfig::ilpo(3, 32, 32).widths.len(), 5);
        let encoder = config.init(&device());
        let out = encoder.forward(Tensor::zeros([2, 3 * 64 * 64], &device()));
        assert_eq!(out.dims(), [2, 120]);
    }

    #[test]
    fn pictures_that_do_not_halve_evenly_are_refused() {
        let config = ConvEncoderConfig::new(3, 20, 20, vec![15, 30, 60]);
        assert!(config.output_side().unwrap_err().contains("multiples of 8"));
        let ok = ConvEncoderConfig::new(3, 64, 64, vec![15, 30]);
        assert_eq!(ok.output_dim().unwrap(), 16 * 16 * 30);
    }
}
