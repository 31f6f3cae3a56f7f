//! PVO's value network on vector observations: the same regression as on pictures
//! ([`crate::ValueNetwork`]), with fully-connected layers in place of the convolutions.

use crate::glorot_linear;
use burn::nn::{Linear, Relu};
use burn::prelude::*;

/// Configuration of [`ValueMlp`].
#[derive(Config, Debug, PartialEq)]
pub struct ValueMlpConfig {
    /// Values per observation.
    pub input_dim: usize,
    /// Widths of the hidden layers.
    #[config(default = "vec![64, 64]")]
    pub hidden: Vec<usize>,
}

/// `FC_1(relu(... relu(FC_h1(s)) ...))`, Glorot-initialised as the other vector networks: one
/// raw output per state, in units of the targets' spread about their mean (the value network
/// maps it to a value).
#[derive(Module, Debug)]
pub struct ValueMlp {
    hidden: Vec<Linear>,
    output: Linear,
    activation: Relu,
}

impl ValueMlpConfig {
    /// The network; an empty input or a zero width is an error naming it.
    pub fn try_init(&self, device: &Device) -> Result<ValueMlp, String> {
        if self.input_dim == 0 {
            return Err("the value MLP needs observations of at least 1 value".into());
        }
        if self.hidden.contains(&0) {
            return Err(format!(
                "the value MLP's hidden widths must be >= 1, got {:?}",
                self.hidden
            ));
        }
        let mut width = self.input_dim;
        let hidden = self
            .hidden
            .iter()
            .map(|&next| {
                let layer = glorot_linear(width, next, device);
                width = next;
                layer
            })
            .collect();
        Ok(ValueMlp {
            hidden,
            output: glorot_linear(width, 1, device),
            activation: Relu::new(),
        })
    }
}

impl ValueMlp {
    /// `[batch, input_dim]` states to `[batch]` raw outputs.
    pub fn forward(&self, states: Tensor<2>) -> Tensor<1> {
        let x = self
            .hidden
            .iter()
            .fold(states, |x, layer| self.activation.forward(layer.forward(x)));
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
    fn one_output_per_state_and_bad_sizes_are_errors() {
        let device = device();
        let net = ValueMlpConfig::new(6).try_init(&device).unwrap();
        assert_eq!(net.forward(Tensor::zeros([5, 6], &device)).dims(), [5]);
        let direct = ValueMlpConfig::new(3)
            .with_hidden(vec![])
            .try_init(&device)
            .unwrap();
        assert_eq!(direct.forward(Tensor::zeros([2, 3], &device)).dims(), [2]);
        assert!(ValueMlpConfig::new(0).try_init(&device).is_err());
        let error = ValueMlpConfig::new(4)
            .with_hidden(vec![8, 0])
            .try_init(&device)
            .unwrap_err();
        assert!(error.contains("hidden"), "{error}");
    }

    #[test]
    fn learns_a_value_that_depends_on_one_coordinate() {
        let device = device().autodiff();
        device.seed(0);
        let mut net = ValueMlpConfig::new(2)
            .with_hidden(vec![16])
            .try_init(&device)
            .unwrap();
        // The target is the first coordinate; the second is noise the value must ignore.
        let states = Tensor::<2>::from_floats(
            [
                [-1.0, 0.3],
                [-0.5, -0.8],
                [0.0, 0.5],
                [0.5, -0.2],
                [1.0, 0.9],
            ],
            &device,
        );
        let targets = Tensor::<1>::from_floats([-1.0, -0.5, 0.0, 0.5, 1.0], &device);
        let mut optim = AdamConfig::new().init();
        let loss = |net: &ValueMlp| {
            (net.forward(states.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean()
        };
        let first: f32 = loss(&net).into_scalar();
        for _ in 0..300 {
            let grads = GradientsParams::from_grads(loss(&net).backward(), &net);
            net = optim.step(1e-2, net, grads);
        }
        let last: f32 = loss(&net).into_scalar();
        assert!(last < 0.02 * first && last < 1e-2, "{first} -> {last}");
    }
}
