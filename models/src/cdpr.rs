//! CDPR's twin network of image towers, and IFO's context translator that it is compared with.

pub(crate) mod context_translator;
pub(crate) mod embedding_tower;
mod fast_elu;
pub(crate) mod twin_towers;
