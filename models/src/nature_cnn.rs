//! The convolutional Q-network of Mnih et al. (2015), used on image observations.

use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig, Relu};
use burn::prelude::*;

/// Configuration of [`NatureCnn`].
#[derive(Config, Debug)]
pub struct NatureCnnConfig {
    /// Number of discrete actions (one Q-value each).
    pub num_actions: usize,
    /// Image channels.
    #[config(default = 3)]
    pub channels: usize,
    /// Image height in pixels (at least 36 for the three valid convolutions).
    #[config(default = 84)]
    pub height: usize,
    /// Image width in pixels (at least 36).
    #[config(default = 84)]
    pub width: usize,
}

/// Conv 32 8x8/4 -> Conv 64 4x4/2 -> Conv 64 3x3/1 -> FC 512 -> FC |A|, ReLU between layers.
#[derive(Module, Debug)]
pub struct NatureCnn {
    conv1: Conv2d,
    conv2: Conv2d,
    conv3: Conv2d,
    fc: Linear,
    output: Linear,
    activation: Relu,
}

/// Output size of a valid convolution.
fn conv_out(size: usize, kernel: usize, stride: usize) -> usize {
    (size - kernel) / stride + 1
}

impl NatureCnnConfig {
    pub fn init(&self, device: &Device) -> NatureCnn {
        assert!(
            self.height >= 36 && self.width >= 36,
            "NatureCnn needs images of at least 36x36 pixels, got {}x{}",
            self.height,
            self.width
        );
        let side = |s| conv_out(conv_out(conv_out(s, 8, 4), 4, 2), 3, 1);
        let flat = 64 * side(self.height) * side(self.width);
        NatureCnn {
            conv1: Conv2dConfig::new([self.channels, 32], [8, 8])
                .with_stride([4, 4])
                .init(device),
            conv2: Conv2dConfig::new([32, 64], [4, 4])
                .with_stride([2, 2])
                .init(device),
            conv3: Conv2dConfig::new([64, 64], [3, 3]).init(device),
            fc: LinearConfig::new(flat, 512).init(device),
            output: LinearConfig::new(512, self.num_actions).init(device),
            activation: Relu::new(),
        }
    }
}

impl NatureCnn {
    /// `[batch, channels, height, width]` images in [0, 1] to `[batch, num_actions]` Q-values.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<2> {
        let x = self.activation.forward(self.conv1.forward(images));
        let x = self.activation.forward(self.conv2.forward(x));
        let x = self.activation.forward(self.conv3.forward(x));
        let x = self.activation.forward(self.fc.forward(x.flatten(1, 3)));
        self.output.forward(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(deprecated)]
    fn maps_images_to_one_value_per_action() {
        let device = Device::ndarray();
        let net = NatureCnnConfig::new(4)
            .with_height(36)
            .with_width(40)
            .init(&device);
        let q = net.forward(Tensor::zeros([2, 3, 36, 40], &device));
        assert_eq!(q.dims(), [2, 4]);
    }
}
