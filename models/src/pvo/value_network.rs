//! PVO's value network (dissertation §6.3, appendix A.3): the value of an observation,
//! learned from expert observations alone. Its body is A.3's convolutions, for grid mazes a
//! value-iteration planner ([`crate::ValuePlanner`]), or for vector states an MLP
//! ([`crate::ValueMlp`]).

use super::value_mlp::{ValueMlp, ValueMlpConfig};
use super::value_planner::{ValuePlanner, ValuePlannerConfig};
use crate::{MatmulConv, ObservationBatch};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Initializer, LeakyRelu, LeakyReluConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::prelude::*;

/// The stride of every convolution.
const STRIDE: usize = 2;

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
    /// Kernel sides of the five convolutions; each is raised to the stride and capped at the
    /// side of its input, so the network also fits images smaller than the appendix's kernels.
    #[config(default = "[16, 8, 4, 2, 1]")]
    pub kernels: [usize; 5],
    /// Width of the three hidden fully-connected layers.
    #[config(default = 32)]
    pub hidden: usize,
    /// Leak of every leaky ReLU.
    #[config(default = 0.2)]
    pub negative_slope: f64,
    /// The value is `value_offset + value_scale * output`: set them to the targets' mean and
    /// spread, so the layers learn standardised targets whatever their range.
    #[config(default = 0.0)]
    pub value_offset: f32,
    #[config(default = 1.0)]
    pub value_scale: f32,
    /// A value-iteration planner in place of the convolutions and fully-connected layers.
    #[config(default = "None")]
    pub planner: Option<ValuePlannerConfig>,
    /// An MLP on vector observations in place of every image body; the image size is then 0
    /// (see [`ValueNetworkConfig::for_vectors`]).
    #[config(default = "None")]
    pub mlp: Option<ValueMlpConfig>,
}

/// The value of an observation, from A.3's convolutions, a planner or an MLP.
#[derive(Module, Debug)]
pub struct ValueNetwork {
    body: ValueBody,
    /// What it was built from, kept so a saved network can be rebuilt and reloaded.
    #[module(skip)]
    config: ValueNetworkConfig,
}

// One network holds one body, so the variants' sizes cost nothing worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Module, Debug)]
enum ValueBody {
    Convolutional(ConvolutionalValue),
    Planner(ValuePlanner),
    Mlp(ValueMlp),
}

/// `FC_1(lrelu(FC_32(lrelu(FC_32(lrelu(FC_32(flatten(conv5(...conv1(s)))))))))`, every
/// convolution stride 2 with "same" padding (each halves the image, rounding up) and followed by
/// a leaky ReLU.
#[derive(Module, Debug)]
struct ConvolutionalValue {
    convolutions: Vec<Conv2d>,
    hidden: Vec<Linear>,
    output: Linear,
    activation: LeakyRelu,
}

impl ValueNetworkConfig {
    /// A value network on vector observations: `mlp`'s layers, no image.
    pub fn for_vectors(mlp: ValueMlpConfig) -> Self {
        Self::new(0, 0, 0).with_mlp(Some(mlp))
    }

    /// He initialisation for leaky ReLUs: each layer keeps its input's variance. burn's default
    /// shrinks it about sixfold a layer, so through nine layers the value barely depends on the
    /// image and regression stalls at the targets' mean.
    fn he_initializer(&self) -> Initializer {
        Initializer::KaimingNormal {
            gain: (2.0 / (1.0 + self.negative_slope * self.negative_slope)).sqrt(),
            fan_out_only: false,
        }
    }

