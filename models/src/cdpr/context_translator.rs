//! IFO's context translation model (Liu et al. 2018, the baseline of dissertation §5.5): it turns
//! an observation from one domain into the matching observation of another, given a picture of
//! the target context. Here it turns a cross-domain goal (a handshape, a spectrogram) and the
//! agent's maze into the maze with the agent in the goal's room.
//!
//! `z1 = Enc1(source)`, `z2 = Enc2(context)`, `z3 = T(z1, z2)`, `translation = Dec(z3)`. It learns
//! from three losses: the translation against the true target, the reconstruction
//! `Dec(Enc1(target))`, and the alignment of `z3` with `Enc1(target)`. The reward of an agent
//! state `s` is `-||Enc1(s) - z3||^2`: features of the state against those of the translated goal.

use crate::MatmulConv;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::prelude::*;
use burn::tensor::activation::sigmoid;

/// Stride-2 5x5 convolutions of each encoder.
const ENCODER_LAYERS: usize = 4;

/// Configuration of [`ContextTranslator`].
#[derive(Config, Debug)]
pub struct ContextTranslatorConfig {
    /// Channels, height and width of every picture (source, context and target alike).
    pub channels: usize,
    pub height: usize,
    pub width: usize,
    /// Filters of each encoder convolution.
    #[config(default = 32)]
    pub filters: usize,
    /// Size of the features `z`.
    #[config(default = 100)]
    pub features: usize,
    /// Width of the decoder's hidden layer.
    #[config(default = 256)]
    pub decoder_hidden: usize,
}

/// Four stride-2 convolutions with leaky ReLUs, then a linear layer to the features.
#[derive(Module, Debug)]
struct Encoder {
    convolutions: Vec<Conv2d>,
    output: Linear,
}

/// The translator: two encoders, the translation layers and a fully-connected decoder.
#[derive(Module, Debug)]
pub struct ContextTranslator {
    observation_encoder: Encoder,
    context_encoder: Encoder,
    translate_hidden: Linear,
    translate_output: Linear,
    decoder_hidden: Linear,
    decoder_output: Linear,
    activation: LeakyRelu,
    #[module(skip)]
    config: ContextTranslatorConfig,
}

/// The three training losses, each a batch mean.
#[derive(Debug, Clone)]
pub struct TranslationLosses {
    /// `||Dec(T(Enc1(source), Enc2(context))) - target||^2`, per pixel.
    pub translation: Tensor<1>,
    /// `||Dec(Enc1(target)) - target||^2`, per pixel.
    pub reconstruction: Tensor<1>,
    /// `||z3 - Enc1(target)||^2`, per feature.
    pub alignment: Tensor<1>,
}

impl TranslationLosses {
    pub fn total(&self) -> Tensor<1> {
        self.translation.clone() + self.reconstruction.clone() + self.alignment.clone()
    }
}

impl ContextTranslatorConfig {
    fn encoder(&self, device: &Device) -> Encoder {
        let mut convolutions = Vec::new();
        let (mut height, mut width, mut channels) = (self.height, self.width, self.channels);
        for _ in 0..ENCODER_LAYERS {
            convolutions.push(
                Conv2dConfig::new([channels, self.filters], [5, 5])
                    .with_stride([2, 2])
                    .with_padding(PaddingConfig2d::Explicit(2, 2, 2, 2))
                    .init(device),
            );
            (height, width, channels) = (height.div_ceil(2), width.div_ceil(2), self.filters);
        }
        Encoder {
            convolutions,
            output: LinearConfig::new(channels * height * width, self.features).init(device),
        }
    }

    /// The translator; an error naming the problem for an empty picture or a zero size.
    pub fn try_init(&self, device: &Device) -> Result<ContextTranslator, String> {
        if self.channels == 0 || self.height == 0 || self.width == 0 {
            return Err(format!(
                "the IFO translator needs a non-empty picture, got {}x{}x{}",
                self.height, self.width, self.channels
            ));
        }
        if self.filters == 0 || self.features == 0 || self.decoder_hidden == 0 {
            return Err("the IFO translator's filters, features and widths must be >= 1".into());
        }
        let pixels = self.channels * self.height * self.width;
        Ok(ContextTranslator {
            observation_encoder: self.encoder(device),
            context_encoder: self.encoder(device),
            translate_hidden: LinearConfig::new(2 * self.features, self.features).init(device),
            translate_output: LinearConfig::new(self.features, self.features).init(device),
            decoder_hidden: LinearConfig::new(self.features, self.decoder_hidden).init(device),
            decoder_output: LinearConfig::new(self.decoder_hidden, pixels).init(device),
            activation: LeakyReluConfig::new().with_negative_slope(0.2).init(),
            config: self.clone(),
        })
    }
}

impl Encoder {
    fn forward(&self, images: Tensor<4>, activation: &LeakyRelu) -> Tensor<2> {
        let mut x = images;
        for convolution in &self.convolutions {
            x = activation.forward(convolution.matmul_forward(x));
        }
        self.output.forward(x.flatten(1, 3))
    }
}

impl ContextTranslator {
    pub fn config(&self) -> &ContextTranslatorConfig {
        &self.config
    }

