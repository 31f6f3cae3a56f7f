//! Fully-connected layers initialised as TF-slim's `fully_connected`, which the dissertation's
//! code used: Glorot-uniform weights and zero biases. burn's default (PyTorch's) draws the
//! biases too and gives wide layers smaller weights.

use burn::module::Param;
use burn::nn::{Initializer, Linear, LinearConfig};
use burn::prelude::*;

/// The Glorot bound `sqrt(6 / (fan_in + fan_out))`.
fn glorot_bound(fan_in: usize, fan_out: usize) -> f64 {
    (6.0 / (fan_in + fan_out) as f64).sqrt()
}

/// A `d_input -> d_output` layer with Glorot-uniform weights and a zero bias.
pub fn glorot_linear(d_input: usize, d_output: usize, device: &Device) -> Linear {
    glorot_part(d_input, d_input, d_output, true, device)
}

/// The `d_input` columns of a layer whose whole input is `total_input` wide (a layer on a
/// concatenation computed in parts), with the whole layer's Glorot bound.
pub fn glorot_part(
    d_input: usize,
    total_input: usize,
    d_output: usize,
    bias: bool,
    device: &Device,
) -> Linear {
    let bound = glorot_bound(total_input, d_output);
    let mut linear = LinearConfig::new(d_input, d_output)
        .with_bias(bias)
        .with_initializer(Initializer::Uniform {
            min: -bound,
            max: bound,
        })
        .init(device);
    if bias {
        linear.bias = Some(Param::from_tensor(Tensor::zeros([d_output], device)));
    }
    linear
}

/// TF-slim's convolution initialiser: Glorot-uniform over `k x k` receptive fields. burn's
/// Xavier initialisers need a fan-out that its convolutions do not pass.
pub(crate) fn glorot_conv(c_in: usize, c_out: usize, kernel: usize) -> Initializer {
    let bound = glorot_bound(c_in * kernel * kernel, c_out * kernel * kernel);
    Initializer::Uniform {
        min: -bound,
        max: bound,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(deprecated)]
    fn weights_lie_within_the_glorot_bound_and_biases_are_zero() {
        let device = Device::ndarray();
        device.seed(3);
        let layer = glorot_part(256, 512, 256, true, &device);
        let bound = (6.0f32 / (512.0 + 256.0)).sqrt();
        let weights: Vec<f32> = layer.weight.val().into_data().iter().collect();
        assert_eq!(weights.len(), 256 * 256);
        assert!(weights.iter().all(|w| w.abs() <= bound));
        let largest = weights.iter().fold(0.0f32, |m, w| m.max(w.abs()));
        assert!(
            largest > 0.95 * bound,
            "uniform over the whole bound: {largest} vs {bound}"
        );
        let bias: Vec<f32> = layer.bias.unwrap().val().into_data().iter().collect();
        assert!(bias.iter().all(|&b| b == 0.0));
        assert!(glorot_part(4, 8, 3, false, &device).bias.is_none());
    }
}
