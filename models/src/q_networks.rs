//! The Q-networks a DQN trains, and the soft update of its target network.

pub(crate) mod centred_mlp_q_network;
pub(crate) mod mlp_q_network;
pub(crate) mod nature_cnn;
pub(crate) mod polyak;
pub(crate) mod q_network;
