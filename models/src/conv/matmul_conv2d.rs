//! burn's `Conv2d` as the batch's patches times the kernel, by either route of
//! [`super::matmul_conv`]: the backend extension of [`super::conv_gemm`], or `Y = P Kᵀ + b`
//! with `P` gathered by `select`, whose backward pass autodiff derives as `dK = dYᵀ P`,
//! `db = Σ dY` and the input gradient `dY K` scattered back onto the picture.

use super::conv_gemm;
use super::matmul_conv::{MatmulConv, Route, route};
use super::patch_index::PatchGeometry;
use burn::nn::PaddingConfig2d;
use burn::nn::conv::Conv2d;
use burn::prelude::*;

impl MatmulConv for Conv2d {
    /// Grouped convolutions, and devices other than the CPU ones, run `Conv2d::forward`.
    fn matmul_forward(&self, input: Tensor<4>) -> Tensor<4> {
        if self.groups != 1 {
            return self.forward(input);
        }
        match route(&input.device()) {
            Route::Burn => self.forward(input),
            Route::Gather => matmul_conv2d(self, input),
            Route::Gemm if gathers_faster(self, &input) => matmul_conv2d(self, input),
            Route::Gemm => gemm_conv2d(self, input),
        }
    }
}

/// Whether the `select` route trains `conv` on `input` faster than the extension: for a first
/// layer (an input outside the graph) with short patches. The Nature CNN's first layer (patches
/// of 192 values) trained in 7-12 ms that way against 11-20 ms, ILPO's (48) in 14 against 15-17;
/// with longer patches the extension was as fast (the towers', 363) or faster (A.3's, 768: 12-15
/// ms against 14-19).
fn gathers_faster(conv: &Conv2d, input: &Tensor<4>) -> bool {
    let [_, channels, kernel_h, kernel_w] = conv.weight.dims();
    !input.is_tracked() && channels * kernel_h * kernel_w < 256
}

/// `(before, after)` padding of each side, as burn's `Conv2d` computes it (`Same` included).
fn padding_pairs(conv: &Conv2d, height: usize, width: usize) -> [(usize, usize); 2] {
    match conv.padding {
        PaddingConfig2d::Valid => [(0, 0); 2],
        PaddingConfig2d::Explicit(top, left, bottom, right) => [(top, bottom), (left, right)],
        PaddingConfig2d::Same => [
            same_padding(conv.kernel_size[0], conv.stride[0], height),
            same_padding(conv.kernel_size[1], conv.stride[1], width),
        ],
    }
}

/// burn's `Same`: the output has `ceil(size / stride)` pixels, the padding this needs split
/// with the odd pixel after.
fn same_padding(kernel: usize, stride: usize, size: usize) -> (usize, usize) {
    let total = match size.div_ceil(stride) {
        0 => 0,
        outputs => ((outputs - 1) * stride + kernel).saturating_sub(size),
    };
    (total / 2, total - total / 2)
}

/// The patch geometry of `conv` on `[channels, height, width]` pictures; panics naming the
/// shapes when the picture does not fit the layer.
fn geometry(conv: &Conv2d, channels: usize, height: usize, width: usize) -> PatchGeometry {
    let [_, kernel_channels, _, _] = conv.weight.dims();
    assert_eq!(
        channels, kernel_channels,
        "a convolution for {kernel_channels} channels got pictures of {channels}"
    );
    let pads = padding_pairs(conv, height, width);
    let sides = [height, width];
    let small = [0, 1].map(|axis| {
        let reach = conv.dilation[axis] * (conv.kernel_size[axis] - 1) + 1;
        let padded = sides[axis] + pads[axis].0 + pads[axis].1;
        assert!(
            padded >= reach,
            "a {:?} kernel (dilation {:?}) does not fit a {height}x{width} picture padded by {pads:?}",
            conv.kernel_size,
            conv.dilation
        );
        (padded - reach) / conv.stride[axis] + 1
    });
    PatchGeometry {
        channels,
        large: sides,
        small,
        kernel: conv.kernel_size,
        stride: conv.stride,
        dilation: conv.dilation,
        padding_begin: [pads[0].0, pads[1].0],
    }
}

