//! A first-layer convolution as one matrix product over the whole batch: every picture's
//! patches (`unfold`, a strided view) times the flattened kernel.
//!
//! burn-flex's convolution runs one small product per picture, and on a network's first layer
//! over small pictures it spends more time packing and copying than multiplying. The CDPR
//! tower's Conv1 (128 pictures of 45x45x3 to 12x12x64) takes 43 ms this way for the forward
//! pass and the weight gradient, against 58-66 ms through `Conv2d::forward`, and the tower's
//! whole hinge-loss step 206 ms against 241 ms (`cargo bench --bench cdpr`). Only for inputs
//! that need no gradient (pictures, not hidden maps): the gradient of `unfold` through the
//! backward pass is a slow loop of slices. Without a kernel gradient to compute (inference),
//! `Conv2d::forward` is at least as fast (123 against 130 ms for 256 pictures, in timings that
//! varied by 15% on repeats), so it is used then.

use burn::nn::PaddingConfig2d;
use burn::nn::conv::Conv2d;
use burn::prelude::*;
use burn::tensor::ops::PadMode;

/// `conv.forward(pictures)`, computed as patches times kernel while the kernel is trained.
/// Falls back to `conv.forward` for inference and for what it does not cover: groups,
/// dilation, or `Same` padding.
pub fn patch_conv(conv: &Conv2d, pictures: Tensor<4>) -> Tensor<4> {
    let weight = conv.weight.val();
    if !weight.is_require_grad() {
        return conv.forward(pictures);
    }
    let (top, left, bottom, right) = match conv.padding {
        PaddingConfig2d::Valid => (0, 0, 0, 0),
        PaddingConfig2d::Explicit(top, left, bottom, right) => (top, left, bottom, right),
        PaddingConfig2d::Same => return conv.forward(pictures),
    };
    if conv.groups != 1 || conv.dilation != [1, 1] {
        return conv.forward(pictures);
    }
    let [batch, channels, height, width] = pictures.dims();
    let [kernel_h, kernel_w] = conv.kernel_size;
    let [stride_h, stride_w] = conv.stride;
    let (padded_h, padded_w) = (height + top + bottom, width + left + right);
    if padded_h < kernel_h || padded_w < kernel_w {
        return conv.forward(pictures);
    }
    let (out_h, out_w) = (
        (padded_h - kernel_h) / stride_h + 1,
        (padded_w - kernel_w) / stride_w + 1,
    );
    let filters = weight.dims()[0];
    let patch = channels * kernel_h * kernel_w;
    let padded = pictures.pad([(top, bottom), (left, right)], PadMode::Constant(0.0));
    // [batch, channels, out_h, out_w, kernel_h, kernel_w], then one row per output pixel.
    let patches = padded
        .unfold::<5, _>(2, kernel_h, stride_h)
        .unfold::<6, _>(3, kernel_w, stride_w)
        .permute([0, 2, 3, 1, 4, 5])
        .reshape([batch * out_h * out_w, patch]);
    let mut output = patches.matmul(weight.reshape([filters, patch]).transpose());
    if let Some(bias) = &conv.bias {
        output = output + bias.val().unsqueeze::<2>();
    }
    output
        .reshape([batch, out_h, out_w, filters])
        .permute([0, 3, 1, 2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::conv::Conv2dConfig;
    use burn::tensor::Distribution;

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    fn max_difference(a: Tensor<4>, b: Tensor<4>) -> f32 {
        (a - b).abs().max().into_scalar::<f32>()
    }

    #[test]
    fn equals_the_convolution_for_strides_paddings_and_odd_sizes() {
        // On an autodiff device the kernel needs a gradient, so the patch path runs.
        let device = device().autodiff();
        let cases = [
            (
                3,
                8,
                [11, 11],
                [4, 4],
                PaddingConfig2d::Explicit(5, 5, 5, 5),
                45,
            ),
            (2, 4, [4, 4], [2, 2], PaddingConfig2d::Valid, 17),
            (
                1,
                3,
                [3, 5],
                [1, 2],
                PaddingConfig2d::Explicit(0, 1, 2, 3),
                9,
            ),
            (3, 2, [5, 5], [1, 1], PaddingConfig2d::Same, 12),
        ];
        for (channels, filters, kernel, stride, padding, side) in cases {
            let conv = Conv2dConfig::new([channels, filters], kernel)
                .with_stride(stride)
                .with_padding(padding.clone())
                .init(&device);
            assert!(conv.weight.val().is_require_grad());
            let pictures =
                Tensor::<4>::random([3, channels, side, side], Distribution::Default, &device);
            let expected = conv.forward(pictures.clone());
            let got = patch_conv(&conv, pictures);
            assert_eq!(got.dims(), expected.dims(), "{padding:?}");
            assert!(max_difference(got, expected) < 1e-4, "{padding:?}");
        }
    }

    #[test]
    fn gives_the_convolution_weight_gradient() {
        let device = device().autodiff();
        let conv = Conv2dConfig::new([3, 4], [5, 5])
            .with_stride([2, 2])
            .with_padding(PaddingConfig2d::Explicit(2, 2, 2, 2))
            .init(&device);
        let pictures = Tensor::<4>::random([2, 3, 13, 13], Distribution::Default, &device);
        let gradient = |output: Tensor<4>| {
            let grads = output.powf_scalar(2.0).sum().backward();
            conv.weight.grad(&grads).expect("the kernel is a parameter")
        };
        let expected = gradient(conv.forward(pictures.clone()));
        let got = gradient(patch_conv(&conv, pictures));
        assert!(max_difference(got, expected) < 1e-3);
    }
}
