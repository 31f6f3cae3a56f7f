//! The Q-network a DQN trains: an MLP for vector states (or small images, read as their
//! flattened pixels), the same with its inputs centred, or the Nature CNN for images.

use crate::{CentredMlpQNetwork, MlpQNetwork, NatureCnn, ObservationBatch};
use burn::prelude::*;

/// Any of the Q-networks, so one trainer serves vector and image environments.
// A run holds three of these (online, target, acting): the variants' size difference is moot.
#[allow(clippy::large_enum_variant)]
#[derive(Module, Debug)]
pub enum QNetwork {
    Mlp(MlpQNetwork),
    Cnn(NatureCnn),
    CentredMlp(CentredMlpQNetwork),
}

impl QNetwork {
    /// Q-values `[batch, num_actions]`; the MLP reads images as their flattened pixels. Panics
    /// if the CNN gets vectors, which the trainer rules out up front.
    pub fn forward(&self, observations: ObservationBatch) -> Tensor<2> {
        match (self, observations) {
            (QNetwork::Mlp(net), ObservationBatch::Vector(x)) => net.forward(x),
            (QNetwork::Cnn(net), ObservationBatch::Image(x)) => net.forward(x),
            (QNetwork::Mlp(net), ObservationBatch::Image(x)) => net.forward(x.flatten(1, 3)),
            (QNetwork::CentredMlp(net), ObservationBatch::Vector(x)) => net.forward(x),
            (QNetwork::CentredMlp(net), ObservationBatch::Image(x)) => net.forward(x.flatten(1, 3)),
            (QNetwork::Cnn(_), ObservationBatch::Vector(_)) => {
                panic!("the CNN Q-network takes images, got vector observations")
            }
        }
    }
}
