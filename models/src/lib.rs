//! The neural networks of perceptual-goals, as burn Modules with their losses beside them.
//!
//! Every network has a `#[derive(Config)]` struct whose `init(&device)` builds it on any burn
//! device (NdArray or Flex on the CPU, wgpu on a GPU): the backend is chosen at run time by the
//! device, so the same code trains everywhere.

mod action_remap;
mod bc_policy;
mod bco_networks;
mod centred_mlp_q_network;
mod context_translator;
mod conv_encoder;
mod conv_gemm;
mod cross_entropy;
mod embedding_tower;
mod freed_memory;
mod glorot;
mod hog;
mod image_generator;
mod latent_policy;
mod matmul_conv;
mod matmul_conv2d;
mod matmul_conv_transpose2d;
mod mlp_q_network;
mod nature_cnn;
mod observation_batch;
mod observation_encoder;
mod patch_columns;
mod patch_index;
mod polyak;
mod q_network;
mod state_embedding;
mod twin_towers;
mod value_network;
mod value_planner;

pub use action_remap::{ActionRemapNetwork, ActionRemapNetworkConfig};
pub use bc_policy::{BcPolicy, BcPolicyConfig};
pub use bco_networks::{BcoNetworksConfig, BcoPolicy, InverseDynamics};
pub use centred_mlp_q_network::{CentredMlpQNetwork, CentredMlpQNetworkConfig};
pub use context_translator::{ContextTranslator, ContextTranslatorConfig, TranslationLosses};
pub use conv_encoder::{ConvEncoder, ConvEncoderConfig};
pub use embedding_tower::{EmbeddingTower, EmbeddingTowerConfig};
pub use freed_memory::keep_freed_memory;
pub use glorot::{glorot_linear, glorot_part};
pub use hog::{Hog, HogConfig};
pub use latent_policy::{
    LatentDistance, LatentGenerator, LatentPolicyLosses, LatentPolicyNetwork,
    LatentPolicyNetworkConfig, LatentPrediction,
};
pub use matmul_conv::{
    CONV_SWITCH, ConvImplementation, MatmulConv, conv_implementation, set_conv_implementation,
};
pub use mlp_q_network::{MlpQNetwork, MlpQNetworkConfig};
pub use nature_cnn::{NatureCnn, NatureCnnConfig};
pub use observation_batch::ObservationBatch;
pub use observation_encoder::ObservationEncoder;
pub use polyak::soft_update;
pub use q_network::QNetwork;
pub use state_embedding::{StateEmbedding, StateEmbeddingConfig};
pub use twin_towers::{GoalPairs, TwinTowers, TwinTowersConfig};
pub use value_network::{ValueNetwork, ValueNetworkConfig};
pub use value_planner::{Perception, ValuePlanner, ValuePlannerConfig};