    /// The network; a config with an empty image or a zero width is an error naming it.
    pub fn try_init(&self, device: &Device) -> Result<ValueNetwork, String> {
        if let Some(mlp) = &self.mlp {
            if self.channels != 0 || self.height != 0 || self.width != 0 || self.planner.is_some() {
                return Err(
                    "a value network takes vectors (an MLP) or images, not both: an MLP's \
                     image size is 0 and it has no planner"
                        .into(),
                );
            }
            return Ok(ValueNetwork {
                body: ValueBody::Mlp(mlp.try_init(device)?),
                config: self.clone(),
            });
        }
        if self.channels == 0 || self.height == 0 || self.width == 0 {
            return Err(format!(
                "the value network needs a non-empty image, got {}x{}x{}",
                self.height, self.width, self.channels
            ));
        }
        if let Some(planner) = &self.planner {
            let targets = (self.value_offset, self.value_scale);
            let planner =
                planner.try_init(self.channels, self.height, self.width, targets, device)?;
            return Ok(ValueNetwork {
                body: ValueBody::Planner(planner),
                config: self.clone(),
            });
        }
        if self.hidden == 0 || self.filters.contains(&0) || self.kernels.contains(&0) {
            return Err(
                "the value network's filters, kernels and hidden width must be >= 1".into(),
            );
        }
        let mut convolutions = Vec::new();
        let (mut height, mut width, mut channels) = (self.height, self.width, self.channels);
        for (&filters, &kernel) in self.filters.iter().zip(&self.kernels) {
            // A kernel narrower than the stride would skip inputs (A.3's last 1x1 stride-2
            // convolution drops three quarters of its map), so each is at least the stride.
            let kernel = kernel.max(STRIDE);
            let kernel = [kernel.min(height), kernel.min(width)];
            convolutions.push(
                Conv2dConfig::new([channels, filters], kernel)
                    .with_stride([STRIDE, STRIDE])
                    .with_padding(PaddingConfig2d::Same)
                    .with_initializer(self.he_initializer())
                    .init(device),
            );
            (height, width, channels) = (height.div_ceil(2), width.div_ceil(2), filters);
        }
        let flat = channels * height * width;
        let hidden = (0..3)
            .map(|i| {
                let input = if i == 0 { flat } else { self.hidden };
                LinearConfig::new(input, self.hidden)
                    .with_initializer(self.he_initializer())
                    .init(device)
            })
            .collect();
        let body = ConvolutionalValue {
            convolutions,
            hidden,
            output: LinearConfig::new(self.hidden, 1).init(device),
            activation: LeakyReluConfig::new()
                .with_negative_slope(self.negative_slope)
                .init(),
        };
        Ok(ValueNetwork {
            body: ValueBody::Convolutional(body),
            config: self.clone(),
        })
    }
}

impl ValueNetwork {
    /// The image size it was built for: `(channels, height, width)`; zeros for vectors.
    pub fn input_size(&self) -> (usize, usize, usize) {
        let config = &self.config;
        (config.channels, config.height, config.width)
    }

    /// The size of the vector observations it takes; `None` for images.
    pub fn vector_dim(&self) -> Option<usize> {
        self.config.mlp.as_ref().map(|mlp| mlp.input_dim)
    }

    /// The planner body, if it has one.
    pub fn planner(&self) -> Option<&ValuePlanner> {
        match &self.body {
            ValueBody::Planner(planner) => Some(planner),
            ValueBody::Convolutional(_) | ValueBody::Mlp(_) => None,
        }
    }

    /// The configuration it was built from.
    pub fn config(&self) -> &ValueNetworkConfig {
        &self.config
    }

    /// `[batch, channels, height, width]` images in [0, 1] to `[batch]` values.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<1> {
        self.forward_observations(ObservationBatch::Image(images))
    }

    /// Observations to `[batch]` values. Panics if they are vectors for an image network or
    /// images for an MLP, which callers rule out up front.
    pub fn forward_observations(&self, observations: ObservationBatch) -> Tensor<1> {
        let standardised = match (&self.body, observations) {
            (ValueBody::Convolutional(body), ObservationBatch::Image(x)) => body.forward(x),
            (ValueBody::Planner(planner), ObservationBatch::Image(x)) => planner.forward(x),
            (ValueBody::Mlp(mlp), ObservationBatch::Vector(x)) => mlp.forward(x),
            (ValueBody::Mlp(_), ObservationBatch::Image(_)) => {
                panic!("the value MLP takes vector observations, got images")
            }
            (_, ObservationBatch::Vector(_)) => {
                panic!("the value network takes images, got vector observations")
            }
        };
        standardised
            .mul_scalar(self.config.value_scale)
            .add_scalar(self.config.value_offset)
    }
}

