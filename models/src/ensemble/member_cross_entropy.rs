//! The action heads' cross-entropy member by member: each member's mean over its own batch,
//! never over all S batches together, so the sum of the members' losses gives each member the
//! gradient of its own loss.

use burn::prelude::*;
use burn::tensor::activation::log_softmax;

/// `log p(target)` per row: `[members, batch]` from logits `[members, batch, classes]`.
fn taken_log_probabilities(logits: Tensor<3>, targets: Tensor<2, Int>) -> Tensor<2> {
    log_softmax(logits, 2)
        .gather(2, targets.unsqueeze_dim(2))
        .squeeze_dim(2)
}

/// Each member's mean cross-entropy `[members]` of its `targets` (`[members, batch]`) under
/// its `logits` (`[members, batch, classes]`), as `cross_entropy` gives it alone.
pub(crate) fn member_cross_entropy(logits: Tensor<3>, targets: Tensor<2, Int>) -> Tensor<1> {
    let members = logits.dims()[0];
    -taken_log_probabilities(logits, targets)
        .mean_dim(1)
        .reshape([members])
}

/// Each member's `sum_i w_i CE_i / sum_i w_i` over its own rows, as `weighted_cross_entropy`
/// gives it alone (`weights` `[members, batch]`).
pub(crate) fn member_weighted_cross_entropy(
    logits: Tensor<3>,
    targets: Tensor<2, Int>,
    weights: Tensor<2>,
) -> Tensor<1> {
    let members = logits.dims()[0];
    let taken = taken_log_probabilities(logits, targets);
    let weighted = (taken * weights.clone()).sum_dim(1) / weights.sum_dim(1);
    -weighted.reshape([members])
}
