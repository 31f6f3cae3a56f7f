//! The networks that imitate from demonstrations: BC, BCO and ILPO's latent policy and remapping.

pub(crate) mod action_remap;
pub(crate) mod bc_policy;
pub(crate) mod bco_networks;
mod cross_entropy;
mod image_generator;
pub(crate) mod latent_policy;
pub(crate) mod one_hot;
