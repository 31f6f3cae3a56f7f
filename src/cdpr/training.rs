//! Training a CDPR through burn's Learner (appendix A.2: SGD with momentum 0.9, learning rate
//! 1e-4, batch 32), on pairs from training mazes and training goal samples; validated on unseen
//! mazes and unseen goal samples.

use super::goal_pairs::{PairBatcher, level_mazes, sample_pairs};
use super::{CdprConfig, GoalBank, GoalDomain};
use crate::train::learner::{TrainingPlan, supervised_training, train_loader, valid_loader};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::optim::SgdConfig;
use burn::optim::momentum::MomentumConfig;
use burn::prelude::*;
use burn::train::Learner;
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_models::{EmbeddingTowerConfig, GoalPairs, TwinTowers, TwinTowersConfig};
use std::sync::Arc;

/// The twin towers as a Learner model.
#[derive(Module, Debug)]
struct CdprModel {
    towers: TwinTowers,
}

impl CdprModel {
    fn loss(&self, pairs: GoalPairs) -> Tensor<1> {
        self.towers.hinge_loss(pairs)
    }
}

crate::loss_only_steps!(CdprModel, GoalPairs, loss);

/// The towers for `config`'s rooms pictures (both towers take pictures of the maze's size).
pub fn cdpr_towers(config: &CdprConfig, device: &Device) -> Result<TwinTowers> {
    let side = config.rooms.image_side();
    TwinTowersConfig::new(EmbeddingTowerConfig::new(3, side, side))
        .try_init(device)
        .map_err(Error::Config)
}

/// Trains the CDPR of `domain` for `config.steps` gradient steps; returns it for inference.
pub fn train_cdpr(
    domain: GoalDomain,
    config: &CdprConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<TwinTowers> {
    config.validate()?;
    let side = config.rooms.image_side();
    let train_mazes = level_mazes(&config.rooms, MazeSplit::Train, config.training_mazes)?;
    // The validation loss's pairs: validation levels and goal samples, never the test split a
    // reported figure comes from.
    let valid_mazes = level_mazes(
        &config.rooms,
        MazeSplit::Validation,
        config.validation_mazes,
    )?;
    let train = sample_pairs(
        &train_mazes,
        config.goal_samples,
        config.steps * config.batch_size,
        seed,
    );
    let valid = sample_pairs(
        &valid_mazes,
        config.validation_goal_samples,
        config.validation_pairs,
        seed ^ 1,
    );
    let batcher = |mazes, split, samples| PairBatcher {
        mazes: Arc::new(mazes),
        goals: Arc::new(GoalBank::new(domain, split, samples, side)),
        cell_pixels: config.rooms.cell_pixels,
    };
    let device = device.clone().autodiff();
    let train_loader = train_loader(
        batcher(train_mazes, MazeSplit::Train, config.goal_samples),
        train,
        config.batch_size,
        seed,
        &device,
    );
    let valid_loader = valid_loader(
        batcher(
            valid_mazes,
            MazeSplit::Validation,
            config.validation_goal_samples,
        ),
        valid,
        config.batch_size,
        &device,
    );
    let model = CdprModel {
        towers: initialise_seeded(cdpr_towers(config, &device)?, &device, seed),
    };
    let optimizer = SgdConfig::new()
        .with_momentum(Some(
            MomentumConfig::new()
                .with_momentum(config.momentum)
                .with_dampening(0.0),
        ))
        .init();
    // The samples already are random draws: one epoch over them is `steps` steps.
    let one_epoch = TrainingPlan {
        epochs: 1,
        ..plan.clone()
    };
    let result = supervised_training::<CdprModel>(&one_epoch, train_loader, valid_loader)
        .launch(Learner::new(model, optimizer, config.learning_rate));
    if let Some(error) = result.error {
        return Err(Error::Model(format!(
            "CDPR training for {domain} goals failed: {error:?}"
        )));
    }
    Ok(result.model.towers)
}
