//! The DQN interaction loop: act epsilon-greedily, store, sample, regress on TD targets.

use super::{BootstrapTarget, DqnConfig, NetworkConfig, RewardSource};
use crate::rl::evaluation::{CurvePoint, EvalStats, evaluate_exploring};
use crate::rl::interaction::Interaction;
use crate::rl::policy::{Greedy, Policy, epsilon_greedy_action};
use crate::rl::replay::{NStepBatch, ReplayBuffer, Transition};
use crate::train::HostAdam;
use crate::train::learner::StepProgress;
use crate::train::seeding::{RunRng, initialise_seeded, run_rng};
use crate::{Error, Result};
use burn::grad_clipping::GradientClipping;
use burn::nn::loss::{HuberLossConfig, Reduction};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use perceptual_goals_envs::{Env, EnvSpec, ObservationSpace};
use perceptual_goals_models::{
    CentredMlpQNetworkConfig, MlpQNetworkConfig, NatureCnnConfig, QNetwork,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One row of the learning curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalPoint {
    /// Training interaction so far (evaluation episodes excluded).
    pub env_steps: usize,
    pub gradient_steps: usize,
    pub episodes: usize,
    pub eval_return_mean: f64,
    pub eval_return_std: f64,
    pub epsilon: f64,
    /// Loss of the last gradient step before this point, if any.
    pub loss: Option<f64>,
    /// Wall time since the run started (resumed runs add to it).
    pub wall_seconds: f64,
}

impl EvalPoint {
    /// The learning-curve point of this evaluation.
    pub fn curve_point(&self) -> CurvePoint {
        CurvePoint {
            env_steps: self.env_steps,
            eval_return_mean: self.eval_return_mean,
            eval_return_std: self.eval_return_std,
        }
    }
}

/// Observes a run from the outside: progress and checkpoints. Both methods default to doing
/// nothing.
pub trait DqnMonitor {
    fn on_env_step(&mut self, _env_steps: usize) {}
    /// Called after each evaluation with the trainer in a consistent state (e.g. to checkpoint).
    fn on_eval(&mut self, _point: &EvalPoint, _trainer: &DqnTrainer) -> Result<()> {
        Ok(())
    }
}

impl DqnMonitor for () {}

/// Steps on a bar or in text lines, and a line per evaluation.
impl DqnMonitor for StepProgress {
    fn on_env_step(&mut self, env_steps: usize) {
        if env_steps.is_multiple_of(100) {
            self.set(env_steps as u64);
        }
    }

    fn on_eval(&mut self, point: &EvalPoint, _trainer: &DqnTrainer) -> Result<()> {
        if let Some(loss) = point.loss {
            self.set_loss(loss);
        }
        self.report(format!(
            "env_steps {:>7}  eval {:8.2} ± {:6.2}  epsilon {:.3}  loss {}",
            point.env_steps,
            point.eval_return_mean,
            point.eval_return_std,
            point.epsilon,
            point.loss.map_or("-".into(), |l| format!("{l:.4}")),
        ));
        Ok(())
    }
}

/// What a finished (or stopped) run produced.
#[derive(Debug, Clone)]
pub struct DqnOutcome {
    /// The greedy policy of the best evaluation, and that evaluation.
    pub best: Option<(EvalPoint, QNetwork)>,
    /// The online network at the end, for inference.
    pub last: QNetwork,
    pub evaluations: Vec<EvalPoint>,
    pub env_steps: usize,
    pub gradient_steps: usize,
    /// The run ended early because an evaluation reached `stop_at_return`.
    pub reached_target: bool,
}

impl DqnOutcome {
    /// The run's learning curve: one point per evaluation.
    pub fn curve(&self) -> Vec<CurvePoint> {
        self.evaluations
            .iter()
            .map(EvalPoint::curve_point)
            .collect()
    }
}

/// `y = r + discount * (1 - terminated) * V(s')`: a time-limit truncation still bootstraps, a
/// terminal state does not (eq. 23 with the terminal case made explicit). `discount` is gamma
/// for one-step transitions and `gamma^m` for n-step ones (see [`NStepBatch`]).
pub fn td_targets(
    rewards: Tensor<1>,
    terminated: Tensor<1>,
    next_values: Tensor<1>,
    discounts: Tensor<1>,
) -> Tensor<1> {
    rewards + (terminated.neg() + 1.0) * next_values * discounts
}

/// A DQN run's whole state; [`super::DqnCheckpoint`] saves and restores it.
pub struct DqnTrainer {
    pub(super) config: DqnConfig,
    pub(super) spec: EnvSpec,
    pub(super) seed: u64,
    /// The autodiff device the online network trains on.
    pub(super) device: Device,
    pub(super) online: QNetwork,
    pub(super) target: QNetwork,
    pub(super) optimizer: ModuleOptimizer,
    pub(super) buffer: ReplayBuffer,
    pub(super) rng: RunRng,
    pub(super) env_steps: usize,
    pub(super) gradient_steps: usize,
    pub(super) episodes: usize,
    /// The actions of the unfinished training episode, kept so that a checkpoint can bring the
    /// environment back to where the run left it.
    pub(super) episode_actions: Vec<usize>,
    pub(super) evaluations: Vec<EvalPoint>,
    pub(super) best: Option<(EvalPoint, QNetwork)>,
    pub(super) wall_seconds_before: f64,
}

/// Builds the Q-network the config names for an environment's observations.
pub fn build_network(network: &NetworkConfig, spec: &EnvSpec, device: &Device) -> Result<QNetwork> {
    let actions = spec.num_actions();
    match (network, spec.observation) {
        (NetworkConfig::Mlp { hidden }, space) => Ok(QNetwork::Mlp(
            MlpQNetworkConfig::new(space.len(), actions)
                .with_hidden(hidden.clone())
                .init(device),
        )),
        (NetworkConfig::CentredMlp { hidden }, space) => Ok(QNetwork::CentredMlp(
            CentredMlpQNetworkConfig::new(actions, space.len())
                .with_hidden(hidden.clone())
                .init(device),
        )),
        (
            NetworkConfig::NatureCnn | NetworkConfig::SmallImageCnn,
            ObservationSpace::Image {
                height,
                width,
                channels,
            },
        ) => {
            let mut cnn = NatureCnnConfig::new(actions)
                .with_channels(channels)
                .with_height(height)
                .with_width(width);
            if *network == NetworkConfig::SmallImageCnn {
                cnn = cnn.with_first_kernel(6).with_first_stride(3);
            }
            let min = cnn.min_side();
            if height < min || width < min {
                return Err(Error::Config(format!(
                    "the {network:?} network needs images of at least {min}x{min}, {} has {height}x{width}",
                    spec.name
                )));
            }
            Ok(QNetwork::Cnn(cnn.init(device)))
        }
        (network, space) => Err(Error::Config(format!(
            "network {network:?} does not fit the observations of {} ({space:?})",
            spec.name
        ))),
    }
}

impl DqnTrainer {
    /// A fresh run on `device` (autodiff is added here).
    pub fn new(config: DqnConfig, spec: EnvSpec, seed: u64, device: &Device) -> Result<Self> {
        config.validate().map_err(Error::Config)?;
        let device = device.clone().autodiff();
        let online = initialise_seeded(
            build_network(&config.network, &spec, &device)?,
            &device,
            seed,
        );
        let target = online.valid();
        let optimizer = adam(&config);
        let buffer = ReplayBuffer::new(spec.observation, config.buffer_capacity)?;
        Ok(Self {
            rng: run_rng(seed),
            config,
            spec,
            seed,
            device,
            online,
            target,
            optimizer,
            buffer,
            env_steps: 0,
            gradient_steps: 0,
            episodes: 0,
            episode_actions: Vec::new(),
            evaluations: Vec::new(),
            best: None,
            wall_seconds_before: 0.0,
        })
    }

    pub fn config(&self) -> &DqnConfig {
        &self.config
    }

    pub fn env_steps(&self) -> usize {
        self.env_steps
    }

    pub fn evaluations(&self) -> &[EvalPoint] {
        &self.evaluations
    }

    /// The greedy policy of the online network, for inference.
    pub fn online(&self) -> QNetwork {
        self.online.valid()
    }

    /// Trains on `env` until `total_env_steps` (or the target return, or an interruption).
    /// `make_eval_env` builds the environments greedy evaluation runs on; their reward is the
    /// task's own, whatever `rewards` the learner trains on.
    pub fn run(
        &mut self,
        env: &mut dyn Env,
        make_eval_env: &dyn Fn() -> Box<dyn Env>,
        rewards: &mut dyn RewardSource,
        bootstrap: &dyn BootstrapTarget,
        monitor: &mut dyn DqnMonitor,
    ) -> Result<DqnOutcome> {
        let started = Instant::now();
        let total = self.config.total_env_steps;
        let mut acting = Greedy::new(&self.online, self.spec.observation, &self.device);
        let mut play = Interaction::resume(env, self.seed, self.episodes, &self.episode_actions)?;
        let mut last_loss = None;
        let mut reached_target = false;
        while self.env_steps < total {
            let epsilon = self.config.exploration.value(self.env_steps, total);
            let action =
                epsilon_greedy_action(&mut self.rng, epsilon, self.spec.num_actions(), || {
                    acting.act(&[play.observation()])[0]
                });
            self.env_steps += 1;
            play.step(action, &mut self.buffer)?;
            self.episodes = play.episodes();
            monitor.on_env_step(self.env_steps);

            // Counted on the buffer, not on env_steps, so a resumed run refills it first.
            if self.buffer.len() >= self.config.learning_starts.max(1)
                && self.env_steps.is_multiple_of(self.config.train_freq)
            {
                for _ in 0..self.config.gradient_steps {
                    last_loss = Some(self.gradient_step(rewards, bootstrap)?);
                }
                acting = Greedy::new(&self.online, self.spec.observation, &self.device);
            }

            if self.env_steps.is_multiple_of(self.config.eval_every) || self.env_steps == total {
                let stats = self.evaluate(make_eval_env);
                let point = EvalPoint {
                    env_steps: self.env_steps,
                    gradient_steps: self.gradient_steps,
                    episodes: self.episodes,
                    eval_return_mean: stats.mean(),
                    eval_return_std: stats.std(),
                    epsilon,
                    loss: last_loss,
                    wall_seconds: self.wall_seconds_before + started.elapsed().as_secs_f64(),
                };
                let improved = self
                    .best
                    .as_ref()
                    .is_none_or(|(best, _)| point.eval_return_mean > best.eval_return_mean);
                if improved {
                    self.best = Some((point.clone(), self.online.valid()));
                }
                self.evaluations.push(point.clone());
                self.episode_actions = play.episode_actions().to_vec();
                monitor.on_eval(&point, self)?;
                if self
                    .config
                    .stop_at_return
                    .is_some_and(|goal| point.eval_return_mean >= goal)
                {
                    reached_target = true;
                    break;
                }
            }
        }
        self.wall_seconds_before += started.elapsed().as_secs_f64();
        self.episode_actions = play.episode_actions().to_vec();
        Ok(DqnOutcome {
            best: self.best.clone(),
            last: self.online.valid(),
            evaluations: self.evaluations.clone(),
            env_steps: self.env_steps,
            gradient_steps: self.gradient_steps,
            reached_target,
        })
    }

    /// Returns of the current online network's greedy policy (with the configuration's share
    /// of random actions) on fresh evaluation episodes.
    pub fn evaluate(&self, make_eval_env: &dyn Fn() -> Box<dyn Env>) -> EvalStats {
        let mut policy = Greedy::new(&self.online, self.spec.observation, &self.device);
        evaluate_exploring(
            make_eval_env,
            &mut policy,
            self.config.eval_episodes,
            self.seed,
            self.config.eval_exploration,
        )
    }

    /// Stores a transition in the replay buffer (the loop does this at every step).
    pub fn remember(&mut self, transition: Transition<'_>) -> Result<()> {
        self.buffer.push(transition)
    }

    /// One Adam step on the Huber loss between `Q(s, a)` and the n-step TD target, on a batch
    /// sampled from the replay buffer (which must not be empty); returns the loss. Transitions
    /// stored since the last step get their rewards from `rewards` first.
    pub fn gradient_step(
        &mut self,
        rewards: &mut dyn RewardSource,
        bootstrap: &dyn BootstrapTarget,
    ) -> Result<f64> {
        let inner = self.device.clone().inner();
        self.buffer
            .label_pending(&inner, |batch| rewards.rewards(batch))?;
        let NStepBatch {
            transitions: batch,
            discounts,
        } = self.buffer.sample_n_step(
            self.config.batch_size,
            self.config.n_step,
            self.config.gamma,
            &mut self.rng,
            &inner,
        );
        let online_inference = self.online.valid();
        let next_values = bootstrap.next_state_values(&batch, &online_inference, &self.target);
        let y = td_targets(
            batch.rewards.clone(),
            batch.terminated.clone(),
            next_values,
            discounts,
        );

        let actions = batch.actions.autodiff().unsqueeze_dim(1);
        let q_sa: Tensor<1> = self
            .online
            .forward(batch.observations.autodiff())
            .gather(1, actions)
            .squeeze_dim(1);
        let loss = HuberLossConfig::new(self.config.huber_delta as f32)
            .init()
            .forward(q_sa, y.autodiff(), Reduction::Mean);
        let loss_value = f64::from(loss.clone().into_scalar::<f32>());
        if !loss_value.is_finite() {
            return Err(Error::Diverged(format!(
                "DQN loss is {loss_value} at env step {} (gradient step {}); lower the learning rate",
                self.env_steps, self.gradient_steps
            )));
        }
        let grads = GradientsParams::from_grads(loss.backward(), &self.online);
        self.gradient_steps += 1;
        (self.online, self.target) = update(
            &mut self.optimizer,
            &self.config,
            (self.online.clone(), self.target.clone()),
            grads,
            self.gradient_steps,
        );
        Ok(loss_value)
    }
}

/// The online network after one optimizer step on `grads`, and the target network following
/// it at gradient step number `gradient_steps`: what both trainers do after a backward pass.
pub(super) fn update<M: Module>(
    optimizer: &mut ModuleOptimizer,
    config: &DqnConfig,
    (online, target): (M, M),
    grads: GradientsParams,
    gradient_steps: usize,
) -> (M, M) {
    let online = optimizer.step(config.learning_rate, online, grads);
    let target = config.target_update.follow(target, &online, gradient_steps);
    (online, target)
}

/// burn's Adam (its default betas and epsilon) with the configured gradient clipping, each
/// parameter updated in one pass over host memory on Flex ([`HostAdam`]): the Nature CNN's
/// 1.7 M parameters took about 7 ms a step in burn's dozen tensor passes.
pub(super) fn adam(config: &DqnConfig) -> ModuleOptimizer {
    let optimizer = ModuleOptimizer::from(HostAdam::burn_defaults());
    match config.max_grad_norm {
        Some(norm) => optimizer.with_grad_clipping(GradientClipping::Norm(norm as f32)),
        None => optimizer,
    }
}
