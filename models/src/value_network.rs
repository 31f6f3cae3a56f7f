//! PVO's value network (dissertation §6.3, appendix A.3): the value of an image observation,
//! learned from expert observations alone.

use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::prelude::*;

/// Configuration of [`ValueNetwork`]; the defaults are appendix A.3's.
#[derive(Config, Debug)]
pub struct ValueNetworkConfig {
    /// Image channels.
    pub channels: usize,
    /// Image height in pixels.
    pub height: usize,
    /// Image width in pixels.
    pub width: usize,
    /// Filters of the five stride-2 convolutions.
    #[config(default = "[64, 128, 256, 256, 256]")]
    pub filters: [usize; 5],
    /// Kernel sides of the five convolutions; each is capped at the side of its input, so the
    /// network also fits images smaller than the appendix's kernels.
    #[config(default = "[16, 8, 4, 2, 1]")]
    pub kernels: [usize; 5],
    /// Width of the three hidden fully-connected layers.
    #[config(default = 32)]
    pub hidden: usize,
    /// Leak of every leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
}

/// `V(s) = FC_1(lrelu(FC_32(lrelu(FC_32(lrelu(FC_32(flatten(conv5(...conv1(s)))))))))`, every
/// convolution stride 2 with "same" padding (each halves the image, rounding up) and followed by
/// a leaky ReLU.
#[derive(Module, Debug)]
pub struct ValueNetwork {
    convolutions: Vec<Conv2d>,
    hidden: Vec<Linear>,
    output: Linear,
    activation: LeakyRelu,
    channels: usize,
    height: usize,
    width: usize,
}

impl ValueNetworkConfig {
    /// The network; a config with an empty image or a zero width is an error naming it.
    pub fn try_init(&self, device: &Device) -> Result<ValueNetwork, String> {
        if self.channels == 0 || self.height == 0 || self.width == 0 {
            return Err(format!(
                "the value network needs a non-empty image, got {}x{}x{}",
                self.height, self.width, self.channels
            ));
        }
        if self.hidden == 0 || self.filters.contains(&0) || self.kernels.contains(&0) {
            return Err(
                "the value network's filters, kernels and hidden width must be >= 1".into(),
            );
        }
        let mut convolutions = Vec::new();
        let (mut height, mut width, mut channels) = (self.height, self.width, self.channels);
        for (&filters, &kernel) in self.filters.iter().zip(&self.kernels) {
            let kernel = [kernel.min(height), kernel.min(width)];
            convolutions.push(
                Conv2dConfig::new([channels, filters], kernel)
                    .with_stride([2, 2])
                    .with_padding(PaddingConfig2d::Same)
                    .init(device),
            );
            (height, width, channels) = (height.div_ceil(2), width.div_ceil(2), filters);
        }
        let flat = channels * height * width;
        let hidden = (0..3)
            .map(|i| {
                let input = if i == 0 { flat } else { self.hidden };
                LinearConfig::new(input, self.hidden).init(device)
            })
            .collect();
        Ok(ValueNetwork {
            convolutions,
            hidden,
            output: LinearConfig::new(self.hidden, 1).init(device),
            activation: LeakyReluConfig::new()
                .with_negative_slope(self.negative_slope)
                .init(),
            channels: self.channels,
            height: self.height,
            width: self.width,
        })
    }
}

impl ValueNetwork {
    /// The image size it was built for: `(channels, height, width)`.
    pub fn input_size(&self) -> (usize, usize, usize) {
        (self.channels, self.height, self.width)
    }

    /// `[batch, channels, height, width]` images in [0, 1] to `[batch]` values.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<1> {
        let mut x = images;
        for convolution in &self.convolutions {
            x = self.activation.forward(convolution.forward(x));
        }
        let mut x: Tensor<2> = x.flatten(1, 3);
        for layer in &self.hidden {
            x = self.activation.forward(layer.forward(x));
        }
        self.output.forward(x).flatten::<1>(0, 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    #[test]
    fn one_value_per_image_for_small_and_large_images() {
        let device = device();
        for (height, width) in [(8, 8), (20, 20), (50, 50), (37, 64)] {
            let net = ValueNetworkConfig::new(3, height, width)
                .try_init(&device)
                .unwrap();
            let images = Tensor::<4>::zeros([2, 3, height, width], &device);
            assert_eq!(net.forward(images).dims(), [2], "{height}x{width}");
        }
    }

    #[test]
    fn kernels_are_the_appendix_s_where_the_image_allows() {
        let net = ValueNetworkConfig::new(3, 64, 64)
            .try_init(&device())
            .unwrap();
        let kernels: Vec<[usize; 2]> = net.convolutions.iter().map(|c| c.kernel_size).collect();
        assert_eq!(kernels, vec![[16, 16], [8, 8], [4, 4], [2, 2], [1, 1]]);
        let small = ValueNetworkConfig::new(3, 8, 8)
            .try_init(&device())
            .unwrap();
        assert_eq!(small.convolutions[0].kernel_size, [8, 8]);
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(
            ValueNetworkConfig::new(3, 0, 8)
                .try_init(&device())
                .is_err()
        );
        assert!(
            ValueNetworkConfig::new(3, 8, 8)
                .with_hidden(0)
                .try_init(&device())
                .is_err()
        );
    }

    #[test]
    fn learns_to_value_brighter_images_higher() {
        let device = device().autodiff();
        device.seed(0);
        let mut net = ValueNetworkConfig::new(1, 8, 8)
            .with_filters([8, 8, 8, 8, 8])
            .try_init(&device)
            .unwrap();
        let brightness = [0.0f32, 0.25, 0.5, 0.75, 1.0];
        let images = Tensor::cat(
            brightness
                .iter()
                .map(|&b| Tensor::<4>::full([1, 1, 8, 8], b, &device))
                .collect(),
            0,
        );
        let targets = Tensor::<1>::from_floats(brightness, &device);
        let mut optim = AdamConfig::new().init();
        let loss = |net: &ValueNetwork| {
            (net.forward(images.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean()
        };
        let first: f32 = loss(&net).into_scalar();
        for _ in 0..200 {
            let grads = GradientsParams::from_grads(loss(&net).backward(), &net);
            net = optim.step(1e-3, net, grads);
        }
        let last: f32 = loss(&net).into_scalar();
        assert!(last < 0.1 * first && last < 1e-2, "{first} -> {last}");
    }
}
