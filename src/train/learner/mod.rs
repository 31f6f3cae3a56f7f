//! The one place that builds a burn-train `SupervisedTraining`: the TUI dashboard on a terminal,
//! compact text lines otherwise, checkpoints every epoch, and resumption.

mod epoch_chunks;
mod loss_output;
mod step_progress;
mod text_renderer;

pub use epoch_chunks::{EpochChunks, chunked};
pub use loss_output::LossOutput;
pub use step_progress::StepProgress;
pub use text_renderer::{TextRenderer, progress_every};

use burn::data::dataloader::batcher::Batcher;
use burn::data::dataloader::{DataLoader, DataLoaderBuilder};
use burn::data::dataset::InMemDataset;
use burn::prelude::Device;
use burn::train::metric::{Adaptor, LossInput, LossMetric};
use burn::train::renderer::MetricsRenderer;
use burn::train::{InferenceStep, LearnerModel, SupervisedTraining, TrainStep};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How a training shows its progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dashboard {
    /// burn's full-screen terminal dashboard.
    Tui,
    /// One line per epoch and split (CI logs, pipes, tests).
    Text,
    /// Nothing.
    Silent,
}

impl Dashboard {
    /// The TUI when stdout is a terminal and `no_tui` is not set, text otherwise.
    pub fn detect(no_tui: bool) -> Self {
        if !no_tui && std::io::stdout().is_terminal() {
            Dashboard::Tui
        } else {
            Dashboard::Text
        }
    }
}

/// Where a supervised training keeps its files, and how many epochs it runs.
#[derive(Debug, Clone)]
pub struct TrainingPlan {
    /// The Learner's directory: `checkpoint/{model,optim,scheduler}-<epoch>.bpk` and metric logs.
    pub dir: PathBuf,
    pub epochs: usize,
    pub dashboard: Dashboard,
    /// Checkpoint model and optimizer every epoch (needed for `resume`).
    pub checkpoints: bool,
    /// Continue from the last epoch checkpointed in `dir`, if there is one.
    pub resume: bool,
}

impl TrainingPlan {
    /// The epoch a training with this plan starts after: the last one checkpointed in `dir`
    /// when it resumes, 0 otherwise.
    pub fn starting_epoch(&self) -> usize {
        if self.checkpoints && self.resume {
            last_checkpoint_epoch(&self.dir).unwrap_or(0)
        } else {
            0
        }
    }
}

/// The last epoch with a complete Learner checkpoint in `dir`, if any.
pub fn last_checkpoint_epoch(dir: &Path) -> Option<usize> {
    let checkpoints = dir.join("checkpoint");
    let epochs = |prefix: &str| -> Vec<usize> {
        std::fs::read_dir(&checkpoints)
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                name.strip_prefix(prefix)?
                    .strip_suffix(".bpk")?
                    .parse()
                    .ok()
            })
            .collect()
    };
    let optim = epochs("optim-");
    epochs("model-")
        .into_iter()
        .filter(|e| optim.contains(e))
        .max()
}

/// A `SupervisedTraining` with loss metrics, per-epoch checkpoints and the chosen dashboard.
/// Callers add their own metrics, then `launch` it.
pub fn supervised_training<M: LearnerModel>(
    plan: &TrainingPlan,
    train: Arc<dyn DataLoader<<M as TrainStep>::Input>>,
    valid: Arc<dyn DataLoader<<M as InferenceStep>::Input>>,
) -> SupervisedTraining<M>
where
    <M as TrainStep>::Output: Adaptor<LossInput>,
    <M as InferenceStep>::Output: Adaptor<LossInput>,
{
    let mut training = SupervisedTraining::new(&plan.dir, train, valid)
        .metric_train_numeric(LossMetric::new())
        .metric_valid_numeric(LossMetric::new())
        .num_epochs(plan.epochs)
        .with_application_logger(None);
    if plan.checkpoints {
        training = training.with_default_checkpointers();
    }
    if plan.dashboard != Dashboard::Tui {
        let renderer: Box<dyn MetricsRenderer> =
            Box::new(TextRenderer::new(plan.dashboard == Dashboard::Text));
        training = training.renderer(renderer);
    }
    let epoch = plan.starting_epoch();
    if epoch > 0 {
        training = training.checkpoint(epoch);
    }
    training
}

/// Loaders over in-memory items: `train` shuffled with `seed` on `device` (the autodiff device
/// the Learner trains on), `valid` in order on its inner device.
pub fn loaders<I, O, B>(
    batcher: B,
    train: Vec<I>,
    valid: Vec<I>,
    batch_size: usize,
    seed: u64,
    device: &Device,
) -> (Arc<dyn DataLoader<O>>, Arc<dyn DataLoader<O>>)
where
    I: Clone + std::fmt::Debug + Send + Sync + 'static,
    O: Clone + std::fmt::Debug + Send + 'static,
    B: Batcher<I, O> + Clone + 'static,
{
    (
        train_loader(batcher.clone(), train, batch_size, seed, device),
        valid_loader(batcher, valid, batch_size, device),
    )
}

/// The training half of [`loaders`], for trainings whose two splits batch differently.
pub fn train_loader<I, O, B>(
    batcher: B,
    items: Vec<I>,
    batch_size: usize,
    seed: u64,
    device: &Device,
) -> Arc<dyn DataLoader<O>>
where
    I: Clone + std::fmt::Debug + Send + Sync + 'static,
    O: Clone + std::fmt::Debug + Send + 'static,
    B: Batcher<I, O> + 'static,
{
    DataLoaderBuilder::new(batcher)
        .batch_size(batch_size)
        .shuffle(seed)
        .set_device(device.clone())
        .build(InMemDataset::new(items))
}

/// One pass over pre-drawn `items` in order, on `device`, as Learner epochs of at most
/// `max_batches` batches each (see [`EpochChunks`]), starting after `plan`'s starting epoch;
/// returns the loader and its epoch count, for the plan.
pub fn one_pass_in_epochs<I, O, B>(
    batcher: B,
    items: Vec<I>,
    batch_size: usize,
    max_batches: usize,
    plan: &TrainingPlan,
    device: &Device,
) -> (Arc<dyn DataLoader<O>>, usize)
where
    I: Clone + std::fmt::Debug + Send + Sync + 'static,
    O: Clone + std::fmt::Debug + Send + 'static,
    B: Batcher<I, O> + Clone + 'static,
{
    let chunks: Vec<Arc<dyn DataLoader<O>>> = chunked(items, batch_size, max_batches)
        .into_iter()
        .map(|chunk| {
            DataLoaderBuilder::new(batcher.clone())
                .batch_size(batch_size)
                .set_device(device.clone())
                .build(InMemDataset::new(chunk))
        })
        .collect();
    let epochs = chunks.len();
    (
        Arc::new(EpochChunks::new(chunks, plan.starting_epoch())),
        epochs,
    )
}

/// The validation half of [`loaders`]: in order, on the inner device of `device`.
pub fn valid_loader<I, O, B>(
    batcher: B,
    items: Vec<I>,
    batch_size: usize,
    device: &Device,
) -> Arc<dyn DataLoader<O>>
where
    I: Clone + std::fmt::Debug + Send + Sync + 'static,
    O: Clone + std::fmt::Debug + Send + 'static,
    B: Batcher<I, O> + 'static,
{
    DataLoaderBuilder::new(batcher)
        .batch_size(batch_size)
        .set_device(device.clone().inner())
        .build(InMemDataset::new(items))
}
