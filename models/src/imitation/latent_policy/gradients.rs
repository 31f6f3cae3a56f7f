//! The gradients of eq. 42 for vector latent policy networks, by a hand-written backward pass.
//! At Acrobot's sizes autodiff's bookkeeping of some 80 small operations a step cost more than
//! their arithmetic. Written out, the backward pass also runs the generator's layers only on
//! each transition's closest latent, the only one `L_min` differentiates, instead of on all |Z|.

use super::{Generator, LatentPolicyLosses, LatentPolicyNetwork};
use crate::ObservationEncoder;
use crate::imitation::one_hot::one_hot;
use burn::nn::Linear;
use burn::optim::GradientsParams;
use burn::prelude::*;
use burn::tensor::activation::softmax;

/// `grad * lrelu'(pre)` for a leaky ReLU of slope `slope` applied to `pre` (burn's: slope 1 at 0).
pub(crate) fn through_leaky_relu<const D: usize>(
    grad: Tensor<D>,
    pre: Tensor<D>,
    slope: f64,
) -> Tensor<D> {
    grad * pre
        .greater_equal_elem(0.0)
        .float()
        .mul_scalar(1.0 - slope)
        .add_scalar(slope)
}

/// Registers the gradients of `layer`'s parameters, given the gradient `grad` of its output on
/// `input`.
fn register_linear(layer: &Linear, input: Tensor<2>, grad: Tensor<2>, grads: &mut GradientsParams) {
    if let Some(bias) = &layer.bias {
        let width = grad.dims()[1];
        grads.register(bias.id, grad.clone().sum_dim(0).reshape([width]));
    }
    grads.register(layer.weight.id, input.transpose().matmul(grad));
}

/// [`register_linear`], returning the gradient of `input`.
fn backward_linear(
    layer: &Linear,
    input: Tensor<2>,
    grad: Tensor<2>,
    grads: &mut GradientsParams,
) -> Tensor<2> {
    let input_grad = grad.clone().matmul(layer.weight.val().transpose());
    register_linear(layer, input, grad, grads);
    input_grad
}

