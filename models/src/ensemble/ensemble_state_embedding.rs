//! S state embeddings `E_p` ([`StateEmbedding`]) as one module: the embedding BC's, BCO's and
//! ILPO's vector-state ensembles share.

use super::ensemble_linear::EnsembleLinear;
use crate::ensemble::member_leaky_relu::leaky_relu;
use crate::{ObservationEncoder, StateEmbedding};
use burn::nn::LeakyRelu;
use burn::prelude::*;

/// Member `s` computes exactly what the [`StateEmbedding`] it was stacked from computes.
#[derive(Module, Debug)]
pub struct EnsembleStateEmbedding {
    pub(crate) fc1: EnsembleLinear,
    pub(crate) fc2: EnsembleLinear,
    pub(crate) activation: LeakyRelu,
}

impl EnsembleStateEmbedding {
    /// The `embeddings` as members, in order; all of one configuration.
    pub fn stack(embeddings: &[StateEmbedding]) -> Self {
        assert!(
            !embeddings.is_empty(),
            "an ensemble needs at least one member"
        );
        Self {
            fc1: EnsembleLinear::stack_each(embeddings, |e| &e.fc1),
            fc2: EnsembleLinear::stack_each(embeddings, |e| &e.fc2),
            activation: embeddings[0].activation.clone(),
        }
    }

    /// [`Self::stack`] of the networks' encoders, which must embed vector states: ensembles
    /// here are for the small vector networks, whose per-seed steps are dominated by per-op
    /// overhead.
    pub(crate) fn stack_encoders<'a>(
        encoders: impl Iterator<Item = &'a ObservationEncoder>,
    ) -> Self {
        let embeddings: Vec<StateEmbedding> = encoders
            .map(|encoder| match encoder {
                ObservationEncoder::Vector(embedding) => embedding.clone(),
                ObservationEncoder::Image(_) => {
                    panic!("ensembles take networks of vector states, not pictures")
                }
            })
            .collect();
        Self::stack(&embeddings)
    }

    pub fn members(&self) -> usize {
        self.fc1.members()
    }

    /// Member `index` as the plain embedding it stands for.
    pub fn member(&self, index: usize) -> StateEmbedding {
        StateEmbedding {
            fc1: self.fc1.member(index),
            fc2: self.fc2.member(index),
            activation: self.activation.clone(),
        }
    }

    /// `[members, batch, input_dim]` to `[members, batch, output_dim]`.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        self.fc2
            .forward(leaky_relu(&self.activation, self.fc1.forward(states)))
    }
}
