//! The towers' ELU. burn's `Elu` selects between the input and `alpha (e^x - 1)` with
//! `mask_where`, whose forward and backward passes on Flex took 14.5 ms on the first layer's
//! `[64, 64, 12, 12]` activations, a tenth of the whole towers' training step. The same
//! function written as `relu(x) + alpha (e^{-relu(-x)} - 1)` took 3-6 ms: its values are
//! burn's, bit for bit (`-relu(-x)` is `x` below 0 and 0 above), and so are its gradients,
//! but at exactly 0, where it takes the slope 0 (of both relus) instead of burn's `alpha`, and
//! above about 88, where `e^x` overflows and burn's gradient is NaN while this one stays 1.

use burn::nn::Elu;
use burn::prelude::*;
use burn::tensor::activation::relu;

/// `activation.forward(x)`, faster on the CPU devices.
pub(crate) fn elu<const D: usize>(activation: &Elu, x: Tensor<D>) -> Tensor<D> {
    let below = relu(x.clone().neg()).neg();
    relu(x) + below.exp().sub_scalar(1.0).mul_scalar(activation.alpha)
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::EluConfig;
    use burn::tensor::{Distribution, TensorData};

    fn values_and_gradients(
        x: &Tensor<2>,
        f: impl Fn(Tensor<2>) -> Tensor<2>,
    ) -> (TensorData, TensorData) {
        let device = x.device().autodiff();
        let x = Tensor::from_data(x.to_data(), &device).require_grad();
        let y = f(x.clone());
        // Weights make every output's gradient count differently.
        let weights = Tensor::arange(1..y.shape().num_elements() as i64 + 1, &device)
            .float()
            .reshape(y.dims());
        let grads = (y.clone() * weights).sum().backward();
        (y.into_data(), x.grad(&grads).unwrap().into_data())
    }

    #[test]
    fn it_is_burns_elu_in_value_and_gradient() {
        let device = Device::default();
        device.seed(3);
        let x = Tensor::<2>::random([16, 32], Distribution::Normal(0.0, 3.0), &device);
        for alpha in [1.0, 0.3] {
            let activation = EluConfig::new().with_alpha(alpha).init();
            let (ours, our_grad) = values_and_gradients(&x, |x| elu(&activation, x));
            let (burns, burn_grad) = values_and_gradients(&x, |x| activation.forward(x));
            assert_eq!(ours, burns, "alpha {alpha}");
            assert_eq!(our_grad, burn_grad, "alpha {alpha}");
        }
    }

    #[test]
    fn a_huge_input_keeps_a_finite_gradient() {
        // e^120 overflows: burn's masked branch then gives 0 * inf = NaN, this one slope 1.
        let x = Tensor::<2>::from_floats([[120.0]], &Device::default());
        let activation = EluConfig::new().init();
        let (value, gradient) = values_and_gradients(&x, |x| elu(&activation, x));
        assert_eq!(value.iter::<f32>().next(), Some(120.0));
        assert_eq!(gradient.iter::<f32>().next(), Some(1.0));
    }

    #[test]
    fn at_zero_its_slope_is_zero() {
        let device = Device::default();
        let x = Tensor::<2>::zeros([1, 1], &device);
        let activation = EluConfig::new().init();
        let (value, gradient) = values_and_gradients(&x, |x| elu(&activation, x));
        assert_eq!(value.iter::<f32>().next(), Some(0.0));
        assert_eq!(gradient.iter::<f32>().next(), Some(0.0));
    }
}
