//! ILPO step 1 through burn's Learner: the latent policy network trained on `(s, s')` pairs
//! with `L_min + L_exp` (eq. 42), Adam with beta1 = 0.5.

use super::{IlpoConfig, latent_network};
use crate::data::Demonstrations;
use crate::rl::observations::stack;
use crate::train::HostAdam;
use crate::train::learner::{LossOutput, TrainingPlan, loaders, supervised_training};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::optim::ModuleOptimizer;
use burn::prelude::*;
use burn::train::{InferenceStep, Learner, TrainOutput, TrainStep};
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{LatentPolicyNetwork, ObservationBatch};
use std::sync::Arc;

/// A batch of transitions as flat `[batch, dim]` tensors.
#[derive(Debug, Clone)]
pub struct PairBatch {
    pub states: Tensor<2>,
    pub next_states: Tensor<2>,
}

/// Batches transitions given as the index of their state in one copy of the demonstrations'
/// frames; the next state is the frame after it. Items holding both of their frames copied every
/// picture twice, 5 GB a level of A.4.2's 64x64 demonstrations; this copies it once.
#[derive(Debug, Clone)]
struct PairBatcher {
    space: ObservationSpace,
    frames: Arc<Vec<Observation>>,
}

impl Batcher<usize, PairBatch> for PairBatcher {
    fn batch(&self, items: Vec<usize>, device: &Device) -> PairBatch {
        let flat = |offset: usize| {
            stack(
                items.iter().map(|&i| &self.frames[i + offset]),
                self.space,
                device,
            )
            .map(ObservationBatch::flatten)
            .expect("demonstrations checked to share one space")
        };
        PairBatch {
            states: flat(0),
            next_states: flat(1),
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

/// burn's autodiff frees the graph entries of dropped tensors (such as each step's replaced
/// parameters, some 18 KB a step here) only when some backward pass runs. The hand-written
/// backward pass never calls one, so a backward pass over one tracked zero does.
fn free_dropped_graph_entries(device: &Device) {
    let _ = Tensor::<1>::zeros([1], device)
        .require_grad()
        .sum()
        .backward();
}

/// Vector networks take their gradients from the hand-written backward pass, pictures from
/// autodiff.
impl TrainStep for LatentPolicyModel {
    type Input = PairBatch;
    type Output = LossOutput;

    fn step(&self, batch: PairBatch) -> TrainOutput<LossOutput> {
        free_dropped_graph_entries(&batch.states.device());
        match self
            .network
            .losses_and_gradients(batch.states.clone(), batch.next_states.clone())
        {
            Some((losses, grads)) => TrainOutput {
                grads,
                item: LossOutput {
                    loss: losses.min + losses.expectation,
                },
            },
            None => {
                let loss = self.total_loss(batch);
                TrainOutput::new(self, loss.backward(), LossOutput { loss })
            }
        }
    }
}

impl InferenceStep for LatentPolicyModel {
    type Input = PairBatch;
    type Output = LossOutput;

    fn step(&self, batch: PairBatch) -> LossOutput {
        LossOutput {
            loss: self.total_loss(batch),
        }
    }
}

/// Appends `episodes`' frames to `frames` and returns the index of every transition's state.
fn transition_starts<'a>(
    episodes: impl IntoIterator<Item = &'a crate::data::Episode>,
    frames: &mut Vec<Observation>,
) -> Vec<usize> {
    let mut starts = Vec::new();
    for episode in episodes {
        let first = frames.len();
        starts.extend((first..).take(episode.transitions()));
        frames.extend(episode.observations.iter().cloned());
    }
    starts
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
    let network = latent_network(demos.space, num_actions, config)?;
    if config.epochs == 0 || config.batch_size == 0 {
        return Err(Error::Config(
            "ILPO step 1 needs epochs >= 1 and batch_size >= 1".into(),
        ));
    }
    if !(0.0..1.0).contains(&config.validation_share) {
        return Err(Error::Config(format!(
            "ILPO step 1's validation_share must lie in [0, 1), not {}",
            config.validation_share
        )));
    }
    let (train, valid) = if config.validation_share > 0.0 {
        demos.split_episodes(config.validation_share)
    } else {
        (demos.episodes.iter().collect(), Vec::new())
    };
    let mut frames = Vec::new();
    let train = transition_starts(train, &mut frames);
    let valid = transition_starts(valid, &mut frames);
    if train.len() < config.batch_size {
        return Err(Error::Config(format!(
            "{} demonstration transitions are fewer than one batch of {}",
            train.len(),
            config.batch_size
        )));
    }
    // The validation loss is only logged: without held-out episodes, every tenth training
    // transition costs a tenth of an epoch's forward passes.
    let valid = if valid.is_empty() {
        train.iter().copied().step_by(10).collect()
    } else {
        valid
    };
    let device = device.clone().autodiff();
    let batcher = PairBatcher {
        space: demos.space,
        frames: Arc::new(frames),
    };
    let (train_loader, valid_loader) =
        loaders(batcher, train, valid, config.batch_size, seed, &device);
    let model = LatentPolicyModel {
        network: initialise_seeded(network.init(&device), &device, seed),
    };
    // TensorFlow's Adam defaults (as `tensorflow_adam`) with beta1 = 0.5.
    let optimizer = ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8));
    let result = supervised_training::<LatentPolicyModel>(plan, train_loader, valid_loader)
        .launch(Learner::new(model, optimizer, config.learning_rate));
    if let Some(error) = result.error {
        return Err(Error::Model(format!("ILPO step 1 failed: {error:?}")));
    }
    Ok(result.model.network)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Episode;

    fn episode(values: &[f32]) -> Episode {
        Episode {
            observations: values
                .iter()
                .map(|&v| Observation::Vector(vec![v]))
                .collect(),
            actions: None,
            episode_return: None,
        }
    }

    #[test]
    fn each_state_index_is_followed_by_its_next_state_and_no_pair_spans_two_episodes() {
        let (first, second, single) = (
            episode(&[0.0, 1.0, 2.0]),
            episode(&[10.0, 11.0]),
            episode(&[20.0]),
        );
        let mut frames = Vec::new();
        let train = transition_starts([&first, &single], &mut frames);
        let valid = transition_starts([&second], &mut frames);
        assert_eq!(frames.len(), 6, "every frame once");
        let pairs = |starts: &[usize]| -> Vec<(f32, f32)> {
            starts
                .iter()
                .map(|&i| {
                    (
                        frames[i].as_vector().unwrap()[0],
                        frames[i + 1].as_vector().unwrap()[0],
                    )
                })
                .collect()
        };
        assert_eq!(pairs(&train), vec![(0.0, 1.0), (1.0, 2.0)]);
        assert_eq!(pairs(&valid), vec![(10.0, 11.0)]);
    }
}
