//! S independent copies of one linear layer as one module: weights `[S, d_input, d_output]`
//! and biases `[S, d_output]`, so one batched matrix product runs every member's forward and
//! one optimizer step updates them all. Members never mix: member `s`'s output depends on its
//! own parameters and its own slice of the input only, so its gradients are those it would
//! have alone.

use burn::module::Param;
use burn::nn::Linear;
use burn::prelude::*;

/// `O_s = I_s W_s + b_s` for every member `s` at once.
#[derive(Module, Debug)]
pub struct EnsembleLinear {
    /// `[members, d_input, d_output]`.
    weight: Param<Tensor<3>>,
    /// `[members, d_output]`.
    bias: Param<Tensor<2>>,
}

impl EnsembleLinear {
    /// The `layers` as members, in order: each built as the separate network of its seed would
    /// be, so the ensemble starts exactly where the separate networks do. All must have one
    /// shape and a bias (as every layer `LinearConfig` builds by default).
    pub fn stack(layers: &[Linear]) -> Self {
        assert!(!layers.is_empty(), "an ensemble needs at least one member");
        let weights = layers.iter().map(|layer| layer.weight.val()).collect();
        let biases = layers
            .iter()
            .map(|layer| {
                layer
                    .bias
                    .as_ref()
                    .expect("ensemble members are layers with a bias")
                    .val()
            })
            .collect();
        Self {
            // Detached: the stacks are the ensemble's own leaves, not functions of the layers.
            weight: Param::from_tensor(Tensor::stack(weights, 0).detach()),
            bias: Param::from_tensor(Tensor::stack(biases, 0).detach()),
        }
    }

    /// How many members the ensemble holds.
    pub fn members(&self) -> usize {
        self.weight.val().dims()[0]
    }

    /// Member `index` as the plain layer it would be on its own (a copy, without gradients'
    /// history).
    pub fn member(&self, index: usize) -> Linear {
        let weight: Tensor<2> = self.weight.val().slice(s![index]).squeeze_dim(0);
        let bias: Tensor<1> = self.bias.val().slice(s![index]).squeeze_dim(0);
        Linear {
            weight: Param::from_tensor(weight.detach()),
            bias: Some(Param::from_tensor(bias.detach())),
        }
    }

    /// `[members, batch, d_input]` to `[members, batch, d_output]`: member `s` maps the inputs
    /// `input[s]`.
    pub fn forward(&self, input: Tensor<3>) -> Tensor<3> {
        input.matmul(self.weight.val()) + self.bias.val().unsqueeze_dim(1)
    }
}
