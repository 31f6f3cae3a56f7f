//! One tower of CDPR's twin network (dissertation §5.4.1, appendix A.2): an image to a 100-number
//! embedding, `Conv1 -> maxpool -> Conv2 -> maxpool -> FC1 -> FC2`, with batch normalisation then
//! ELU after Conv1, Conv2 and FC1.

use super::fast_elu::elu;
use crate::MatmulConv;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{MaxPool2d, MaxPool2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, Elu, EluConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::prelude::*;

/// Side and stride of both max pools (A.2: 3x3, stride 2).
const POOL: (usize, usize) = (3, 2);

/// Configuration of [`EmbeddingTower`]; the defaults are appendix A.2's.
#[derive(Config, Debug)]
pub struct EmbeddingTowerConfig {
    /// Image channels.
    pub channels: usize,
    /// Image height in pixels.
    pub height: usize,
    /// Image width in pixels.
    pub width: usize,
    /// Conv1: 64 filters of 11x11 at stride 4.
    #[config(default = 64)]
    pub conv1_filters: usize,
    #[config(default = 11)]
    pub conv1_kernel: usize,
    #[config(default = 4)]
    pub conv1_stride: usize,
    /// Conv2: 192 filters of 5x5 at stride 2.
    #[config(default = 192)]
    pub conv2_filters: usize,
    #[config(default = 5)]
    pub conv2_kernel: usize,
    #[config(default = 2)]
    pub conv2_stride: usize,
    /// FC1's width.
    #[config(default = 400)]
    pub hidden: usize,
    /// FC2's width: the embedding's size.
    #[config(default = 100)]
    pub embedding: usize,
}

/// The tower. Every convolution and pool is padded by half its kernel, so the appendix's layers
/// also fit the small pictures of the rooms task (60x60 gives maps of 15, 8, 4 and 2 pixels);
/// unpadded, a 60x60 picture would vanish before the second pool.
#[derive(Module, Debug)]
pub struct EmbeddingTower {
    conv1: Conv2d,
    norm1: BatchNorm,
    conv2: Conv2d,
    norm2: BatchNorm,
    pool: MaxPool2d,
    fc1: Linear,
    norm3: BatchNorm,
    fc2: Linear,
    activation: Elu,
    #[module(skip)]
    config: EmbeddingTowerConfig,
}

/// The side of a map after a layer of `kernel` and `stride` padded by `kernel / 2`.
fn padded_output(side: usize, kernel: usize, stride: usize) -> usize {
    (side + 2 * (kernel / 2) - kernel) / stride + 1
}

fn half_kernel_padding(kernel: usize) -> PaddingConfig2d {
    let p = kernel / 2;
    PaddingConfig2d::Explicit(p, p, p, p)
}

impl EmbeddingTowerConfig {
    /// `(height, width)` of the map Conv2's pool hands to FC1.
    fn final_map(&self) -> (usize, usize) {
        let side = |input: usize| {
            let conv1 = padded_output(input, self.conv1_kernel, self.conv1_stride);
            let pool1 = padded_output(conv1, POOL.0, POOL.1);
            let conv2 = padded_output(pool1, self.conv2_kernel, self.conv2_stride);
            padded_output(conv2, POOL.0, POOL.1)
        };
        (side(self.height), side(self.width))
    }

    /// The tower; an error naming the problem for an empty image or a zero width or stride. (The
    /// padding lets any image through, however small.)
    pub fn try_init(&self, device: &Device) -> Result<EmbeddingTower, String> {
        if self.channels == 0 || self.height == 0 || self.width == 0 {
            return Err(format!(
                "a CDPR tower needs a non-empty image, got {}x{}x{}",
                self.height, self.width, self.channels
            ));
        }
        let sizes = [
            self.conv1_filters,
            self.conv1_kernel,
            self.conv1_stride,
            self.conv2_filters,
            self.conv2_kernel,
            self.conv2_stride,
            self.hidden,
            self.embedding,
        ];
        if sizes.contains(&0) {
            return Err("a CDPR tower's filters, kernels, strides and widths must be >= 1".into());
        }
        let (height, width) = self.final_map();
        Ok(EmbeddingTower {
            conv1: Conv2dConfig::new(
                [self.channels, self.conv1_filters],
                [self.conv1_kernel, self.conv1_kernel],
            )
            .with_stride([self.conv1_stride, self.conv1_stride])
            .with_padding(half_kernel_padding(self.conv1_kernel))
            .init(device),
            norm1: BatchNormConfig::new(self.conv1_filters).init(device),
            conv2: Conv2dConfig::new(
                [self.conv1_filters, self.conv2_filters],
                [self.conv2_kernel, self.conv2_kernel],
            )
            .with_stride([self.conv2_stride, self.conv2_stride])
            .with_padding(half_kernel_padding(self.conv2_kernel))
            .init(device),
            norm2: BatchNormConfig::new(self.conv2_filters).init(device),
            pool: MaxPool2dConfig::new([POOL.0, POOL.0])
                .with_strides([POOL.1, POOL.1])
                .with_padding(half_kernel_padding(POOL.0))
                .init(),
            fc1: LinearConfig::new(self.conv2_filters * height * width, self.hidden).init(device),
            norm3: BatchNormConfig::new(self.hidden).init(device),
            fc2: LinearConfig::new(self.hidden, self.embedding).init(device),
            activation: EluConfig::new().init(),
            config: self.clone(),
        })
    }
}

impl EmbeddingTower {
    pub fn config(&self) -> &EmbeddingTowerConfig {
        &self.config
    }

    /// `[batch, channels, height, width]` images in [0, 1] to `[batch, embedding]`. On an
    /// autodiff device the batch norms use the batch's statistics (training); after `valid()`,
    /// their running ones.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<2> {
        let activation = &self.activation;
        let x = self.conv1.matmul_forward(images);
        let x = self.pool.forward(elu(activation, self.norm1.forward(x)));
        let x = self.conv2.matmul_forward(x);
        let x = self.pool.forward(elu(activation, self.norm2.forward(x)));
        let x: Tensor<2> = x.flatten(1, 3);
        let x = elu(activation, self.norm3.forward(self.fc1.forward(x)));
        self.fc2.forward(x)
    }
}

