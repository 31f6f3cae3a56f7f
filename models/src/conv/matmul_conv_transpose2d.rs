//! burn's `ConvTranspose2d` with both gradients as one product each over the batch
//! ([`super::conv_gemm`]), or wholly as the input times the kernel folded onto the output: with `X` the
//! input as `[batch * h * w, channels_in]` and `K` as `[channels_in, channels_out * k_h * k_w]`,
//! `Y = col2im(X K) + b`, the scatter-add of [`super::patch_index`]'s map (see
//! [`super::matmul_conv`]). Autodiff derives `dX = gather(dY) Kᵀ` and `dK = Xᵀ gather(dY)`.

use super::conv_gemm;
use super::matmul_conv::{MatmulConv, Route, route};
use super::patch_index::PatchGeometry;
use burn::backend::ops::ConvTransposeOptions;
use burn::nn::conv::ConvTranspose2d;
use burn::prelude::*;
use burn::tensor::IndexingUpdateOp;

impl MatmulConv for ConvTranspose2d {
    /// Grouped layers and devices other than the CPU ones run `ConvTranspose2d::forward`.
    fn matmul_forward(&self, input: Tensor<4>) -> Tensor<4> {
        if self.groups != 1 {
            return self.forward(input);
        }
        match route(&input.device()) {
            Route::Burn => self.forward(input),
            Route::Gather => matmul_conv_transpose2d(self, input),
            Route::Gemm => gemm_conv_transpose2d(self, input),
        }
    }
}

/// The patch geometry of `layer` on `[channels_in, height, width]` inputs, its output the
/// large grid; panics naming the shapes when the input is empty or the padding crops the whole
/// output.
fn geometry(
    layer: &ConvTranspose2d,
    channels_in: usize,
    height: usize,
    width: usize,
) -> PatchGeometry {
    assert!(
        height > 0 && width > 0,
        "a transposed convolution got an empty {height}x{width} input"
    );
    let [kernel_channels, channels_out, _, _] = layer.weight.dims();
    assert_eq!(
        channels_in, kernel_channels,
        "a transposed convolution for {kernel_channels} channels got inputs of {channels_in}"
    );
    let sides = [height, width];
    let large = [0, 1].map(|axis| {
        let uncropped = (sides[axis] - 1) * layer.stride[axis]
            + layer.dilation[axis] * (layer.kernel_size[axis] - 1)
            + 1
            + layer.padding_out[axis];
        let cropped = 2 * layer.padding[axis];
        assert!(
            uncropped > cropped,
            "a transposed convolution padded by {:?} leaves no output of a {height}x{width} input",
            layer.padding
        );
        uncropped - cropped
    });
    PatchGeometry {
        channels: channels_out,
        large,
        small: sides,
        kernel: layer.kernel_size,
        stride: layer.stride,
        dilation: layer.dilation,
        padding_begin: layer.padding,
    }
}

/// `layer.forward(input)` through [`super::conv_gemm`]'s extension: the backend's forward pass,
/// both gradients as one product each (the CPU devices, groups of one only).
pub(crate) fn gemm_conv_transpose2d(layer: &ConvTranspose2d, input: Tensor<4>) -> Tensor<4> {
    let [_, channels_in, height, width] = input.dims();
    let geometry = geometry(layer, channels_in, height, width);
    let options = ConvTransposeOptions::new(
        layer.stride,
        layer.padding,
        layer.padding_out,
        layer.dilation,
        layer.groups,
    );
    let output = conv_gemm::conv_transpose2d(input, layer.weight.val(), options, geometry);
    match &layer.bias {
        Some(bias) => output + bias.val().reshape([1, -1, 1, 1]),
        None => output,
    }
}