impl ConvolutionalValue {
    /// Images to `[batch]` raw outputs, in units of the targets' spread about their mean.
    fn forward(&self, images: Tensor<4>) -> Tensor<1> {
        let mut x = images;
        for convolution in &self.convolutions {
            x = self.activation.forward(convolution.matmul_forward(x));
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
    fn kernels_are_the_appendix_s_where_the_image_allows_and_never_below_the_stride() {
        let net = ValueNetworkConfig::new(3, 64, 64)
            .try_init(&device())
            .unwrap();
        let ValueBody::Convolutional(body) = &net.body else {
            unreachable!("no planner was asked for")
        };
        let kernels: Vec<[usize; 2]> = body.convolutions.iter().map(|c| c.kernel_size).collect();
        // The last 1x1 is raised to the stride, so it reads its whole 4x4 input.
        assert_eq!(kernels, vec![[16, 16], [8, 8], [4, 4], [2, 2], [2, 2]]);
        let small = ValueNetworkConfig::new(3, 8, 8)
            .try_init(&device())
            .unwrap();
        let ValueBody::Convolutional(small) = &small.body else {
            unreachable!("no planner was asked for")
        };
        assert_eq!(small.convolutions[0].kernel_size, [8, 8]);
    }

    /// One blue pixel on a white 25x25 image, at `(row, col)`.
    fn one_pixel_image(row: usize, col: usize, device: &Device) -> Tensor<4> {
        let mut pixels = vec![1.0f32; 3 * 25 * 25];
        pixels[row * 25 + col] = 0.0;
        pixels[625 + row * 25 + col] = 0.0;
        Tensor::from_data(TensorData::new(pixels, [1, 3, 25, 25]), device)
    }

    #[test]
    fn at_initialisation_the_value_already_follows_a_single_pixel() {
        let device = device();
        device.seed(0);
        let net = ValueNetworkConfig::new(3, 25, 25)
            .with_filters([16, 32, 32, 32, 32])
            .try_init(&device)
            .unwrap();
        let images = (0..25)
            .map(|i| one_pixel_image(i, (7 * i) % 25, &device))
            .collect();
        let values: Vec<f32> = net
            .forward(Tensor::cat(images, 0))
            .into_data()
            .iter()
            .collect();
        let mean = values.iter().sum::<f32>() / 25.0;
        let spread = (values.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / 25.0).sqrt();
        assert!(spread > 1e-3, "values {values:?} spread {spread}");
    }

    #[test]
    fn offset_and_scale_map_the_raw_output() {
        let device = device();
        let plain = ValueNetworkConfig::new(3, 25, 25)
            .with_filters([4, 4, 4, 4, 4])
            .try_init(&device)
            .unwrap();
        let image = one_pixel_image(3, 4, &device);
        let raw: f32 = plain.forward(image.clone()).into_scalar();
        let scaled = ValueNetworkConfig::new(3, 25, 25)
            .with_filters([4, 4, 4, 4, 4])
            .with_value_offset(0.5)
            .with_value_scale(2.0)
            .try_init(&device)
            .unwrap()
            .load_record(plain.into_record());
        let value: f32 = scaled.forward(image).into_scalar();
        assert!((value - (0.5 + 2.0 * raw)).abs() < 1e-5, "{raw} -> {value}");
    }

    #[test]
    fn a_vector_network_maps_states_through_its_mlp_with_offset_and_scale() {
        let device = device();
        let mlp = ValueMlpConfig::new(4).with_hidden(vec![8]);
        let plain = ValueNetworkConfig::for_vectors(mlp.clone())
            .try_init(&device)
            .unwrap();
        assert_eq!(plain.vector_dim(), Some(4));
        assert_eq!(plain.input_size(), (0, 0, 0));
        let states = Tensor::<2>::from_floats([[0.1, -0.2, 0.3, 0.4]], &device);
        let raw: f32 = plain
            .forward_observations(ObservationBatch::Vector(states.clone()))
            .into_scalar();
        let scaled = ValueNetworkConfig::for_vectors(mlp)
            .with_value_offset(0.5)
            .with_value_scale(2.0)
            .try_init(&device)
            .unwrap()
            .load_record(plain.into_record());
        let value: f32 = scaled
            .forward_observations(ObservationBatch::Vector(states))
            .into_scalar();
        assert!((value - (0.5 + 2.0 * raw)).abs() < 1e-5, "{raw} -> {value}");
        let image_net = ValueNetworkConfig::new(3, 8, 8).try_init(&device).unwrap();
        assert_eq!(image_net.vector_dim(), None);
    }

    #[test]
    fn an_mlp_with_an_image_size_or_a_planner_is_an_error() {
        let mlp = Some(ValueMlpConfig::new(4));
        let with_image = ValueNetworkConfig::new(3, 8, 8).with_mlp(mlp.clone());
        let with_planner = ValueNetworkConfig::for_vectors(ValueMlpConfig::new(4))
            .with_planner(Some(ValuePlannerConfig::new()));
        for config in [with_image, with_planner] {
            let error = config.try_init(&device()).unwrap_err();
            assert!(error.contains("not both"), "{error}");
        }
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
