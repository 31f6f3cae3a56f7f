//! Ensembles: S independent copies of a network held as one module whose parameters carry a
//! leading member dimension, so S seeds' forward and backward passes run as one computation
//! and one optimizer step updates all S.

pub(crate) mod ensemble_centred_mlp_q_network;
pub(crate) mod ensemble_linear;
pub(crate) mod ensemble_mlp_q_network;
pub(crate) mod ensemble_q_network;
pub(crate) mod member_gradient_clipping;
