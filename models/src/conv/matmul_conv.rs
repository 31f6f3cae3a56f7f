//! Which code runs the convolutions: burn's layers, or matrix products over the batch on the
//! CPU devices.
//!
//! burn-flex runs a convolution's forward pass natively but has no backward pass of its own:
//! burn derives the input gradient as a transposed convolution and the kernel gradient as a
//! convolution of the input by the output gradient (for an 8x8 stride-4 kernel, a 20x20 kernel
//! at dilation 4), slow for large kernels. Two routes here replace it with matrix products:
//!
//! - [`super::conv_gemm`], a burn backend extension with its own backward pass: a convolution
//!   is one product over the batch forward, one for the kernel gradient and one, folded back
//!   (col2im), for the input gradient; a transposed convolution keeps flex's forward pass and
//!   takes both gradients as one product each;
//! - differentiable tensor operations (`PGS_CONV=matmul`): the patches gathered by one
//!   `select` through a precomputed index ([`super::patch_index`]) and one `matmul`, whose
//!   backward passes autodiff derives (the `select`'s is a scatter-add).
//!
//! The default on the CPU devices is the extension, except for first layers with short patches,
//! which gather faster: the Nature CNN, A.3's full-width value network and the A.2 towers train
//! 1.4-1.8x as fast as with burn's layers, ILPO's image step 1.2x (`docs/benchmarks.md`).
//!
//! The device decides: on Flex and NdArray the extension runs; on other devices (wgpu, whose
//! CubeCL kernels have implicit-GEMM gradients of their own) burn's `Conv2d::forward` and
//! `ConvTranspose2d::forward` do, as they do for grouped layers. The environment variable
//! `PGS_CONV` overrides the choice for the whole process:
//!
//! - unset (or any other value): [`ConvImplementation::Fastest`], the extension (and `select`
//!   for first layers with short patches);
//! - `PGS_CONV=matmul`: [`ConvImplementation::MatrixProducts`], the differentiable operations;
//! - `PGS_CONV=burn`: [`ConvImplementation::Burn`], burn's own everywhere.
//!
//! So every timing can be taken each way on one build; benchmarks that time them in one
//! process use [`set_conv_implementation`]. Either way the parameters stay in burn's `Conv2d`
//! and `ConvTranspose2d`, so saved models load unchanged.

use burn::prelude::*;
use std::sync::atomic::{AtomicU8, Ordering};

/// `forward`, computed as matrix products on the CPU devices (see the module documentation).
pub trait MatmulConv {
    /// The same function as the layer's `forward`, with the same gradients.
    fn matmul_forward(&self, input: Tensor<4>) -> Tensor<4>;
}

/// Which code runs the convolutions on the CPU devices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConvImplementation {
    /// burn's own `Conv2d::forward` and `ConvTranspose2d::forward` (`PGS_CONV=burn`).
    Burn,
    /// The backend extension of [`super::conv_gemm`], `select` for first layers with short
    /// patches (the default).
    Fastest,
    /// Differentiable tensor operations: `select` and `matmul` (`PGS_CONV=matmul`).
    MatrixProducts,
}

/// The environment variable that overrides the implementation: `burn` or `matmul`.
pub const CONV_SWITCH: &str = "PGS_CONV";

/// Not yet read from the environment.
const UNREAD: u8 = 0;
const BURN: u8 = 1;
const FASTEST: u8 = 2;
const MATRIX_PRODUCTS: u8 = 3;

static CHOICE: AtomicU8 = AtomicU8::new(UNREAD);

fn encode(choice: ConvImplementation) -> u8 {
    match choice {
        ConvImplementation::Burn => BURN,
        ConvImplementation::Fastest => FASTEST,
        ConvImplementation::MatrixProducts => MATRIX_PRODUCTS,
    }
}

/// The implementation in force: [`CONV_SWITCH`] as read on first use, unless
/// [`set_conv_implementation`] changed it since.
pub fn conv_implementation() -> ConvImplementation {
    let mut choice = CHOICE.load(Ordering::Relaxed);
    if choice == UNREAD {
        let from_env = match std::env::var(CONV_SWITCH).as_deref() {
            Ok("burn") => BURN,
            Ok("matmul") => MATRIX_PRODUCTS,
            _ => FASTEST,
        };
        // A concurrent `set_conv_implementation` wins over the environment.
        choice =
            match CHOICE.compare_exchange(UNREAD, from_env, Ordering::Relaxed, Ordering::Relaxed) {
                Ok(_) => from_env,
                Err(set) => set,
            };
    }
    match choice {
        BURN => ConvImplementation::Burn,
        MATRIX_PRODUCTS => ConvImplementation::MatrixProducts,
        _ => ConvImplementation::Fastest,
    }
}

