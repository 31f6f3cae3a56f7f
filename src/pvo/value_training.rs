//! PVO step 1 (Algorithm 2) through burn's Learner: sample a demonstration, then a time step
//! `t` in it, and regress `V(s_t)` on `gamma^(T-t-1)` (eq. 32).

use super::PvoConfig;
use super::shift_augmentation::{MAZE_MARGIN, shift_content};
use super::symmetry_augmentation::{SYMMETRIES, apply_symmetry};
use super::targets::value_targets;
use crate::data::Demonstrations;
use crate::rl::observations::stack;
use crate::stats::rank_correlation::spearman;
use crate::stats::statistics::{mean, std};
use crate::train::adam::tensorflow_adam;
use crate::train::learner::{TrainingPlan, one_pass_in_epochs, supervised_training, valid_loader};
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use burn::train::Learner;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{ObservationBatch, ValueMlpConfig, ValueNetwork, ValueNetworkConfig};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::borrow::Cow;
use std::sync::Arc;

/// One sampled observation: which episode and step, its target value, where the shift
/// augmentation moves it and which symmetry shows it (each when on).
#[derive(Debug, Clone)]
struct ValueSample {
    episode: usize,
    step: usize,
    target: f32,
    shift_seed: Option<u64>,
    symmetry: Option<u8>,
}

/// A batch of observations (vectors or images) and their targets `[batch]`.
#[derive(Debug, Clone)]
pub struct ValueBatch {
    pub observations: ObservationBatch,
    pub targets: Tensor<1>,
}

/// Looks the sampled observations up in the demonstrations, so samples stay small.
#[derive(Clone)]
struct ValueBatcher {
    episodes: Arc<Vec<Vec<Observation>>>,
    space: ObservationSpace,
}

impl ValueBatcher {
    /// The sampled observation, copied only when an augmentation changes it.
    fn observation(&self, sample: &ValueSample) -> Cow<'_, Observation> {
        let observation = &self.episodes[sample.episode][sample.step];
        let Observation::Image(frame) = observation else {
            return Cow::Borrowed(observation);
        };
        let mut frame = Cow::Borrowed(frame);
        if let Some(seed) = sample.shift_seed {
            frame = Cow::Owned(shift_content(&frame, MAZE_MARGIN, seed));
        }
        if let Some(symmetry) = sample.symmetry {
            frame = Cow::Owned(apply_symmetry(&frame, symmetry));
        }
        match frame {
            Cow::Borrowed(_) => Cow::Borrowed(observation),
            Cow::Owned(frame) => Cow::Owned(Observation::Image(frame)),
        }
    }
}

impl Batcher<ValueSample, ValueBatch> for ValueBatcher {
    fn batch(&self, items: Vec<ValueSample>, device: &Device) -> ValueBatch {
        let observations: Vec<_> = items.iter().map(|i| self.observation(i)).collect();
        let Some(observations) = stack(observations.iter().map(|o| &**o), self.space, device)
        else {
            unreachable!("the demonstrations were checked to share one observation space");
        };
        let targets: Vec<f32> = items.iter().map(|i| i.target).collect();
        let n = targets.len();
        ValueBatch {
            observations,
            targets: Tensor::from_data(TensorData::new(targets, [n]), device),
        }
    }
}

/// The value network as a Learner model.
#[derive(Module, Debug)]
struct ValueModel {
    network: ValueNetwork,
}

impl ValueModel {
    /// Mean squared error in units of the targets' spread, so its scale is the same for any
    /// gamma and episode length.
    fn loss(&self, batch: ValueBatch) -> Tensor<1> {
        (self.network.forward_observations(batch.observations) - batch.targets)
            .div_scalar(self.network.config().value_scale)
            .powf_scalar(2.0)
            .mean()
    }
}

crate::loss_only_steps!(ValueModel, ValueBatch, loss);

