//! The classification loss every action head here uses (BC, BCO, ILPO's remapping).

use burn::nn::loss::CrossEntropyLossConfig;
use burn::prelude::*;

/// Mean cross-entropy of the `targets` classes under `logits` (`[batch, classes]`).
pub(crate) fn cross_entropy(logits: Tensor<2>, targets: Tensor<1, Int>) -> Tensor<1> {
    CrossEntropyLossConfig::new()
        .init(&logits.device())
        .forward(logits, targets)
}

/// Cross-entropy with a weight per row: `sum_i w_i CE_i / sum_i w_i`. burn's loss weighs
/// classes, not rows.
pub(crate) fn weighted_cross_entropy(
    logits: Tensor<2>,
    targets: Tensor<1, Int>,
    weights: Tensor<1>,
) -> Tensor<1> {
    let log_probs = burn::tensor::activation::log_softmax(logits, 1);
    let taken = log_probs
        .gather(1, targets.unsqueeze_dim(1))
        .squeeze_dim::<1>(1);
    -(taken * weights.clone()).sum() / weights.sum()
}