/// `layer.forward(input)` as a product and a scatter-add, whatever the device (groups of one
/// only).
pub(crate) fn matmul_conv_transpose2d(layer: &ConvTranspose2d, input: Tensor<4>) -> Tensor<4> {
    let [batch, channels_in, height, width] = input.dims();
    let geometry = geometry(layer, channels_in, height, width);
    let device = input.device();
    let channels_out = geometry.channels;
    let [out_h, out_w] = geometry.large;
    let pixels: Tensor<2> = input
        .reshape([batch, channels_in, height * width])
        .swap_dims(1, 2)
        .reshape([batch * height * width, channels_in]);
    let kernel = layer
        .weight
        .val()
        .reshape([channels_in, geometry.patch_len()]);
    let products = pixels
        .matmul(kernel)
        .reshape([batch, geometry.small_pixels() * geometry.patch_len()]);
    let slots = geometry.large_len() + usize::from(geometry.reads_padding());
    let mut output = Tensor::<2>::zeros([batch, slots], &device).select_assign(
        1,
        geometry.index(&device),
        products,
        IndexingUpdateOp::Add,
    );
    if slots > geometry.large_len() {
        output = output.slice([0..batch, 0..geometry.large_len()]);
    }
    let output = output.reshape([batch, channels_out, out_h, out_w]);
    match &layer.bias {
        Some(bias) => output + bias.val().reshape([1, channels_out, 1, 1]),
        None => output,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conv::matmul_conv::parity::{
        assert_follows_loss_curve, assert_same_training_step, device,
    };
    use burn::nn::conv::ConvTranspose2dConfig;
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    /// One way of running a layer's `forward`.
    type LayerRoute = fn(&ConvTranspose2d, Tensor<4>) -> Tensor<4>;

    /// The two routes of this crate, each compared with burn's `ConvTranspose2d::forward`.
    const ROUTES: [(&str, LayerRoute); 2] = [
        ("gather", matmul_conv_transpose2d),
        ("gemm", gemm_conv_transpose2d),
    ];

    /// `(batch, channels_in, channels_out, [height, width], kernel, stride, padding,
    /// padding_out, dilation)`.
    type Case = (
        usize,
        usize,
        usize,
        [usize; 2],
        [usize; 2],
        [usize; 2],
        [usize; 2],
        [usize; 2],
        [usize; 2],
    );

    #[rustfmt::skip]
    fn cases() -> Vec<Case> {
        vec![
            // ILPO's generator layer: 4x4 at stride 2, one pixel cropped, from one pixel up.
            (2, 5, 3, [1, 1], [4, 4], [2, 2], [1, 1], [0, 0], [1, 1]),
            (1, 4, 2, [4, 4], [4, 4], [2, 2], [1, 1], [0, 0], [1, 1]),
            (3, 3, 4, [5, 7], [3, 3], [1, 1], [0, 0], [0, 0], [1, 1]),
            (2, 2, 3, [3, 4], [5, 3], [3, 2], [2, 1], [1, 0], [1, 1]),
            (2, 3, 2, [4, 3], [8, 8], [4, 4], [2, 3], [0, 0], [1, 1]),
            (1, 2, 2, [3, 3], [2, 2], [3, 3], [0, 0], [2, 1], [1, 1]),
            (2, 2, 3, [5, 4], [3, 2], [2, 1], [1, 0], [0, 0], [2, 3]),
            (2, 3, 3, [6, 6], [1, 1], [1, 1], [0, 0], [0, 0], [1, 1]),
        ]
    }

    fn layer(case: &Case, device: &Device) -> ConvTranspose2d {
        let (_, channels_in, channels_out, _, kernel, stride, padding, padding_out, dilation) =
            *case;
        ConvTranspose2dConfig::new([channels_in, channels_out], kernel)
            .with_stride(stride)
            .with_padding(padding)
            .with_padding_out(padding_out)
            .with_dilation(dilation)
            .init(device)
    }

    #[test]
    fn the_forward_pass_and_all_three_gradients_equal_burn_s() {
        let device = device();
        device.seed(2);
        for case in cases() {
            let (batch, channels_in, _, [height, width], ..) = case;
            let layer = layer(&case, &device);
            let input = Tensor::<4>::random(
                [batch, channels_in, height, width],
                Distribution::Normal(0.0, 1.0),
                &device,
            )
            .require_grad();
            let bias = layer.bias.as_ref().expect("the layer has a bias");
            for (route, ours) in ROUTES {
                let expected = layer.forward(input.clone());
                let got = ours(&layer, input.clone());
                let case = (route, &case);
                assert_same_training_step(&input, &layer.weight, bias, expected, got, &case);
            }
        }
    }

    #[test]
    #[should_panic(expected = "leaves no output of a 1x1 input")]
    fn padding_that_crops_everything_is_refused_with_the_shapes() {
        let device = device();
        let layer = ConvTranspose2dConfig::new([1, 1], [2, 2])
            .with_padding([1, 1])
            .init(&device);
        gemm_conv_transpose2d(&layer, Tensor::zeros([1, 1, 1, 1], &device));
    }

    #[test]
    fn adam_training_follows_burn_s_loss_curve() {
        let device = device();
        device.seed(4);
        let layers: Vec<ConvTranspose2d> = [(6, 4), (4, 2)]
            .into_iter()
            .map(|(inputs, outputs)| {
                ConvTranspose2dConfig::new([inputs, outputs], [4, 4])
                    .with_stride([2, 2])
                    .with_padding([1, 1])
                    .init(&device)
            })
            .collect();
        let codes = Tensor::<4>::random([3, 6, 2, 2], Distribution::Default, &device);
        let targets = Tensor::<4>::random([3, 2, 8, 8], Distribution::Default, &device);
        let curve = |route: LayerRoute| {
            let mut layers = layers.clone();
            let mut optim = AdamConfig::new().init();
            (0..8)
                .map(|_| {
                    let mut x = codes.clone();
                    for (i, layer) in layers.iter().enumerate() {
                        if i > 0 {
                            x = burn::tensor::activation::leaky_relu(x, 0.2);
                        }
                        x = route(layer, x);
                    }
                    let loss = (x - targets.clone()).powf_scalar(2.0).mean();
                    let value = loss.clone().into_scalar::<f32>();
                    let grads = GradientsParams::from_grads(loss.backward(), &layers);
                    layers = optim.step(1e-2, layers.clone(), grads);
                    value
                })
                .collect::<Vec<f32>>()
        };
        let burn = curve(|layer, x| layer.forward(x));
        assert!(burn[7] < 0.8 * burn[0], "the layers learn: {burn:?}");
        for (name, route) in ROUTES {
            assert_follows_loss_curve(name, &burn, &curve(route));
        }
    }
}
