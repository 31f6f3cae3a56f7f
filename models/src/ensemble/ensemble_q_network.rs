//! The Q-networks that have an ensemble, as one type: what DQN's seeds train in lockstep.

use super::ensemble_centred_mlp_q_network::EnsembleCentredMlpQNetwork;
use super::ensemble_mlp_q_network::EnsembleMlpQNetwork;
use crate::QNetwork;
use burn::prelude::*;

/// S Q-networks of one kind as one module: member `s` computes what the [`QNetwork`] it was
/// stacked from computes. The Nature CNN has no ensemble (a convolution's cost is its
/// arithmetic, which S seeds multiply whatever the batching).
// A run holds three of these (online, target, acting): the variants' size difference is moot.
#[allow(clippy::large_enum_variant)]
#[derive(Module, Debug)]
pub enum EnsembleQNetwork {
    Mlp(EnsembleMlpQNetwork),
    CentredMlp(EnsembleCentredMlpQNetwork),
}

impl EnsembleQNetwork {
    /// The `networks` as members, in order: all MLPs or all centred MLPs of one shape. An error
    /// names a network with no ensemble or a mix of kinds.
    pub fn stack(networks: &[QNetwork]) -> Result<Self, String> {
        match networks.first() {
            None => Err("an ensemble needs at least one member".into()),
            Some(QNetwork::Mlp(_)) => networks
                .iter()
                .map(|n| match n {
                    QNetwork::Mlp(mlp) => Ok(mlp.clone()),
                    _ => Err("ensemble members must all be MLP Q-networks".to_string()),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|members| Self::Mlp(EnsembleMlpQNetwork::stack(&members))),
            Some(QNetwork::CentredMlp(_)) => networks
                .iter()
                .map(|n| match n {
                    QNetwork::CentredMlp(centred) => Ok(centred.clone()),
                    _ => Err("ensemble members must all be centred MLP Q-networks".to_string()),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(|members| Self::CentredMlp(EnsembleCentredMlpQNetwork::stack(&members))),
            Some(QNetwork::Cnn(_)) => {
                Err("the Nature CNN Q-network has no ensemble: its seeds train one by one".into())
            }
        }
    }

    pub fn members(&self) -> usize {
        match self {
            Self::Mlp(ensemble) => ensemble.members(),
            Self::CentredMlp(ensemble) => ensemble.members(),
        }
    }

    /// Member `index` as the plain network it stands for.
    pub fn member(&self, index: usize) -> QNetwork {
        match self {
            Self::Mlp(ensemble) => QNetwork::Mlp(ensemble.member(index)),
            Self::CentredMlp(ensemble) => QNetwork::CentredMlp(ensemble.member(index)),
        }
    }

    /// `[members, batch, input_dim]` flattened observations to `[members, batch, num_actions]`
    /// Q-values: member `s` reads `states[s]`.
    pub fn forward(&self, states: Tensor<3>) -> Tensor<3> {
        match self {
            Self::Mlp(ensemble) => ensemble.forward(states),
            Self::CentredMlp(ensemble) => ensemble.forward(states),
        }
    }
}
