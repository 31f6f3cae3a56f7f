//! The ensembles' leaky ReLU. burn's `LeakyRelu` on an autodiff tensor selects between the
//! input and its scaled copy (`mask_where`), whose forward and backward passes on Flex took
//! 1.3 ms for an ensemble's `[10, 32, 256]` activations against 0.015 ms for one network's
//! `[32, 256]`: 90 times the time for 10 times the values. The input times its slope (1, or
//! the leak below 0) is the same function, with the same values and gradients (slope 1 at 0,
//! as burn's), at the cost of one product.

use crate::imitation::latent_policy::gradients::through_leaky_relu;
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// `activation.forward(x)`: on autodiff tensors as `x * lrelu'(x)`, whose slopes come from a
/// comparison outside the autodiff graph, so that the gradient is the slopes too; elsewhere
/// (the hand-written backward passes) as burn computes it, which is fast there.
pub(crate) fn leaky_relu<const D: usize>(activation: &LeakyRelu, x: Tensor<D>) -> Tensor<D> {
    if x.is_autodiff() {
        through_leaky_relu(x.clone(), x, activation.negative_slope)
    } else {
        activation.forward(x)
    }
}
