//! The Adam the dissertation's TensorFlow code trained its imitation networks with.

use burn::optim::AdamConfig;

/// Adam with TensorFlow's defaults (beta1 0.9, beta2 0.999, epsilon 1e-8). burn's default
/// epsilon is 1e-5, which shrinks the steps of parameters whose gradients are that small: ILPO's
/// latent prior learns from the small differences between the latents' predictions, and with
/// epsilon 1e-5 it needed several times more epochs to pick the expert's latents.
pub fn tensorflow_adam() -> AdamConfig {
    AdamConfig::new().with_epsilon(1e-8)
}
