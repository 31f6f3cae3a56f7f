//! Convolutions trained as matrix products over the whole batch, as a burn backend extension
//! with its own backward pass, on the CPU devices.
//!
//! burn-flex runs `conv2d` forward natively (im2col and GEMM, picture by picture) but has no
//! backward pass of its own: burn derives the kernel gradient as a convolution over swapped
//! batch and channel dimensions, for an 8x8 stride-4 kernel a 20x20 kernel at dilation 4. Here,
//! with `P` the batch's patch matrix `[channels * k_h * k_w, batch * out_h * out_w]`
//! ([`super::patch_columns`]) and `K` the kernel as `[filters, channels * k_h * k_w]`:
//!
//! - forward: `Y = K P`, one product; `P` is kept for the backward pass;
//! - kernel gradient: `dK = dY Pᵀ`, one product;
//! - input gradient: `Kᵀ dY`, one product, folded back onto the pictures (col2im); for
//!   outputs of 64 pixels or more a picture, flex's transposed convolution is the faster.
//!
//! A transposed convolution keeps the backend's forward pass (flex's native transposed
//! convolution) and takes both gradients as one product each from `Q(dY)`, the output
//! gradient's patch matrix on the input's grid: `dX = K Q(dY)` and `dK = X Q(dY)ᵀ`, with `X`
//! the input as `[channels_in, batch * h * w]` and `K` as `[channels_in, channels_out * k_h *
//! k_w]`.
//!
//! Without autodiff the same forward passes run. Biases are added by the callers, as ordinary
//! differentiable tensor operations.

#![allow(deprecated)] // NdArray is deprecated upstream; the tests run on it

use super::patch_index::PatchGeometry;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::ops::ConvTransposeOptions;
use burn::backend::tensor::FloatTensor;
use burn::backend::{
    Autodiff, Backend, Dispatch, Flex, NdArray, TensorMetadata, backend_extension, read_sync,
};
use burn::prelude::*;

/// The two convolutions, on every CPU backend with and without autodiff.
#[backend_extension(Flex, NdArray, Autodiff)]
pub(crate) trait ConvGemmBackend: Backend {
    /// `x` (`[batch, channels, h, w]`) convolved by `weight` (`[filters, channels, k_h, k_w]`)
    /// on `geometry` (the input grid the large one), without bias.
    fn gemm_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        geometry: PatchGeometry,
    ) -> FloatTensor<Self> {
        conv2d_forward::<Self>(x, weight, &geometry).1
    }

    /// `conv_transpose2d(x, weight)` without bias; `geometry` is the layer's patch geometry
    /// (its output grid the large one).
    fn gemm_conv_transpose2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        options: ConvTransposeOptions<2>,
        geometry: PatchGeometry,
    ) -> FloatTensor<Self> {
        let _ = geometry; // only the backward pass needs it
        Self::conv_transpose2d(x, weight, None, options)
    }
}

impl ConvGemmBackend for Flex {}
impl ConvGemmBackend for NdArray {}

/// `x` convolved by `weight` on `geometry` as one product: `[batch, filters, out_h, out_w]`.
pub(crate) fn conv2d(x: Tensor<4>, weight: Tensor<4>, geometry: PatchGeometry) -> Tensor<4> {
    Tensor::from_dispatch(<Dispatch as ConvGemmBackend>::gemm_conv2d(
        x.into_dispatch(),
        weight.into_dispatch(),
        geometry,
    ))
}

/// `conv_transpose2d(x, weight)` with both gradients as one product each.
pub(crate) fn conv_transpose2d(
    x: Tensor<4>,
    weight: Tensor<4>,
    options: ConvTransposeOptions<2>,
    geometry: PatchGeometry,
) -> Tensor<4> {
    Tensor::from_dispatch(<Dispatch as ConvGemmBackend>::gemm_conv_transpose2d(
        x.into_dispatch(),
        weight.into_dispatch(),
        options,
        geometry,
    ))
}

/// A tensor's values on the host, as f32.
fn host_values<B: Backend>(tensor: FloatTensor<B>) -> Vec<f32> {
    read_sync(B::float_into_data(tensor))
        .expect("a CPU tensor reads back")
        .try_into_vec_as::<f32>()
        .expect("a float tensor converts to f32")
}

/// A host `[rows, columns]` matrix on `like`'s device.
fn matrix<B: Backend>(
    values: Vec<f32>,
    shape: [usize; 2],
    like: &FloatTensor<B>,
) -> FloatTensor<B> {
    B::float_from_data(TensorData::new(values, shape), &like.device())
}

fn dims<B: Backend>(tensor: &FloatTensor<B>) -> [usize; 4] {
    tensor.shape().dims::<4>()
}

/// The patch matrix of `x` and the convolution's output.
fn conv2d_forward<B: Backend>(
    x: FloatTensor<B>,
    weight: FloatTensor<B>,
    geometry: &PatchGeometry,
) -> (FloatTensor<B>, FloatTensor<B>) {
    let [batch, _, _, _] = dims::<B>(&x);
    let [filters, _, _, _] = dims::<B>(&weight);
    let [out_h, out_w] = geometry.small;
    let width = batch * out_h * out_w;
    let columns = matrix::<B>(
        geometry.columns(&host_values::<B>(x), batch),
        [geometry.patch_len(), width],
        &weight,
    );
    let kernel = B::float_reshape(weight, Shape::new([filters, geometry.patch_len()]));
    let output = B::float_matmul(kernel, columns.clone());
    let output = B::float_reshape(output, Shape::new([filters, batch, out_h, out_w]));
    (columns, B::float_swap_dims(output, 0, 1))
}

