//! Gradient-norm clipping member by member. burn's `GradientClipping::Norm` scales each
//! parameter tensor by that tensor's own norm; on an ensemble's `[S, ...]` tensor that norm
//! mixes the members, so one member's large gradient would shrink every other member's step.
//! Clipping each member's slice by the slice's norm gives every member the step it would take
//! alone with burn's clipping.

use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::prelude::*;

/// Scales each member's slice of every gradient in `grads` (those of `module`'s parameters,
/// which hold `members` slices one after the other: `[S, ...]` tensors, or a batch norm's
/// `[S * features]`) to a norm of at most `max_norm`, exactly as burn's
/// `GradientClipping::Norm(max_norm)` scales a separate network's parameter tensor.
pub fn clip_member_gradients<M: Module>(
    module: &M,
    grads: &mut GradientsParams,
    max_norm: f32,
    members: usize,
) {
    module.visit(&mut MemberClipping {
        grads,
        max_norm,
        members,
    });
}

struct MemberClipping<'a> {
    grads: &'a mut GradientsParams,
    max_norm: f32,
    members: usize,
}

impl ModuleVisitor for MemberClipping<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let Some(gradient) = self.grads.remove::<D>(param.id) else {
            return;
        };
        let dims = gradient.dims();
        let members = self.members;
        let norms: Tensor<2> = gradient
            .clone()
            .reshape([members as i32, -1])
            .square()
            .sum_dim(1)
            .sqrt();
        // burn's coefficient: threshold / (norm + the smallest positive float), at most 1.
        let coefficients =
            (norms.add_scalar(f32::MIN_POSITIVE).recip() * self.max_norm).clamp_max(1.0);
        let clipped = (gradient.reshape([members as i32, -1]) * coefficients).reshape(dims);
        self.grads.register(param.id, clipped);
    }
}
