//! Ensembles: S independent copies of a network held as one module whose parameters carry a
//! leading member dimension, so S seeds' forward and backward passes run as one computation
//! and one optimizer step updates all S.

pub(crate) mod ensemble_action_remap;
pub(crate) mod ensemble_bc_policy;
pub(crate) mod ensemble_bco_policy;
pub(crate) mod ensemble_centred_mlp_q_network;
pub(crate) mod ensemble_inverse_dynamics;
pub(crate) mod ensemble_latent_policy;
pub(crate) mod ensemble_linear;
pub(crate) mod ensemble_mlp_q_network;
pub(crate) mod ensemble_q_network;
pub(crate) mod ensemble_state_embedding;
mod member_cross_entropy;
pub(crate) mod member_gradient_clipping;
mod member_leaky_relu;
#[cfg(test)]
mod side_by_side;