#[cfg(test)]
impl EmbeddingTower {
    /// FC2's weights, for gradient checks.
    pub(crate) fn fc2_weight(&self) -> Tensor<2> {
        self.fc2.weight.val()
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
    fn the_appendix_tower_embeds_rooms_pictures_in_100_numbers() {
        let tower = EmbeddingTowerConfig::new(3, 60, 60)
            .try_init(&device())
            .unwrap();
        assert_eq!(tower.config().final_map(), (2, 2));
        let images = Tensor::<4>::zeros([3, 3, 60, 60], &device());
        assert_eq!(tower.forward(images).dims(), [3, 100]);
    }

    #[test]
    fn other_picture_sizes_fit_too() {
        for (height, width) in [(4, 4), (16, 16), (40, 64), (96, 96)] {
            let tower = EmbeddingTowerConfig::new(1, height, width)
                .with_conv1_filters(4)
                .with_conv2_filters(4)
                .try_init(&device())
                .unwrap();
            let images = Tensor::<4>::zeros([2, 1, height, width], &device());
            assert_eq!(tower.forward(images).dims(), [2, 100], "{height}x{width}");
        }
    }

    #[test]
    fn bad_configurations_are_errors() {
        assert!(
            EmbeddingTowerConfig::new(3, 0, 60)
                .try_init(&device())
                .is_err()
        );
        assert!(
            EmbeddingTowerConfig::new(3, 60, 60)
                .with_embedding(0)
                .try_init(&device())
                .is_err()
        );
    }
}
