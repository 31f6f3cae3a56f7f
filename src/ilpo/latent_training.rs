//! ILPO step 1 through burn's Learner: the latent policy network trained on `(s, s')` pairs
//! with `L_min + L_exp` (eq. 42), Adam with beta1 = 0.5.

use super::IlpoConfig;
use crate::adam::tensorflow_adam;
use crate::data::Demonstrations;
use crate::learner::{TrainingPlan, loaders, supervised_training};
use crate::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use burn::train::Learner;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{LatentPolicyNetwork, LatentPolicyNetworkConfig};

/// One observed transition, without its action.
#[derive(Debug, Clone)]
pub struct TransitionPair {
    pub state: Vec<f32>,
    pub next_state: Vec<f32>,
}

/// A batch of transitions as `[batch, dim]` tensors.
#[derive(Debug, Clone)]
pub struct PairBatch {
    pub states: Tensor<2>,
    pub next_states: Tensor<2>,
}

#[derive(Debug, Clone)]
struct PairBatcher {
    dim: usize,
}

impl Batcher<TransitionPair, PairBatch> for PairBatcher {
    fn batch(&self, items: Vec<TransitionPair>, device: &Device) -> PairBatch {
        let n = items.len();
        let states: Vec<f32> = items.iter().flat_map(|i| i.state.iter().copied()).collect();
        let next: Vec<f32> = items
            .iter()
            .flat_map(|i| i.next_state.iter().copied())
            .collect();
        PairBatch {
            states: Tensor::from_data(TensorData::new(states, [n, self.dim]), device),
            next_states: Tensor::from_data(TensorData::new(next, [n, self.dim]), device),
        }
    }
}

/// The latent policy network as a Learner model.
#[derive(Module, Debug)]
struct LatentPolicyModel {
    network: LatentPolicyNetwork,
}

impl LatentPolicyModel {
    fn total_loss(&self, batch: PairBatch) -> Tensor<1> {
        let losses = self.network.losses(batch.states, batch.next_states);
        losses.min + losses.expectation
    }
}

crate::loss_only_steps!(LatentPolicyModel, PairBatch, total_loss);

/// Every `(s, s')` of `episodes` as flat vectors.
pub(crate) fn transition_pairs<'a>(
    episodes: impl IntoIterator<Item = &'a crate::data::Episode>,
) -> Vec<TransitionPair> {
    let vector = |o: &Observation| o.as_vector().expect("checked to be vector states").to_vec();
    episodes
        .into_iter()
        .flat_map(|e| e.observations.windows(2))
        .map(|w| TransitionPair {
            state: vector(&w[0]),
            next_state: vector(&w[1]),
        })
        .collect()
}

/// Trains the latent policy network on the demonstrations' transitions (no actions are read)
/// and returns it for inference. `num_actions` is |A|, the default |Z|.
pub fn train_latent_policy(
    demos: &Demonstrations,
    num_actions: usize,
    config: &IlpoConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<LatentPolicyNetwork> {
    let ObservationSpace::Vector { dim } = demos.space else {
        return Err(Error::Config(
            "ILPO here takes vector states; image ILPO is the platformer's".into(),
        ));
    };
    let num_latents = config.num_latents.unwrap_or(num_actions);
    if num_latents == 0 {
        return Err(Error::Config(
            "ILPO needs at least one latent action (num_latents = 0)".into(),
        ));
    }
    if config.epochs == 0 || config.batch_size == 0 {
        return Err(Error::Config(
            "ILPO step 1 needs epochs >= 1 and batch_size >= 1".into(),
        ));
    }
    let (train, valid) = demos.split_episodes(0.1);
    let train = transition_pairs(train);
    let valid = transition_pairs(valid);
    if train.len() < config.batch_size {
        return Err(Error::Config(format!(
            "{} demonstration transitions are fewer than one batch of {}",
            train.len(),
            config.batch_size
        )));
    }
    let valid = if valid.is_empty() {
        train.clone()
    } else {
        valid
    };
    let device = device.clone().autodiff();
    let (train_loader, valid_loader) = loaders(
        PairBatcher { dim },
        train,
        valid,
        config.batch_size,
        seed,
        &device,
    );
    let model = LatentPolicyModel {
        network: initialise_seeded(
            LatentPolicyNetworkConfig::new(dim, num_latents).init(&device),
            &device,
            seed,
        ),
    };
    let optimizer = tensorflow_adam().with_beta_1(0.5).init();
    let result = supervised_training::<LatentPolicyModel>(plan, train_loader, valid_loader)
        .launch(Learner::new(model, optimizer, config.learning_rate));
    if let Some(error) = result.error {
        return Err(Error::Model(format!("ILPO step 1 failed: {error:?}")));
    }
    Ok(result.model.network)
}
