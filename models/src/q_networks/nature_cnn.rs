//! The convolutional Q-network of Mnih et al. (2015), used on image observations.

use crate::MatmulConv;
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
    /// Image height in pixels (at least [`NatureCnnConfig::min_side`]).
    #[config(default = 84)]
    pub height: usize,
    /// Image width in pixels (at least [`NatureCnnConfig::min_side`]).
    #[config(default = 84)]
    pub width: usize,
    /// Side of the first convolution's kernel (the paper's 8).
    #[config(default = 8)]
    pub first_kernel: usize,
    /// Stride of the first convolution (the paper's 4). A 6x6 kernel at stride 3 suits small
    /// pictures: a 45x45 one keeps a 4x4 last feature map instead of 2x2.
    #[config(default = 4)]
    pub first_stride: usize,
}

/// Conv 32 8x8/4 -> Conv 64 4x4/2 -> Conv 64 3x3/1 -> FC 512 -> FC |A|, ReLU between layers
/// (the first convolution's kernel and stride are configurable).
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
    /// The smallest image side the three valid convolutions leave a pixel of (36 for the
    /// paper's first convolution, 27 for 6x6 at stride 3).
    pub fn min_side(&self) -> usize {
        self.first_kernel + self.first_stride * 7
    }

    /// Side of the last feature map for an image side.
    fn last_side(&self, side: usize) -> usize {
        conv_out(
            conv_out(conv_out(side, self.first_kernel, self.first_stride), 4, 2),
            3,
            1,
        )
    }

    pub fn init(&self, device: &Device) -> NatureCnn {
        let min = self.min_side();
        assert!(
            self.height >= min && self.width >= min,
            "this NatureCnn needs images of at least {min}x{min} pixels, got {}x{}",
            self.height,
            self.width
        );
        let flat = 64 * self.last_side(self.height) * self.last_side(self.width);
        let (kernel, stride) = (self.first_kernel, self.first_stride);
        NatureCnn {
            conv1: Conv2dConfig::new([self.channels, 32], [kernel, kernel])
                .with_stride([stride, stride])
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
        let x = self.activation.forward(self.conv1.matmul_forward(images));
        let x = self.activation.forward(self.conv2.matmul_forward(x));
        let x = self.activation.forward(self.conv3.matmul_forward(x));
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

        let small = NatureCnnConfig::new(4)
            .with_height(45)
            .with_width(45)
            .with_first_kernel(6)
            .with_first_stride(3);
        assert_eq!((small.min_side(), small.last_side(45)), (27, 4));
        assert_eq!(small.last_side(small.min_side()), 1);
        let paper = NatureCnnConfig::new(4);
        assert_eq!((paper.min_side(), paper.last_side(84)), (36, 7));
        assert_eq!(paper.last_side(paper.min_side()), 1);
        let q = small
            .init(&device)
            .forward(Tensor::zeros([1, 3, 45, 45], &device));
        assert_eq!(q.dims(), [1, 4]);
    }
}
