//! How networks take observations in: the batch's layout, the embeddings of vectors and pictures.

pub(crate) mod conv_encoder;
pub(crate) mod observation_batch;
pub(crate) mod observation_encoder;
pub(crate) mod state_embedding;
