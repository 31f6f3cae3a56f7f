//! Training IFO's translator on the same mazes and goal samples as CDPR: a goal picture of a
//! room's colour and the maze with the agent anywhere, to the maze with the agent in that room
//! (its intra-domain goal image).

use super::goal_pairs::level_mazes;
use super::{CdprConfig, GoalBank, GoalDomain};
use crate::rl::observations::rgb_batch;
use crate::train::adam::tensorflow_adam;
use crate::train::learner::{TrainingPlan, supervised_training, train_loader, valid_loader};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use burn::train::Learner;
use perceptual_goals_envs::maze::{Cell, MazeSplit};
use perceptual_goals_envs::rooms::{RoomColour, RoomsMaze};
use perceptual_goals_models::{ContextTranslator, ContextTranslatorConfig};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

/// Adam's step for the translator.
const LEARNING_RATE: f64 = 1e-3;

/// One translation example: a maze, the context's agent cell, a goal colour and sample.
#[derive(Debug, Clone)]
struct TranslationSample {
    maze: usize,
    context_cell: Cell,
    colour: RoomColour,
    goal: usize,
}

/// `(source, context, target)` batches, each `[batch, 3, height, width]`.
#[derive(Debug, Clone)]
struct TranslationBatch {
    sources: Tensor<4>,
    contexts: Tensor<4>,
    targets: Tensor<4>,
}

#[derive(Clone)]
struct TranslationBatcher {
    mazes: Arc<Vec<RoomsMaze>>,
    goals: Arc<GoalBank>,
    cell_pixels: usize,
}

impl Batcher<TranslationSample, TranslationBatch> for TranslationBatcher {
    fn batch(&self, items: Vec<TranslationSample>, device: &Device) -> TranslationBatch {
        let sources = items.iter().map(|s| self.goals.picture(s.colour, s.goal));
        let contexts: Vec<_> = items
            .iter()
            .map(|s| self.mazes[s.maze].render(s.context_cell, self.cell_pixels))
            .collect();
        let targets: Vec<_> = items
            .iter()
            .map(|s| {
                self.mazes[s.maze]
                    .goal_image(s.colour, self.cell_pixels)
                    .expect("samples name rooms of their maze")
            })
            .collect();
        let batch = |pictures| rgb_batch(pictures, device).expect("one size per set");
        TranslationBatch {
            sources: batch(sources.collect::<Vec<_>>()),
            contexts: batch(contexts.iter().collect()),
            targets: batch(targets.iter().collect()),
        }
    }
}

fn sample(
    mazes: &[RoomsMaze],
    goal_samples: usize,
    count: usize,
    seed: u64,
) -> Vec<TranslationSample> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let maze = rng.random_range(0..mazes.len());
            let rooms = mazes[maze].rooms();
            let free: Vec<Cell> = mazes[maze].free_cells().collect();
            TranslationSample {
                maze,
                context_cell: free[rng.random_range(0..free.len())],
                colour: rooms[rng.random_range(0..rooms.len())].colour,
                goal: rng.random_range(0..goal_samples),
            }
        })
        .collect()
}

/// The translator as a Learner model.
#[derive(Module, Debug)]
struct IfoModel {
    translator: ContextTranslator,
}

impl IfoModel {
    fn loss(&self, batch: TranslationBatch) -> Tensor<1> {
        self.translator
            .losses(batch.sources, batch.contexts, batch.targets)
            .total()
    }
}

crate::loss_only_steps!(IfoModel, TranslationBatch, loss);

/// The translator for `config`'s rooms pictures.
pub fn ifo_translator(config: &CdprConfig, device: &Device) -> Result<ContextTranslator> {
    let side = config.rooms.image_side();
    ContextTranslatorConfig::new(3, side, side)
        .try_init(device)
        .map_err(Error::Config)
}

/// Trains IFO's translator for `domain` goals with CDPR's mazes, goal samples, batch size and
/// steps (Adam 1e-3); returns it for inference.
pub fn train_ifo(
    domain: GoalDomain,
    config: &CdprConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<ContextTranslator> {
    config.validate()?;
    let side = config.rooms.image_side();
    let batcher = |split, mazes, samples| -> Result<TranslationBatcher> {
        Ok(TranslationBatcher {
            mazes: Arc::new(level_mazes(&config.rooms, split, mazes)?),
            goals: Arc::new(GoalBank::new(domain, split, samples, side)),
            cell_pixels: config.rooms.cell_pixels,
        })
    };
    let train = batcher(MazeSplit::Train, config.training_mazes, config.goal_samples)?;
    // The validation loss's items: validation levels and goal samples, never the test split.
    let valid = batcher(
        MazeSplit::Validation,
        config.validation_mazes,
        config.validation_goal_samples,
    )?;
    let train_items = sample(
        &train.mazes,
        config.goal_samples,
        config.steps * config.batch_size,
        seed,
    );
    let valid_items = sample(
        &valid.mazes,
        config.validation_goal_samples,
        config.validation_pairs,
        seed ^ 1,
    );
    let device = device.clone().autodiff();
    let train_loader = train_loader(train, train_items, config.batch_size, seed, &device);
    let valid_loader = valid_loader(valid, valid_items, config.batch_size, &device);
    let model = IfoModel {
        translator: initialise_seeded(ifo_translator(config, &device)?, &device, seed),
    };
    let one_epoch = TrainingPlan {
        epochs: 1,
        ..plan.clone()
    };
    let result = supervised_training::<IfoModel>(&one_epoch, train_loader, valid_loader)
        .launch(Learner::new(model, tensorflow_adam().init(), LEARNING_RATE));
    if let Some(error) = result.error {
        return Err(Error::Model(format!(
            "IFO training for {domain} goals failed: {error:?}"
        )));
    }
    Ok(result.model.translator)
}