/// `count` samples as Algorithm 2 draws them: a demonstration uniformly, then a step in it,
/// with the augmentations `config` turns on.
fn sample(
    targets: &[Vec<f32>],
    episodes: &[usize],
    count: usize,
    config: &PvoConfig,
    rng: &mut StdRng,
) -> Vec<ValueSample> {
    (0..count)
        .map(|_| {
            let episode = episodes[rng.random_range(0..episodes.len())];
            let step = rng.random_range(0..targets[episode].len());
            ValueSample {
                episode,
                step,
                target: targets[episode][step],
                shift_seed: config.shift_augmentation.then(|| rng.random()),
                symmetry: config
                    .symmetry_augmentation
                    .then(|| rng.random_range(0..SYMMETRIES)),
            }
        })
        .collect()
}

/// The mean and standard deviation of the samples' targets (a spread of 1 if they are all equal).
fn mean_and_spread(samples: &[ValueSample]) -> (f32, f32) {
    let targets: Vec<f64> = samples.iter().map(|s| f64::from(s.target)).collect();
    let spread = std(&targets);
    let spread = if spread > 0.0 { spread } else { 1.0 };
    (mean(&targets) as f32, spread as f32)
}

/// Every step of `episodes`, in order (the validation set).
fn every_step(targets: &[Vec<f32>], episodes: &[usize]) -> Vec<ValueSample> {
    episodes
        .iter()
        .flat_map(|&episode| {
            targets[episode]
                .iter()
                .enumerate()
                .map(move |(step, &target)| ValueSample {
                    episode,
                    step,
                    target,
                    shift_seed: None,
                    symmetry: None,
                })
        })
        .collect()
}

/// Initial planners drawn; training starts from the one whose values best follow the targets.
const PLANNER_CANDIDATES: u64 = 8;
/// Samples the candidates are scored on.
const PROBE_SAMPLES: usize = 256;
/// Trainings tried, from the best-scored draws down, before a planner's values are taken as
/// they are.
const PLANNER_ATTEMPTS: usize = 3;
/// A trained planner whose values rank the probe samples below this has not learned them.
const PLANNER_LEARNED_SPEARMAN: f64 = 0.8;

/// How the values of `network` on `probe` rank like its targets (-1 where undefined).
fn probe_spearman(network: &ValueNetwork, probe: &ValueBatch) -> f64 {
    let targets: Vec<f64> = probe.targets.clone().into_data().iter::<f64>().collect();
    let values: Vec<f64> = network
        .valid()
        .forward_observations(probe.observations.clone().inner())
        .into_data()
        .iter::<f64>()
        .collect();
    spearman(&values, &targets).unwrap_or(-1.0)
}

/// [`PLANNER_CANDIDATES`] planners drawn from seeds derived from `seed`, those whose values
/// on `probe` rank most like its targets first. A drawn planner that reads the agent or the
/// goal off a colour covering much of the picture (the floor, the obstacles) starts in a flat
/// value, which in probes training did not always leave; one that reads them off the two
/// single pixels starts near Manhattan-distance values. Scoring a draw costs one forward pass.
fn ranked_initial_planners(
    config: &ValueNetworkConfig,
    probe: &ValueBatch,
    seed: u64,
    device: &Device,
) -> Result<Vec<ValueNetwork>> {
    let mut scored = Vec::new();
    for candidate in 0..PLANNER_CANDIDATES {
        let drawn = config.try_init(device).map_err(Error::Config)?;
        let candidate_seed = seed
            .wrapping_mul(PLANNER_CANDIDATES)
            .wrapping_add(candidate);
        let drawn = initialise_seeded(drawn, device, candidate_seed);
        scored.push((probe_spearman(&drawn, probe), drawn));
    }
    // Stable: equal scores keep the order they were drawn in.
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    Ok(scored.into_iter().map(|(_, network)| network).collect())
}

