//! Training a CDPR through burn's Learner (appendix A.2: SGD with momentum 0.9, learning rate
//! 1e-4, batch 32). [`fit_towers`] is the loop every pair source shares; [`train_cdpr`] feeds it
//! pairs from training mazes and training goal samples, validated on unseen mazes and unseen goal
//! samples.

use super::goal_pairs::{PairBatcher, level_mazes};
use super::{CdprConfig, GoalBank, GoalDomain};
use crate::train::learner::{TrainingPlan, supervised_training, train_loader, valid_loader};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::optim::SgdConfig;
use burn::optim::momentum::MomentumConfig;
use burn::prelude::*;
use burn::train::Learner;
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_models::{EmbeddingTowerConfig, GoalPairs, TwinTowers, TwinTowersConfig};
use std::fmt::Debug;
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

/// Where eq. 29's pairs come from: rows drawn at random, which the source (a batcher) renders
/// into the four picture batches. Rooms mazes and a user's own pictures are two such sources.
pub(super) trait PairSource<Row>: Batcher<Row, GoalPairs> + 'static {
    /// `count` rows drawn with `seed`.
    fn draw(&self, count: usize, seed: u64) -> Vec<Row>;
}

/// How the towers are optimised, whatever the pairs.
pub(super) struct Optimisation {
    pub learning_rate: f64,
    pub momentum: f64,
    pub batch_size: usize,
    /// Gradient steps, each on `batch_size` freshly drawn rows.
    pub steps: usize,
    /// Rows the validation loss is measured on.
    pub validation_pairs: usize,
}

/// Trains the towers `build` makes on a device (freshly, so their weights are drawn from
/// `seed`) on the first source's pairs for `optimisation.steps` steps, validating on the second
/// one's; returns them for inference. `what` names the training in an error.
pub(super) fn fit_towers<Row, P>(
    build: impl FnOnce(&Device) -> Result<TwinTowers>,
    (train, valid): (P, P),
    optimisation: &Optimisation,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
    what: &str,
) -> Result<TwinTowers>
where
    Row: Clone + Debug + Send + Sync + 'static,
    P: PairSource<Row>,
{
    let batch_size = optimisation.batch_size;
    let train_rows = train.draw(optimisation.steps * batch_size, seed);
    let valid_rows = valid.draw(optimisation.validation_pairs, seed ^ 1);
    let device = device.clone().autodiff();
    let train_loader = train_loader(train, train_rows, batch_size, seed, &device);
    let valid_loader = valid_loader(valid, valid_rows, batch_size, &device);
    let model = CdprModel {
        towers: initialise_seeded(build(&device)?, &device, seed),
    };
    let optimizer = SgdConfig::new()
        .with_momentum(Some(
            MomentumConfig::new()
                .with_momentum(optimisation.momentum)
                .with_dampening(0.0),
        ))
        .init();
    // The rows already are random draws: one epoch over them is `steps` steps.
    let one_epoch = TrainingPlan {
        epochs: 1,
        ..plan.clone()
    };
    let result = supervised_training::<CdprModel>(&one_epoch, train_loader, valid_loader)
        .launch(Learner::new(model, optimizer, optimisation.learning_rate));
    if let Some(error) = result.error {
        return Err(Error::Model(format!(
            "CDPR training for {what} failed: {error:?}"
        )));
    }
    Ok(result.model.towers)
}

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
    let source = |split, mazes, samples| -> Result<PairBatcher> {
        Ok(PairBatcher {
            mazes: Arc::new(level_mazes(&config.rooms, split, mazes)?),
            goals: Arc::new(GoalBank::new(domain, split, samples, side)),
            cell_pixels: config.rooms.cell_pixels,
        })
    };
    let train = source(MazeSplit::Train, config.training_mazes, config.goal_samples)?;
    // The validation loss's pairs: validation levels and goal samples, never the test split a
    // reported figure comes from.
    let valid = source(
        MazeSplit::Validation,
        config.validation_mazes,
        config.validation_goal_samples,
    )?;
    let optimisation = Optimisation {
        learning_rate: config.learning_rate,
        momentum: config.momentum,
        batch_size: config.batch_size,
        steps: config.steps,
        validation_pairs: config.validation_pairs,
    };
    fit_towers(
        |device| cdpr_towers(config, device),
        (train, valid),
        &optimisation,
        plan,
        seed,
        device,
        &format!("{domain} goals"),
    )
}