/// Overrides [`CONV_SWITCH`] for the rest of the process, for benchmarks that time the
/// implementations in one run. Layers read it at every call.
pub fn set_conv_implementation(choice: ConvImplementation) {
    CHOICE.store(encode(choice), Ordering::Relaxed);
}

/// The code that runs a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Route {
    /// burn's own `forward`.
    Burn,
    /// Differentiable tensor operations: patches gathered by `select`, one `matmul`.
    Gather,
    /// The backend extension of [`super::conv_gemm`], with its own backward pass.
    Gemm,
}

/// The route of `layer` on `device`: on the CPU devices (Flex, NdArray), as the implementation
/// in force says; burn's own elsewhere.
pub(crate) fn route(device: &Device) -> Route {
    if !is_cpu(device) {
        return Route::Burn;
    }
    match conv_implementation() {
        ConvImplementation::Burn => Route::Burn,
        ConvImplementation::Fastest => Route::Gemm,
        ConvImplementation::MatrixProducts => Route::Gather,
    }
}

/// Whether `device` (with or without autodiff) is one of burn's own CPU backends.
fn is_cpu(device: &Device) -> bool {
    let hardware = device.clone().inner();
    #[allow(deprecated)] // NdArray is deprecated upstream; the tests run on it
    let ndarray = Device::ndarray();
    hardware == Device::flex() || hardware == ndarray
}

/// What the parity tests of both layers share: a layer here against burn's on one input.
#[cfg(test)]
pub(crate) mod parity {
    use burn::prelude::*;
    use burn::tensor::Distribution;
    use std::fmt::Debug;

    #[allow(deprecated)]
    pub fn device() -> Device {
        Device::ndarray().autodiff()
    }

    pub fn max_difference<const D: usize>(a: Tensor<D>, b: Tensor<D>) -> f32 {
        (a - b).abs().max().into_scalar::<f32>()
    }

    /// Asserts that `ours` (a training's losses through `route`) follows `burn`'s step for step
    /// within 1e-3.
    pub fn assert_follows_loss_curve(route: &str, burn: &[f32], ours: &[f32]) {
        for (step, (b, o)) in burn.iter().zip(ours).enumerate() {
            assert!(
                (b - o).abs() < 1e-3,
                "{route}, step {step}: {burn:?} against {ours:?}"
            );
        }
    }

    /// Asserts that `got` (this crate's layer on `input`) equals `expected` (burn's), and so
    /// do the gradients of `input`, `weight` and `bias`, to 1e-4.
    pub fn assert_same_training_step(
        input: &Tensor<4>,
        weight: &Tensor<4>,
        bias: &Tensor<1>,
        expected: Tensor<4>,
        got: Tensor<4>,
        case: &dyn Debug,
    ) {
        assert_eq!(got.dims(), expected.dims(), "{case:?}");
        assert!(
            max_difference(got.clone(), expected.clone()) < 1e-4,
            "{case:?}"
        );
        // A random weighting of the outputs, so every output's gradient differs; centred, so
        // the gradients' sums stay near 1 in size and f32 resolves 1e-4 in them.
        let weights = Tensor::<4>::random(
            expected.dims(),
            Distribution::Normal(0.0, 1.0),
            &expected.device(),
        );
        let gradients = |output: Tensor<4>| {
            let grads = (output * weights.clone()).sum().backward();
            (
                input.grad(&grads).expect("the input needs a gradient"),
                weight.grad(&grads).expect("the kernel is a parameter"),
                bias.grad(&grads).expect("the bias is a parameter"),
            )
        };
        let (input_grad, kernel, bias) = gradients(expected);
        let (got_input, got_kernel, got_bias) = gradients(got);
        assert!(input_grad.clone().abs().max().into_scalar::<f32>() > 0.1);
        assert!(max_difference(got_input, input_grad) < 1e-4, "{case:?}");
        assert!(max_difference(got_kernel, kernel) < 1e-4, "{case:?}");
        assert!(max_difference(got_bias, bias) < 1e-4, "{case:?}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cpu_devices_take_the_implementation_in_force_with_or_without_autodiff() {
        #[allow(deprecated)]
        let ndarray = Device::ndarray();
        let choice = conv_implementation();
        for device in [Device::flex(), ndarray] {
            assert!(is_cpu(&device.clone().autodiff()), "{device:?}");
            let expected = match choice {
                ConvImplementation::Burn => Route::Burn,
                ConvImplementation::Fastest => Route::Gemm,
                ConvImplementation::MatrixProducts => Route::Gather,
            };
            assert_eq!(route(&device), expected);
            assert_eq!(route(&device.clone().autodiff()), expected);
        }
    }
}
