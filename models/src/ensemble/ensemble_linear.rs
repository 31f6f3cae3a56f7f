//! S independent copies of one linear layer as one module: weights `[S, d_input, d_output]`
//! and biases `[S, d_output]`, so one batched matrix product runs every member's forward and
//! one optimizer step updates them all. Members never mix: member `s`'s output depends on its
//! own parameters and its own slice of the input only, so its gradients are those it would
//! have alone.

use burn::module::Param;
use burn::nn::Linear;
use burn::optim::GradientsParams;
use burn::prelude::*;

/// `O_s = I_s W_s + b_s` for every member `s` at once.
#[derive(Module, Debug)]
pub struct EnsembleLinear {
    /// `[members, d_input, d_output]`.
    pub(crate) weight: Param<Tensor<3>>,
    /// `[members, d_output]`, for members with a bias.
    pub(crate) bias: Option<Param<Tensor<2>>>,
}

impl EnsembleLinear {
    /// The `layers` as members, in order: each built as the separate network of its seed would
    /// be, so the ensemble starts exactly where the separate networks do. All must have one
    /// shape, and all a bias or none.
    pub fn stack(layers: &[Linear]) -> Self {
        assert!(!layers.is_empty(), "an ensemble needs at least one member");
        let weights = layers.iter().map(|layer| layer.weight.val()).collect();
        let has_bias = layers[0].bias.is_some();
        assert!(
            layers.iter().all(|layer| layer.bias.is_some() == has_bias),
            "ensemble members all have a bias or none has"
        );
        let bias = has_bias.then(|| {
            let biases = layers
                .iter()
                .filter_map(|layer| layer.bias.as_ref().map(Param::val))
                .collect();
            Param::from_tensor(Tensor::stack(biases, 0).detach())
        });
        Self {
            // Detached: the stacks are the ensemble's own leaves, not functions of the layers.
            weight: Param::from_tensor(Tensor::stack(weights, 0).detach()),
            bias,
        }
    }

    /// [`Self::stack`] of the layer `layer` picks out of each of `networks`.
    pub(crate) fn stack_each<N>(networks: &[N], layer: impl Fn(&N) -> &Linear) -> Self {
        let layers: Vec<Linear> = networks.iter().map(|n| layer(n).clone()).collect();
        Self::stack(&layers)
    }

    /// How many members the ensemble holds.
    pub fn members(&self) -> usize {
        self.weight.val().dims()[0]
    }

    /// Member `index` as the plain layer it would be on its own (a copy, without gradients'
    /// history).
    pub fn member(&self, index: usize) -> Linear {
        let weight: Tensor<2> = self.weight.val().slice(s![index]).squeeze_dim(0);
        Linear {
            weight: Param::from_tensor(weight.detach()),
            bias: self.bias.as_ref().map(|bias| {
                let bias: Tensor<1> = bias.val().slice(s![index]).squeeze_dim(0);
                Param::from_tensor(bias.detach())
            }),
        }
    }

    /// `[members, batch, d_input]` to `[members, batch, d_output]`: member `s` maps the inputs
    /// `input[s]`.
    pub fn forward(&self, input: Tensor<3>) -> Tensor<3> {
        let output = input.matmul(self.weight.val());
        match &self.bias {
            Some(bias) => output + bias.val().unsqueeze_dim(1),
            None => output,
        }
    }

    /// The outputs `[members, d_input, d_output]` for the one-hot inputs of every class in
    /// order (row `z` is `W_s[z] + b_s`): what [`Self::forward`] gives for identity matrices,
    /// exactly, without the product.
    pub(crate) fn one_hot_outputs(&self) -> Tensor<3> {
        let weight = self.weight.val();
        match &self.bias {
            Some(bias) => weight + bias.val().unsqueeze_dim(1),
            None => weight,
        }
    }

    /// Registers the gradients of the parameters, given the gradient `grad` of the output on
    /// `input` (both `[members, batch, ..]`); each member's from its own rows only.
    pub(crate) fn register_gradients(
        &self,
        input: Tensor<3>,
        grad: Tensor<3>,
        grads: &mut GradientsParams,
    ) {
        if let Some(bias) = &self.bias {
            let [members, _, width] = grad.dims();
            grads.register(bias.id, grad.clone().sum_dim(1).reshape([members, width]));
        }
        grads.register(self.weight.id, input.swap_dims(1, 2).matmul(grad));
    }

    /// [`Self::register_gradients`] for the inputs of [`Self::one_hot_outputs`]: the weight's
    /// gradient is `grad` itself.
    pub(crate) fn register_one_hot_gradients(&self, grad: Tensor<3>, grads: &mut GradientsParams) {
        if let Some(bias) = &self.bias {
            let [members, _, width] = grad.dims();
            grads.register(bias.id, grad.clone().sum_dim(1).reshape([members, width]));
        }
        grads.register(self.weight.id, grad);
    }

    /// [`Self::register_gradients`], returning the gradient of `input`.
    pub(crate) fn backward(
        &self,
        input: Tensor<3>,
        grad: Tensor<3>,
        grads: &mut GradientsParams,
    ) -> Tensor<3> {
        let input_grad = grad.clone().matmul(self.weight.val().swap_dims(1, 2));
        self.register_gradients(input, grad, grads);
        input_grad
    }
}