impl LatentPolicyNetwork {
    /// The losses of eq. 42 for `(s, s')` pairs and the gradients of `L_min + L_exp` with respect
    /// to every parameter, on the network's device without autodiff; `None` for picture
    /// networks. The same values as autodiff gives for [`Self::losses`], up to rounding.
    pub fn losses_and_gradients(
        &self,
        states: Tensor<2>,
        next_states: Tensor<2>,
    ) -> Option<(LatentPolicyLosses, GradientsParams)> {
        let network = self.valid();
        let (ObservationEncoder::Vector(embedding), Generator::Vector(generator)) =
            (&network.embedding, &network.generator)
        else {
            return None;
        };
        let slope = network.activation.negative_slope;
        let (states, next_states) = (states.inner(), next_states.inner());
        let [batch, dim] = states.dims();
        let z = network.num_latents;
        let device = states.device();
        let [fc1, fc2] = embedding.layers();

        // The forward pass of `losses`, keeping what the backward pass reads.
        let h1 = fc1.forward(states.clone());
        let a1 = network.activation.forward(h1.clone());
        let e = fc2.forward(a1.clone());
        let u = network.activation.forward(e.clone());
        let logits = network.prior.forward(u.clone());
        let pass = generator.pass(u.clone(), z);
        let delta = (next_states - states.clone()).unsqueeze_dim::<3>(1); // [B, 1, D]
        let missed = pass.deltas.clone() - delta.clone(); // [B, Z, D]
        let errors: Tensor<2> = missed.clone().powf_scalar(2.0).sum_dim(2).squeeze_dim(2);
        let (min, closest) = errors.min_dim_with_indices(1); // [B, 1]
        let probs = softmax(logits, 1); // [B, Z]
        let expected = (probs.clone().unsqueeze_dim::<3>(2) * pass.deltas.clone()).sum_dim(1);
        let residual = expected - delta; // [B, 1, D]
        let losses = LatentPolicyLosses {
            min: min.mean(),
            expectation: residual.clone().powf_scalar(2.0).sum_dim(2).mean(),
        };

        let mut grads = GradientsParams::new();
        let scale = 2.0 / batch as f64;
        // L_min: only each transition's closest latent, row `b * Z + z*` of the generator's
        // layers, receives a gradient.
        let closest: Tensor<1, Int> = closest.reshape([batch]);
        let rows = Tensor::<1, Int>::arange(0..batch as i64, &device).mul_scalar(z as i64)
            + closest.clone();
        let pick = |t: Tensor<2>| t.select(0, rows.clone());
        let out_grad = pick(missed.reshape([batch * z, dim])).mul_scalar(scale);
        let second_grad =
            backward_linear(&generator.output, pick(pass.second), out_grad, &mut grads);
        let second_grad = through_leaky_relu(second_grad, pick(pass.second_pre), slope);
        let first_grad = backward_linear(&generator.fc2, pick(pass.first), second_grad, &mut grads);
        let first_grad = through_leaky_relu(first_grad, pick(pass.first_pre), slope); // [B, h]
        // The first layer is `W_s u + W_z c(z) + b`: the state half sees each row once, the
        // latent half the sum of its latent's rows.
        let u_grad = backward_linear(
            &generator.fc1_state,
            u.clone(),
            first_grad.clone(),
            &mut grads,
        );
        let code_grad = one_hot(closest, z).transpose().matmul(first_grad); // [Z, h]
        let codes_grad = backward_linear(
            &generator.fc1_latent,
            pass.latent_codes,
            code_grad,
            &mut grads,
        );
        let latents = Tensor::<1, Int>::arange(0..z as i64, &device);
        register_linear(
            &generator.latent_encoder,
            one_hot(latents, z),
            through_leaky_relu(codes_grad, pass.latent_pre, slope),
            &mut grads,
        );

        // L_exp: the generator's predictions are constants; the prior and E_p learn.
        let expected_grad = residual.mul_scalar(scale); // [B, 1, D]
        let probs_grad: Tensor<2> = (pass.deltas * expected_grad).sum_dim(2).squeeze_dim(2);
        let logits_grad = probs.clone() * (probs_grad.clone() - (probs * probs_grad).sum_dim(1)); // softmax
        let u_grad = u_grad + backward_linear(&network.prior, u, logits_grad, &mut grads);
        let a1_grad = backward_linear(fc2, a1, through_leaky_relu(u_grad, e, slope), &mut grads);
        register_linear(
            fc1,
            states,
            through_leaky_relu(a1_grad, h1, slope),
            &mut grads,
        );
        Some((losses, grads))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ConvEncoderConfig, LatentPolicyNetworkConfig};
    use burn::module::{ModuleVisitor, Param};

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray().autodiff()
    }

    /// Every float parameter's id, rank and number of values.
    struct Parameters(Vec<(burn::module::ParamId, usize, usize)>);

    impl ModuleVisitor for Parameters {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0
                .push((param.id, D, param.val().shape().num_elements()));
        }
    }

    fn gradient(grads: &GradientsParams, id: burn::module::ParamId, rank: usize) -> Vec<f32> {
        match rank {
            1 => grads
                .get::<1>(id)
                .map(|t| t.try_to_vec_as::<f32>().unwrap()),
            _ => grads
                .get::<2>(id)
                .map(|t| t.try_to_vec_as::<f32>().unwrap()),
        }
        .unwrap_or_else(|| panic!("no gradient for parameter {id}"))
    }

    #[test]
    fn hand_written_gradients_match_autodiff_for_every_parameter() {
        let device = device();
        device.seed(7);
        for latents in [1, 3] {
            let net = LatentPolicyNetworkConfig::new(6, latents)
                .with_latent_width(32)
                .with_generator_hidden(16)
                .init(&device);
            let states = Tensor::<2>::random(
                [9, 6],
                burn::tensor::Distribution::Normal(0.0, 2.0),
                &device,
            );
            let next = states.clone()
                + Tensor::<2>::random(
                    [9, 6],
                    burn::tensor::Distribution::Normal(0.0, 0.5),
                    &device,
                );
            let losses = net.losses(states.clone(), next.clone());
            let (min, expectation) = (losses.min.clone(), losses.expectation.clone());
            let autodiff = GradientsParams::from_grads((min + expectation).backward(), &net);
            let (hand_losses, hand) = net.losses_and_gradients(states, next).unwrap();
            let value = |t: Tensor<1>| t.inner().into_scalar::<f32>();
            assert!((value(losses.min) - value(hand_losses.min)).abs() < 1e-4);
            assert!((value(losses.expectation) - value(hand_losses.expectation)).abs() < 1e-4);

            let mut parameters = Parameters(Vec::new());
            net.visit(&mut parameters);
            assert_eq!(hand.len(), parameters.0.len(), "one gradient per parameter");
            for (id, rank, size) in parameters.0 {
                let (expected, actual) = (gradient(&autodiff, id, rank), gradient(&hand, id, rank));
                assert_eq!((expected.len(), actual.len()), (size, size));
                let largest = expected.iter().fold(0.0f32, |m, g| m.max(g.abs()));
                for (e, a) in expected.iter().zip(&actual) {
                    assert!(
                        (e - a).abs() <= 1e-4 * largest.max(1e-3),
                        "|Z| = {latents}, parameter {id}: autodiff {e}, by hand {a}"
                    );
                }
            }
        }
    }

    #[test]
    fn picture_networks_are_left_to_autodiff() {
        let device = device();
        let encoder = ConvEncoderConfig::new(3, 8, 8, vec![4, 8, 8]);
        let net = LatentPolicyNetworkConfig::image(encoder, 2).init(&device);
        let states = Tensor::zeros([2, 192], &device);
        assert!(net.losses_and_gradients(states.clone(), states).is_none());
    }
}