    /// `Enc1`: `[batch, features]` features of observations from either domain.
    pub fn encode(&self, observations: Tensor<4>) -> Tensor<2> {
        self.observation_encoder
            .forward(observations, &self.activation)
    }

    /// `z3 = T(Enc1(source), Enc2(context))`: the translated features, `[batch, features]`.
    pub fn translate(&self, sources: Tensor<4>, contexts: Tensor<4>) -> Tensor<2> {
        let z1 = self.encode(sources);
        let z2 = self.context_encoder.forward(contexts, &self.activation);
        let hidden = self
            .activation
            .forward(self.translate_hidden.forward(Tensor::cat(vec![z1, z2], 1)));
        self.translate_output.forward(hidden)
    }

    /// `Dec`: features to `[batch, channels, height, width]` pictures in (0, 1).
    pub fn decode(&self, features: Tensor<2>) -> Tensor<4> {
        let batch = features.dims()[0];
        let hidden = self
            .activation
            .forward(self.decoder_hidden.forward(features));
        let config = &self.config;
        sigmoid(self.decoder_output.forward(hidden)).reshape([
            batch,
            config.channels,
            config.height,
            config.width,
        ])
    }

    /// `[batch]` IFO rewards `-||Enc1(s) - z3||^2` of `states` for one goal's `[1, features]`
    /// translated features.
    pub fn rewards(&self, states: Tensor<4>, translated: Tensor<2>) -> Tensor<1> {
        (self.encode(states) - translated)
            .powf_scalar(2.0)
            .sum_dim(1)
            .flatten(0, 1)
            .neg()
    }

    /// The three losses on a batch of `(source, context, target)` pictures.
    pub fn losses(
        &self,
        sources: Tensor<4>,
        contexts: Tensor<4>,
        targets: Tensor<4>,
    ) -> TranslationLosses {
        let translated = self.translate(sources, contexts);
        let target_features = self.encode(targets.clone());
        TranslationLosses {
            translation: (self.decode(translated.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean(),
            reconstruction: (self.decode(target_features.clone()) - targets)
                .powf_scalar(2.0)
                .mean(),
            alignment: (translated - target_features).powf_scalar(2.0).mean(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    fn small(side: usize) -> ContextTranslatorConfig {
        ContextTranslatorConfig::new(3, side, side)
            .with_filters(8)
            .with_features(16)
            .with_decoder_hidden(32)
    }

    #[test]
    fn shapes_follow_the_pictures() {
        let device = device();
        let translator = small(45).try_init(&device).unwrap();
        let pictures = Tensor::<4>::random([2, 3, 45, 45], Distribution::Default, &device);
        let z3 = translator.translate(pictures.clone(), pictures.clone());
        assert_eq!(z3.dims(), [2, 16]);
        assert_eq!(translator.decode(z3.clone()).dims(), [2, 3, 45, 45]);
        let rewards = translator.rewards(pictures, z3.slice(0..1));
        assert_eq!(rewards.dims(), [2]);
        let values: Vec<f32> = rewards.into_data().iter().collect();
        assert!(values.iter().all(|&r| r <= 0.0), "{values:?}");
    }

    #[test]
    fn bad_configurations_are_errors() {
        assert!(small(0).try_init(&device()).is_err());
        assert!(small(8).with_features(0).try_init(&device()).is_err());
    }

    #[test]
    fn training_lowers_every_loss() {
        let device = device().autodiff();
        device.seed(1);
        let mut translator = small(16).try_init(&device).unwrap();
        // Four (source, context) combinations of flat pictures; the target's left half is the
        // source's brightness and its right half the context's, so both inputs matter.
        let flat = |values: [f32; 4]| {
            let pictures = values
                .iter()
                .map(|&v| Tensor::<4>::full([1, 3, 16, 16], v, &device))
                .collect();
            Tensor::cat(pictures, 0)
        };
        let (a, b) = ([0.2, 0.2, 0.8, 0.8], [0.2, 0.8, 0.2, 0.8]);
        let (sources, contexts) = (flat(a), flat(b));
        let targets = Tensor::cat(
            vec![
                flat(a).slice(s![.., .., .., 0..8]),
                flat(b).slice(s![.., .., .., 8..16]),
            ],
            3,
        );
        let mut optim = AdamConfig::new().init();
        let losses =
            |t: &ContextTranslator| t.losses(sources.clone(), contexts.clone(), targets.clone());
        let first = losses(&translator);
        for _ in 0..150 {
            let grads =
                GradientsParams::from_grads(losses(&translator).total().backward(), &translator);
            translator = optim.step(3e-3, translator, grads);
        }
        let last = losses(&translator);
        let value = |t: Tensor<1>| t.into_scalar::<f32>();
        for (name, before, after) in [
            ("translation", first.translation, last.translation),
            ("reconstruction", first.reconstruction, last.reconstruction),
        ] {
            let (before, after) = (value(before), value(after));
            assert!(after < 0.5 * before, "{name}: {before} -> {after}");
        }
        assert!(
            value(last.alignment) < 0.1,
            "the translated features align with the target's"
        );
    }
}
