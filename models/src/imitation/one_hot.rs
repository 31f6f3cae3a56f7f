//! One-hot codes of latent actions, which ILPO's generators and its remapping network read.

use burn::prelude::*;

/// `[batch, n]` one-hot rows for `indices`; burn's `one_hot` refuses `n = 1`, which |Z| = 1 needs.
pub(crate) fn one_hot(indices: Tensor<1, Int>, n: usize) -> Tensor<2> {
    if n == 1 {
        let batch = indices.dims()[0];
        Tensor::ones([batch, 1], &indices.device())
    } else {
        indices.one_hot(n).float()
    }
}
