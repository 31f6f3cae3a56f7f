//! The gradients of eq. 42 for S vector latent policy networks at once, by the plain network's
//! hand-written backward pass (`imitation/latent_policy/gradients.rs`) run on `[S, ...]`
//! tensors: the same operations, one set for all S members, each member's from its own batch.

use super::EnsembleLatentPolicyNetwork;
use crate::LatentPolicyLosses;
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::imitation::latent_policy::gradients::through_leaky_relu;
use crate::imitation::one_hot::one_hot;
use burn::optim::GradientsParams;
use burn::prelude::*;
use burn::tensor::activation::softmax;

impl EnsembleLatentPolicyNetwork {
    /// Each member's losses of eq. 42 (`[members]` each) for its `(s, s')` pairs
    /// (`[members, batch, dim]`), and the gradients of the members' summed `L_min + L_exp`
    /// with respect to every parameter, on the network's device without autodiff: member `s`'s
    /// slice of every gradient is what `LatentPolicyNetwork::losses_and_gradients` gives
    /// member `s` alone.
    pub fn losses_and_gradients(
        &self,
        states: Tensor<3>,
        next_states: Tensor<3>,
    ) -> (LatentPolicyLosses, GradientsParams) {
        let network = self.valid();
        let (embedding, generator) = (&network.embedding, &network.generator);
        let slope = network.activation.negative_slope;
        let (states, next_states) = (states.inner(), next_states.inner());
        let [members, batch, dim] = states.dims();
        let z = network.num_latents;
        let device = states.device();

        // The forward pass of `losses`, keeping what the backward pass reads.
        let h1 = embedding.fc1.forward(states.clone());
        let a1 = leaky_relu(&network.activation, h1.clone());
        let e = embedding.fc2.forward(a1.clone());
        let u = leaky_relu(&network.activation, e.clone());
        let logits = network.prior.forward(u.clone());
        let pass = generator.pass(u.clone());
        let delta = (next_states - states.clone()).unsqueeze_dim::<4>(2); // [S, B, 1, D]
        let missed = pass.deltas.clone() - delta.clone(); // [S, B, Z, D]
        let errors: Tensor<3> = missed.clone().powf_scalar(2.0).sum_dim(3).squeeze_dim(3);
        let (min, closest) = errors.min_dim_with_indices(2); // [S, B, 1]
        let probs = softmax(logits, 2); // [S, B, Z]
        let expected = (probs.clone().unsqueeze_dim::<4>(3) * pass.deltas.clone()).sum_dim(2);
        let residual = expected - delta; // [S, B, 1, D]
        let losses = LatentPolicyLosses {
            min: min.mean_dim(1).reshape([members]),
            expectation: residual
                .clone()
                .powf_scalar(2.0)
                .sum_dim(3)
                .mean_dim(1)
                .reshape([members]),
        };

        let mut grads = GradientsParams::new();
        let scale = 2.0 / batch as f64;
        // L_min: only each transition's closest latent, row `(s * B + b) * Z + z*` of the
        // generator's layers flattened over the members, receives a gradient.
        let closest: Tensor<1, Int> = closest.reshape([members * batch]);
        let rows = Tensor::<1, Int>::arange(0..(members * batch) as i64, &device)
            .mul_scalar(z as i64)
            + closest.clone();
        let pick = |t: Tensor<3>| -> Tensor<3> {
            let width = t.dims()[2];
            t.reshape([members * batch * z, width])
                .select(0, rows.clone())
                .reshape([members, batch, width])
        };
        let out_grad = pick(missed.reshape([members, batch * z, dim])).mul_scalar(scale);
        let second_grad = generator
            .output
            .backward(pick(pass.second), out_grad, &mut grads);
        let second_grad = through_leaky_relu(second_grad, pick(pass.second_pre), slope);
        let first_grad = generator
            .fc2
            .backward(pick(pass.first), second_grad, &mut grads);
        let first_grad = through_leaky_relu(first_grad, pick(pass.first_pre), slope); // [S, B, h]
        // The first layer is `W_s u + W_z c(z) + b`: the state half sees each row once, the
        // latent half the sum of its latent's rows.
        let u_grad = generator
            .fc1_state
            .backward(u.clone(), first_grad.clone(), &mut grads);
        let chosen: Tensor<3> = one_hot(closest, z).reshape([members, batch, z]);
        let code_grad = chosen.swap_dims(1, 2).matmul(first_grad); // [S, Z, h]
        let codes_grad = generator
            .fc1_latent
            .backward(pass.latent_codes, code_grad, &mut grads);
        generator.latent_encoder.register_one_hot_gradients(
            through_leaky_relu(codes_grad, pass.latent_pre, slope),
            &mut grads,
        );

        // L_exp: the generator's predictions are constants; the prior and E_p learn.
        let expected_grad = residual.mul_scalar(scale); // [S, B, 1, D]
        let probs_grad: Tensor<3> = (pass.deltas * expected_grad).sum_dim(3).squeeze_dim(3);
        let logits_grad = probs.clone() * (probs_grad.clone() - (probs * probs_grad).sum_dim(2)); // softmax
        let u_grad = u_grad + network.prior.backward(u, logits_grad, &mut grads);
        let a1_grad = embedding
            .fc2
            .backward(a1, through_leaky_relu(u_grad, e, slope), &mut grads);
        embedding.fc1.register_gradients(
            states,
            through_leaky_relu(a1_grad, h1, slope),
            &mut grads,
        );
        (losses, grads)
    }
}