/// The value network for observations of `space`, before its targets' offset and scale: the
/// MLP for vectors, on which the picture augmentations and the planner mean nothing.
fn network_config(space: ObservationSpace, config: &PvoConfig) -> Result<ValueNetworkConfig> {
    match space {
        ObservationSpace::Vector { dim } => {
            let picture_only = [
                ("shift_augmentation", config.shift_augmentation),
                ("symmetry_augmentation", config.symmetry_augmentation),
                ("planner", config.planner.is_some()),
            ];
            if let Some((name, _)) = picture_only.iter().find(|(_, on)| *on) {
                return Err(Error::Config(format!(
                    "PVO's {name} is for pictures; the demonstrations are vectors of {dim} values"
                )));
            }
            Ok(ValueNetworkConfig::for_vectors(
                ValueMlpConfig::new(dim).with_hidden(config.mlp_hidden.clone()),
            ))
        }
        ObservationSpace::Image {
            height,
            width,
            channels,
        } => Ok(ValueNetworkConfig::new(channels, height, width)
            .with_filters(config.filters)
            .with_kernels(config.kernels)
            .with_planner(
                config
                    .planner
                    .clone()
                    .map(|planner| planner.with_discount(config.gamma as f32)),
            )),
    }
}

/// Trains a value network on observation-only demonstrations (each episode's last observation
/// taken as its goal) for `config.steps` gradient steps; returns it for inference. Images train
/// A.3's network (or the planner), vectors an MLP of `config.mlp_hidden` widths; the picture
/// augmentations and the planner are errors on vectors.
///
/// The steps are one pass over samples drawn up front, cut into epochs of at most
/// `config.steps_per_epoch`: with checkpoints in `plan`, a resumed training continues after its last
/// finished epoch and ends with the network the uninterrupted one would have.
pub fn train_value_network(
    demos: &Demonstrations,
    config: &PvoConfig,
    plan: &TrainingPlan,
    seed: u64,
    device: &Device,
) -> Result<ValueNetwork> {
    let trained = train_value_network_until(demos, config, plan, None, seed, device)?;
    Ok(trained.expect("a training without a stop runs to its end"))
}