/// `conv.forward(input)` through [`super::conv_gemm`]'s extension (the CPU devices, groups of
/// one only).
pub(crate) fn gemm_conv2d(conv: &Conv2d, input: Tensor<4>) -> Tensor<4> {
    let [_, channels, height, width] = input.dims();
    let geometry = geometry(conv, channels, height, width);
    let output = conv_gemm::conv2d(input, conv.weight.val(), geometry);
    match &conv.bias {
        Some(bias) => output + bias.val().reshape([1, -1, 1, 1]),
        None => output,
    }
}

/// `conv.forward(input)` as patches times kernel, whatever the device (groups of one only).
pub(crate) fn matmul_conv2d(conv: &Conv2d, input: Tensor<4>) -> Tensor<4> {
    let [batch, channels, height, width] = input.dims();
    let geometry = geometry(conv, channels, height, width);
    let device = input.device();
    let [out_h, out_w] = geometry.small;
    let patch = geometry.patch_len();
    let mut pictures: Tensor<2> = input.reshape([batch, geometry.large_len()]);
    if geometry.reads_padding() {
        pictures = Tensor::cat(vec![pictures, Tensor::zeros([batch, 1], &device)], 1);
    }
    let filters = conv.weight.dims()[0];
    let patches = pictures
        .select(1, geometry.index(&device))
        .reshape([batch * out_h * out_w, patch]);
    let kernel = conv.weight.val().reshape([filters, patch]).transpose();
    let mut output = patches.matmul(kernel);
    if let Some(bias) = &conv.bias {
        output = output + bias.val().unsqueeze_dim(0);
    }
    // Channels last in memory, read as `[batch, filters, out_h, out_w]`: the next operation
    // lays it out as it needs.
    output
        .reshape([batch, out_h, out_w, filters])
        .permute([0, 3, 1, 2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conv::matmul_conv::parity::{
        assert_follows_loss_curve, assert_same_training_step, device, max_difference,
    };
    use burn::nn::conv::Conv2dConfig;
    use burn::optim::{AdamConfig, GradientsParams};
    use burn::tensor::Distribution;

    /// One way of running a layer's `forward`.
    type ConvRoute = fn(&Conv2d, Tensor<4>) -> Tensor<4>;

    /// The two routes of this crate, each compared with burn's `Conv2d::forward`.
    const ROUTES: [(&str, ConvRoute); 2] = [("gather", matmul_conv2d), ("gemm", gemm_conv2d)];

    /// A layer and a batch of pictures; `case` is
    /// `(batch, channels, filters, [height, width], kernel, stride, dilation, padding)`.
    type Case = (
        usize,
        usize,
        usize,
        [usize; 2],
        [usize; 2],
        [usize; 2],
        [usize; 2],
        PaddingConfig2d,
    );

    #[rustfmt::skip]
    fn cases() -> Vec<Case> {
        use PaddingConfig2d::{Explicit, Same, Valid};
        vec![
            // The Nature CNN's first layer, shrunk: a kernel twice its stride.
            (2, 3, 4, [21, 21], [8, 8], [4, 4], [1, 1], Valid),
            (1, 2, 3, [9, 9], [4, 4], [2, 2], [1, 1], Explicit(1, 1, 1, 1)),
            (3, 3, 5, [11, 13], [3, 3], [1, 1], [1, 1], Explicit(0, 1, 2, 3)),
            (2, 4, 3, [13, 13], [5, 5], [3, 3], [1, 1], Explicit(2, 2, 2, 2)),
            (2, 2, 2, [7, 6], [2, 3], [1, 2], [1, 1], Valid),
            // A.3's value network: stride 2 and `Same`, kernels larger than the stride.
            (2, 3, 4, [25, 25], [16, 16], [2, 2], [1, 1], Same),
            (1, 4, 3, [4, 4], [2, 2], [2, 2], [1, 1], Same),
            (2, 3, 2, [10, 9], [4, 4], [4, 4], [1, 1], Same),
            (1, 2, 2, [5, 5], [1, 1], [1, 1], [1, 1], Valid),
            (2, 2, 3, [12, 11], [3, 3], [2, 1], [2, 3], Explicit(1, 2, 0, 1)),
        ]
    }

    fn layer(case: &Case, device: &Device) -> Conv2d {
        let (_, channels, filters, _, kernel, stride, dilation, padding) = case.clone();
        Conv2dConfig::new([channels, filters], kernel)
            .with_stride(stride)
            .with_dilation(dilation)
            .with_padding(padding)
            .init(device)
    }

    #[test]
    fn the_forward_pass_and_all_three_gradients_equal_burn_s() {
        let device = device();
        device.seed(1);
        for case in cases() {
            let (batch, channels, _, [height, width], ..) = case;
            let conv = layer(&case, &device);
            let pictures = Tensor::<4>::random(
                [batch, channels, height, width],
                Distribution::Normal(0.0, 1.0),
                &device,
            )
            .require_grad();
            let bias = conv.bias.as_ref().expect("the layer has a bias");
            for (route, ours) in ROUTES {
                let expected = conv.forward(pictures.clone());
                let got = ours(&conv, pictures.clone());
                let case = (route, &case);
                assert_same_training_step(&pictures, &conv.weight, bias, expected, got, &case);
            }
        }
    }

    #[test]
    fn same_padding_is_burn_s() {
        let device = device();
        for (kernel, stride, side) in [(16, 2, 25), (2, 2, 4), (3, 1, 7), (4, 3, 10), (5, 2, 2)] {
            let conv = Conv2dConfig::new([1, 1], [kernel, kernel])
                .with_stride([stride, stride])
                .with_padding(PaddingConfig2d::Same)
                .init(&device);
            let pictures = Tensor::<4>::random([1, 1, side, side], Distribution::Default, &device);
            let expected = conv.forward(pictures.clone());
            for (route, ours) in ROUTES {
                let got = ours(&conv, pictures.clone());
                assert_eq!(
                    got.dims(),
                    expected.dims(),
                    "{route} {kernel} {stride} {side}"
                );
                assert!(max_difference(got, expected.clone()) < 1e-4, "{route}");
            }
        }
    }

    #[test]
    #[should_panic(expected = "does not fit a 3x3 picture")]
    fn a_kernel_larger_than_the_picture_is_refused_with_the_shapes() {
        let device = device();
        let conv = Conv2dConfig::new([1, 1], [5, 5]).init(&device);
        gemm_conv2d(&conv, Tensor::zeros([1, 1, 3, 3], &device));
    }

    /// Conv 5x5/2 (padded) -> lrelu -> Conv 3x3/2 -> linear, as the tests' small network.
    #[derive(Module, Debug)]
    struct SmallNet {
        first: Conv2d,
        second: Conv2d,
        output: burn::nn::Linear,
    }

    impl SmallNet {
        fn forward(&self, pictures: Tensor<4>, conv: ConvRoute) -> Tensor<2> {
            let x = burn::tensor::activation::leaky_relu(conv(&self.first, pictures), 0.2);
            let x = burn::tensor::activation::leaky_relu(conv(&self.second, x), 0.2);
            self.output.forward(x.flatten(1, 3))
        }
    }

    #[test]
    fn adam_training_follows_burn_s_loss_curve() {
        let device = device();
        device.seed(3);
        let net = SmallNet {
            first: Conv2dConfig::new([3, 8], [5, 5])
                .with_stride([2, 2])
                .with_padding(PaddingConfig2d::Explicit(2, 2, 2, 2))
                .init(&device),
            second: Conv2dConfig::new([8, 8], [3, 3])
                .with_stride([2, 2])
                .init(&device),
            output: burn::nn::LinearConfig::new(8 * 3 * 3, 2).init(&device),
        };
        let pictures = Tensor::<4>::random([4, 3, 15, 15], Distribution::Default, &device);
        let targets = Tensor::<2>::random([4, 2], Distribution::Default, &device);
        let curve = |conv: ConvRoute| {
            let mut net = net.clone();
            let mut optim = AdamConfig::new().init();
            (0..8)
                .map(|_| {
                    let loss = (net.forward(pictures.clone(), conv) - targets.clone())
                        .powf_scalar(2.0)
                        .mean();
                    let value = loss.clone().into_scalar::<f32>();
                    let grads = GradientsParams::from_grads(loss.backward(), &net);
                    net = optim.step(1e-2, net.clone(), grads);
                    value
                })
                .collect::<Vec<f32>>()
        };
        let burn = curve(|layer, x| layer.forward(x));
        assert!(burn[7] < 0.5 * burn[0], "the network learns: {burn:?}");
        for (route, conv) in ROUTES {
            assert_follows_loss_curve(route, &burn, &curve(conv));
        }
    }
}
