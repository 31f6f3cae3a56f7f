//! Behavioural cloning: supervised learning of `pi(a|s)` from demonstrated state-action pairs,
//! trained through burn's `Learner` (dashboard, checkpoints, resumption).

use crate::data::{Demonstrations, Episode};
use crate::train::adam::tensorflow_adam;
use crate::train::learner::{TrainingPlan, loaders, supervised_training};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use burn::train::metric::AccuracyMetric;
use burn::train::{ClassificationOutput, InferenceStep, Learner, TrainOutput, TrainStep};
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{BcPolicy, BcPolicyConfig};
use serde::{Deserialize, Serialize};

/// BC hyperparameters (appendix A.4.1.2: Adam 2e-4, batch 32, 1000 epochs). The default
/// trains 100 epochs: on noisy Acrobot demonstrations the validation loss stops falling between
/// 100 and 250 epochs and the greedy return is the expert's from 100 on
/// (`docs/notes/bco-budget.md`, "BC's epochs").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BcConfig {
    pub epochs: usize,
    pub batch_size: usize,
    pub learning_rate: f64,
    /// Share of episodes held out for the validation split.
    pub validation_share: f64,
    pub eval_episodes: usize,
}

impl Default for BcConfig {
    fn default() -> Self {
        Self {
            epochs: 100,
            batch_size: 32,
            learning_rate: 2e-4,
            validation_share: 0.1,
            eval_episodes: 20,
        }
    }
}

/// One demonstrated `(s, a)` pair.
#[derive(Debug, Clone)]
pub struct StateAction {
    pub state: Vec<f32>,
    pub action: usize,
}

/// A batch of `(s, a)` pairs as tensors.
#[derive(Debug, Clone)]
pub struct StateActionBatch {
    pub states: Tensor<2>,
    pub actions: Tensor<1, Int>,
}

#[derive(Debug, Clone)]
struct StateActionBatcher {
    dim: usize,
}

impl Batcher<StateAction, StateActionBatch> for StateActionBatcher {
    fn batch(&self, items: Vec<StateAction>, device: &Device) -> StateActionBatch {
        let n = items.len();
        let states: Vec<f32> = items.iter().flat_map(|i| i.state.iter().copied()).collect();
        let actions: Vec<i64> = items.iter().map(|i| i.action as i64).collect();
        StateActionBatch {
            states: Tensor::from_data(TensorData::new(states, [n, self.dim]), device),
            actions: Tensor::from_data(TensorData::new(actions, [n]), device),
        }
    }
}

/// The BC policy as a Learner model: cross-entropy on the demonstrated actions.
#[derive(Module, Debug)]
pub struct BcModel {
    pub policy: BcPolicy,
}

impl BcModel {
    fn forward_classification(&self, batch: StateActionBatch) -> ClassificationOutput {
        let logits = self.policy.forward(batch.states);
        let loss = self.policy.loss(logits.clone(), batch.actions.clone());
        ClassificationOutput::new(loss, logits, batch.actions)
    }
}

impl TrainStep for BcModel {
    type Input = StateActionBatch;
    type Output = ClassificationOutput;
    fn step(&self, batch: StateActionBatch) -> TrainOutput<ClassificationOutput> {
        let output = self.forward_classification(batch);
        TrainOutput::new(self, output.loss.backward(), output)
    }
}

impl InferenceStep for BcModel {
    type Input = StateActionBatch;
    type Output = ClassificationOutput;
    fn step(&self, batch: StateActionBatch) -> ClassificationOutput {
        self.forward_classification(batch)
    }
}

fn state_actions(episodes: &[&Episode], num_actions: usize) -> Result<Vec<StateAction>> {
    let mut items = Vec::new();
    for episode in episodes {
        let actions = episode.actions.as_ref().ok_or_else(|| {
            Error::Config("behavioural cloning needs demonstrations with actions".into())
        })?;
        for (observation, &action) in episode.observations.iter().zip(actions) {
            if action >= num_actions {
                return Err(Error::Config(format!(
                    "a demonstrated action is {action} but the environment has {num_actions} actions"
                )));
            }
            let Observation::Vector(state) = observation else {
                return Err(Error::Config("this BC policy takes vector states".into()));
            };
            items.push(StateAction {
                state: state.clone(),
                action,
            });
        }
    }
    Ok(items)
}

/// Trains a BC policy on `demos` (which must carry actions) and returns it for inference.
pub fn train_bc(
    demos: &Demonstrations,
    num_actions: usize,
    config: &BcConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<BcPolicy> {
    let ObservationSpace::Vector { dim } = demos.space else {
        return Err(Error::Config(
            "behavioural cloning here takes vector states, not images".into(),
        ));
    };
    if config.epochs == 0 || config.batch_size == 0 {
        return Err(Error::Config(
            "BC needs epochs >= 1 and batch_size >= 1".into(),
        ));
    }
    let (train, valid) = demos.split_episodes(config.validation_share);
    let train = state_actions(&train, num_actions)?;
    let valid = state_actions(&valid, num_actions)?;
    // With a single episode there is nothing to hold out: validate on the training pairs.
    let valid = if valid.is_empty() {
        train.clone()
    } else {
        valid
    };
    if train.len() < config.batch_size {
        return Err(Error::Config(format!(
            "{} training pairs are fewer than one batch of {}",
            train.len(),
            config.batch_size
        )));
    }
    let device = device.clone().autodiff();
    let (train_loader, valid_loader) = loaders(
        StateActionBatcher { dim },
        train,
        valid,
        config.batch_size,
        seed,
        &device,
    );
    let model = BcModel {
        policy: initialise_seeded(
            BcPolicyConfig::new(dim, num_actions).init(&device),
            &device,
            seed,
        ),
    };
    let training = supervised_training::<BcModel>(plan, train_loader, valid_loader)
        .metric_train_numeric(AccuracyMetric::new())
        .metric_valid_numeric(AccuracyMetric::new());
    let optimizer = tensorflow_adam().init();
    let result = training.launch(Learner::new(model, optimizer, config.learning_rate));
    if let Some(error) = result.error {
        return Err(Error::Model(format!("BC training failed: {error:?}")));
    }
    Ok(result.model.policy)
}