/// [`train_value_network`], stopping after epoch `stop_after` when it comes before the last:
/// then `None`, with that epoch checkpointed if `plan` checkpoints, for a later process to
/// resume (a slice of a training longer than one stretch of work).
pub fn train_value_network_until(
    demos: &Demonstrations,
    config: &PvoConfig,
    plan: &TrainingPlan,
    stop_after: Option<usize>,
    seed: u64,
    device: &Device,
) -> Result<Option<ValueNetwork>> {
    config.validate()?;
    let network_config = network_config(demos.space, config)?;
    let targets = demos
        .episodes
        .iter()
        .map(|e| value_targets(e.observations.len(), config.gamma))
        .collect::<Result<Vec<_>>>()?;
    // Whole episodes go to validation, so it measures values on demonstrations never trained on.
    let trained = demos.split_episodes(config.validation_share).0.len();
    let train_episodes: Vec<usize> = (0..trained).collect();
    let valid_episodes: Vec<usize> = (trained..demos.episodes.len()).collect();
    let mut rng = StdRng::seed_from_u64(seed);
    let train = sample(
        &targets,
        &train_episodes,
        config.steps * config.batch_size,
        config,
        &mut rng,
    );
    let valid = if valid_episodes.is_empty() {
        every_step(&targets, &train_episodes)
    } else {
        every_step(&targets, &valid_episodes)
    };
    let (offset, scale) = mean_and_spread(&train);
    let batcher = ValueBatcher {
        episodes: Arc::new(
            demos
                .episodes
                .iter()
                .map(|e| e.observations.clone())
                .collect(),
        ),
        space: demos.space,
    };
    let device = device.clone().autodiff();
    let network_config = network_config
        .with_value_offset(offset)
        .with_value_scale(scale);
    // The samples already are Algorithm 2's random draws: one pass over them in order is
    // `steps` steps.
    let fit = |network: ValueNetwork, plan: &TrainingPlan| -> Result<Option<ValueNetwork>> {
        let valid_loader = valid_loader(batcher.clone(), valid.clone(), config.batch_size, &device);
        let (train_loader, epochs) = one_pass_in_epochs(
            batcher.clone(),
            train.clone(),
            config.batch_size,
            config.steps_per_epoch,
            plan,
            &device,
        );
        let last = stop_after.map_or(epochs, |stop| stop.min(epochs));
        let in_epochs = TrainingPlan {
            epochs: last,
            ..plan.clone()
        };
        let result = supervised_training::<ValueModel>(&in_epochs, train_loader, valid_loader)
            .launch(Learner::new(
                ValueModel { network },
                tensorflow_adam().init(),
                config.learning_rate,
            ));
        match result.error {
            Some(error) => Err(Error::Model(format!(
                "PVO value training failed: {error:?}"
            ))),
            None => Ok((last == epochs).then_some(result.model.network)),
        }
    };
    if config.planner.is_none() {
        let network = network_config.try_init(&device).map_err(Error::Config)?;
        return fit(initialise_seeded(network, &device, seed), plan);
    }
    // A planner can end reading the goal off the agent's own pixel, a flat value it does not
    // leave (one seed in five of the quick run's obstacle mazes): it then trains again from the
    // next-best draw, in its own directory, so that a resumed training finds its checkpoints.
    let probe = batcher.batch(train.iter().take(PROBE_SAMPLES).cloned().collect(), &device);
    let mut best: Option<(f64, ValueNetwork)> = None;
    let draws = ranked_initial_planners(&network_config, &probe, seed, &device)?;
    for (attempt, drawn) in draws.into_iter().take(PLANNER_ATTEMPTS).enumerate() {
        let attempt_plan = match attempt {
            0 => plan.clone(),
            _ => TrainingPlan {
                dir: plan.dir.join(format!("restart-{attempt}")),
                ..plan.clone()
            },
        };
        let Some(network) = fit(drawn, &attempt_plan)? else {
            return Ok(None);
        };
        let rho = probe_spearman(&network, &probe);
        if rho >= PLANNER_LEARNED_SPEARMAN {
            return Ok(Some(network));
        }
        println!(
            "PVO planner: values rank the training samples at Spearman {rho:.3} after training \
             (below {PLANNER_LEARNED_SPEARMAN}); training again from the next-best draw"
        );
        if best.as_ref().is_none_or(|(top, _)| rho > *top) {
            best = Some((rho, network));
        }
    }
    Ok(Some(best.expect("at least one attempt").1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::Frame;

    #[test]
    fn the_batcher_shows_augmented_pictures_only_when_asked() {
        // One dark pixel in an 8x8 picture of the margin colour, so shifting has room.
        let mut pixels = MAZE_MARGIN.repeat(8 * 8);
        pixels[..3].copy_from_slice(&[0, 0, 0]);
        let picture = Observation::Image(Frame::new(8, 8, 3, pixels).unwrap());
        let batcher = ValueBatcher {
            episodes: Arc::new(vec![vec![picture.clone(), picture.clone()]]),
            space: picture.space(),
        };
        let sample = |shift_seed, symmetry| ValueSample {
            episode: 0,
            step: 1,
            target: 1.0,
            shift_seed,
            symmetry,
        };
        assert_eq!(*batcher.observation(&sample(None, None)), picture);
        let moved = (0..20)
            .filter(|&seed| *batcher.observation(&sample(Some(seed), None)) != picture)
            .count();
        assert!(moved >= 15, "{moved} of 20 shifted pictures moved");
        // Flipping the rows moves the dark pixel from the first row to the last.
        let Observation::Image(flipped) = &*batcher.observation(&sample(None, Some(2))) else {
            unreachable!()
        };
        assert_eq!(&flipped.pixels[..3], &MAZE_MARGIN);
        assert_eq!(&flipped.pixels[7 * 8 * 3..][..3], &[0, 0, 0]);
    }
}