/// `[batch, channels, h, w]` as `[channels, batch * h * w]`, contiguous.
fn channels_first<B: Backend>(tensor: FloatTensor<B>) -> FloatTensor<B> {
    let [batch, channels, height, width] = dims::<B>(&tensor);
    let tensor = B::float_swap_dims(tensor, 0, 1);
    B::float_reshape(tensor, Shape::new([channels, batch * height * width]))
}

#[derive(Debug)]
struct Conv2dBackward;

impl<B: Backend> Backward<B, 2> for Conv2dBackward {
    /// The input, its patch matrix, the kernel and the geometry.
    type State = (
        FloatTensor<B>,
        FloatTensor<B>,
        FloatTensor<B>,
        PatchGeometry,
    );

    fn backward(self, ops: Ops<Self::State, 2>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [input_node, kernel_node] = ops.parents;
        let output_grad = grads.consume::<B>(&ops.node);
        let (x, columns, weight, geometry) = ops.state;
        let [filters, channels, k_h, k_w] = dims::<B>(&weight);
        let [batch, _, _, _] = dims::<B>(&output_grad);
        let flat_grad = channels_first::<B>(output_grad.clone());
        if let Some(node) = kernel_node {
            let kernel_grad =
                B::float_matmul(flat_grad.clone(), B::float_transpose(columns.clone()));
            let kernel_grad =
                B::float_reshape(kernel_grad, Shape::new([filters, channels, k_h, k_w]));
            grads.register::<B>(node.id, kernel_grad);
        }
        if let Some(node) = input_node {
            // Large outputs take flex's input gradient (a product and col2im per picture),
            // small ones one product over the batch and a fold: ILPO's second layer (16x16
            // outputs) trained in 33 ms against 41, the towers' second (3x3) in 5.6 against 9.5.
            let input_grad = if geometry.small_pixels() >= 64 {
                B::conv2d_x_backward(x, weight, output_grad, geometry.conv_options())
            } else {
                let kernel = B::float_reshape(weight, Shape::new([filters, geometry.patch_len()]));
                let columns_grad = B::float_matmul(B::float_transpose(kernel), flat_grad);
                let [height, width] = geometry.large;
                let folded = geometry.fold_columns(&host_values::<B>(columns_grad), batch);
                let folded = B::float_from_data(
                    TensorData::new(folded, [channels, batch, height, width]),
                    &columns.device(),
                );
                B::float_swap_dims(folded, 0, 1)
            };
            grads.register::<B>(node.id, input_grad);
        }
    }
}

#[derive(Debug)]
struct ConvTranspose2dBackward;

impl<B: Backend> Backward<B, 2> for ConvTranspose2dBackward {
    /// The input, the kernel and the layer's geometry.
    type State = (FloatTensor<B>, FloatTensor<B>, PatchGeometry);

    fn backward(self, ops: Ops<Self::State, 2>, grads: &mut Gradients, _: &mut Checkpointer) {
        let [input_node, kernel_node] = ops.parents;
        let output_grad = grads.consume::<B>(&ops.node);
        let (x, weight, geometry) = ops.state;
        let [batch, _, height, width] = dims::<B>(&x);
        let [channels_in, channels_out, k_h, k_w] = dims::<B>(&weight);
        // The output gradient's patches on the input's grid serve both gradients.
        let output_columns = matrix::<B>(
            geometry.columns(&host_values::<B>(output_grad), batch),
            [geometry.patch_len(), batch * height * width],
            &x,
        );
        if let Some(node) = input_node {
            let kernel = B::float_reshape(
                weight.clone(),
                Shape::new([channels_in, geometry.patch_len()]),
            );
            let input_grad = B::float_matmul(kernel, output_columns.clone());
            let input_grad =
                B::float_reshape(input_grad, Shape::new([channels_in, batch, height, width]));
            grads.register::<B>(node.id, B::float_swap_dims(input_grad, 0, 1));
        }
        if let Some(node) = kernel_node {
            let kernel_grad =
                B::float_matmul(channels_first::<B>(x), B::float_transpose(output_columns));
            let kernel_grad = B::float_reshape(
                kernel_grad,
                Shape::new([channels_in, channels_out, k_h, k_w]),
            );
            grads.register::<B>(node.id, kernel_grad);
        }
    }
}

impl<B: Backend, C: CheckpointStrategy> ConvGemmBackend for Autodiff<B, C> {
    fn gemm_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        geometry: PatchGeometry,
    ) -> FloatTensor<Self> {
        match Conv2dBackward
            .prepare::<C>([x.node(), weight.node()])
            .compute_bound()
            .stateful()
        {
            OpsKind::Tracked(prep) => {
                let input = x.primitive().clone();
                let kernel = weight.primitive().clone();
                let (columns, output) =
                    conv2d_forward::<B>(x.into_primitive(), weight.into_primitive(), &geometry);
                prep.finish((input, columns, kernel, geometry), output)
            }
            OpsKind::UnTracked(prep) => prep.finish(
                conv2d_forward::<B>(x.into_primitive(), weight.into_primitive(), &geometry).1,
            ),
        }
    }

    fn gemm_conv_transpose2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        options: ConvTransposeOptions<2>,
        geometry: PatchGeometry,
    ) -> FloatTensor<Self> {
        match ConvTranspose2dBackward
            .prepare::<C>([x.node(), weight.node()])
            .compute_bound()
            .stateful()
        {
            OpsKind::Tracked(prep) => {
                let state = (x.primitive().clone(), weight.primitive().clone(), geometry);
                let output =
                    B::conv_transpose2d(x.into_primitive(), weight.into_primitive(), None, options);
                prep.finish(state, output)
            }
            OpsKind::UnTracked(prep) => prep.finish(B::conv_transpose2d(
                x.into_primitive(),
                weight.into_primitive(),
                None,
                options,
            )),
        }
    }
}
