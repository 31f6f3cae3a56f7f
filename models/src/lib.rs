//! The neural networks of perceptual-goals, as burn Modules with their losses beside them.
//!
//! Every network has a `#[derive(Config)]` struct whose `init(&device)` builds it on any burn
//! device (NdArray or Flex on the CPU, wgpu on a GPU): the backend is chosen at run time by the
//! device, so the same code trains everywhere.
//!
//! The folders, by what the networks are for:
//!
//! - `q_networks/`: the Q-networks a DQN trains and the soft update of its target network;
//! - `cdpr/`: CDPR's twin towers, and IFO's context translator that it is compared with;
//! - `pvo/`: PVO's value network, its value-iteration planner and its MLP for vector states;
//! - `imitation/`: BC, BCO and ILPO (the latent policy, its picture generator, the remapping);
//! - `observations/`: the observation batch and the state embeddings the networks share;
//! - `conv/`: the convolutions on the CPU devices, as matrix products over the batch;
//! - `ensemble/`: S copies of a network as one module, so S seeds train as one computation.
//!
//! At the top, what belongs to no one family: `glorot` (TF-slim's initialisation, which most
//! networks use) and `hog` (the hand-defined descriptor a perceptual reward compares).

mod cdpr;
mod conv;
mod ensemble;
mod glorot;
mod hog;
mod imitation;
mod observations;
mod pvo;
mod q_networks;

pub use ensemble::ensemble_action_remap::EnsembleActionRemapNetwork;
pub use ensemble::ensemble_bc_policy::EnsembleBcPolicy;
pub use ensemble::ensemble_bco_policy::EnsembleBcoPolicy;
pub use ensemble::ensemble_centred_mlp_q_network::EnsembleCentredMlpQNetwork;
pub use ensemble::ensemble_inverse_dynamics::EnsembleInverseDynamics;
pub use ensemble::ensemble_latent_policy::{EnsembleLatentPolicyNetwork, EnsembleLatentPrediction};
pub use ensemble::ensemble_linear::EnsembleLinear;
pub use ensemble::ensemble_mlp_q_network::EnsembleMlpQNetwork;
pub use ensemble::ensemble_q_network::EnsembleQNetwork;
pub use ensemble::ensemble_state_embedding::EnsembleStateEmbedding;
pub use ensemble::member_gradient_clipping::clip_member_gradients;
pub use glorot::{glorot_linear, glorot_part};
pub use hog::{Hog, HogConfig};

pub use q_networks::centred_mlp_q_network::{CentredMlpQNetwork, CentredMlpQNetworkConfig};
pub use q_networks::mlp_q_network::{MlpQNetwork, MlpQNetworkConfig};
pub use q_networks::nature_cnn::{NatureCnn, NatureCnnConfig};
pub use q_networks::polyak::soft_update;
pub use q_networks::q_network::QNetwork;

pub use cdpr::context_translator::{ContextTranslator, ContextTranslatorConfig, TranslationLosses};
pub use cdpr::embedding_tower::{EmbeddingTower, EmbeddingTowerConfig};
pub use cdpr::twin_towers::{GoalPairs, TwinTowers, TwinTowersConfig};

pub use pvo::value_mlp::{ValueMlp, ValueMlpConfig};
pub use pvo::value_network::{ValueNetwork, ValueNetworkConfig};
pub use pvo::value_planner::{Perception, ValuePlanner, ValuePlannerConfig};

pub use imitation::action_remap::{ActionRemapNetwork, ActionRemapNetworkConfig};
pub use imitation::bc_policy::{BcPolicy, BcPolicyConfig};
pub use imitation::bco_networks::{BcoNetworksConfig, BcoPolicy, InverseDynamics};
pub use imitation::latent_policy::{
    LatentDistance, LatentGenerator, LatentPolicyLosses, LatentPolicyNetwork,
    LatentPolicyNetworkConfig, LatentPrediction,
};

pub use observations::conv_encoder::{ConvEncoder, ConvEncoderConfig};
pub use observations::observation_batch::ObservationBatch;
pub use observations::observation_encoder::ObservationEncoder;
pub use observations::state_embedding::{StateEmbedding, StateEmbeddingConfig};

pub use conv::matmul_conv::{
    CONV_SWITCH, ConvImplementation, MatmulConv, conv_implementation, set_conv_implementation,
};
