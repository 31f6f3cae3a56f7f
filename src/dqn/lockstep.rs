//! DQN for S seeds in lockstep: one loop steps the S seeds' environments side by side, picks
//! their actions with one batched forward pass, and updates their S Q-networks with one batched
//! gradient step ([`EnsembleQNetwork`]: the MLP and centred MLP Q-networks). A small
//! Q-network's step is mostly per-call overhead, so S seeds cost little more than one.
//!
//! Each seed keeps what makes it the run [`DqnTrainer`] would make with its seed: its network's
//! initial weights, its environment's episode seeds, its replay buffer, its generator (which
//! draws its exploration and its batches in the same order), its evaluations and its early stop.
//! A seed that reaches `stop_at_return` freezes (its outcome is kept, its network no longer
//! counts) while the others go on.
//!
//! [`DqnTrainer`]: super::DqnTrainer

use super::trainer::{adam, build_network, td_targets, update};
use super::{BootstrapTarget, DqnConfig, DqnOutcome, EvalPoint, NetworkConfig, RewardSource};
use crate::rl::evaluation::evaluate_exploring;
use crate::rl::interaction::Interaction;
use crate::rl::observations::stack;
use crate::rl::policy::{Greedy, epsilon_greedy_action};
use crate::rl::replay::{NStepBatch, ReplayBuffer, TransitionBatch};
use crate::train::seeding::{RunRng, initialise_seeded, run_rng};
use crate::{Error, Result};
use burn::nn::loss::HuberLossConfig;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::prelude::*;
use perceptual_goals_envs::{Env, EnvSpec};
use perceptual_goals_models::{
    EnsembleQNetwork, ObservationBatch, QNetwork, clip_member_gradients,
};
use std::time::Instant;

/// One seed's part of a lockstep run.
struct SeedRun {
    seed: u64,
    buffer: ReplayBuffer,
    rng: RunRng,
    evaluations: Vec<EvalPoint>,
    best: Option<(EvalPoint, QNetwork)>,
    /// Set when the seed stops: its network and counters then.
    finished: Option<DqnOutcome>,
}

/// S DQN runs of one configuration, differing only in their seeds, trained as one computation.
pub struct LockstepDqn {
    config: DqnConfig,
    spec: EnvSpec,
    /// The autodiff device the ensemble trains on.
    device: Device,
    online: EnsembleQNetwork,
    target: EnsembleQNetwork,
    optimizer: ModuleOptimizer,
    seeds: Vec<SeedRun>,
    env_steps: usize,
    gradient_steps: usize,
}

/// Whether seeds of DQN runs with `network` can train in lockstep: those whose Q-network has
/// an ensemble.
pub fn trains_in_lockstep(network: &NetworkConfig) -> bool {
    matches!(
        network,
        NetworkConfig::Mlp { .. } | NetworkConfig::CentredMlp { .. }
    )
}

/// Member `s`'s rows of `batches[s]`'s observations, flattened as the MLP reads them:
/// `[members, batch, features]`.
pub(super) fn member_inputs(
    batches: &[TransitionBatch],
    observations: impl Fn(&TransitionBatch) -> &ObservationBatch,
) -> Tensor<3> {
    let rows = batches
        .iter()
        .map(|batch| match observations(batch).clone() {
            ObservationBatch::Vector(x) => x,
            ObservationBatch::Image(x) => x.flatten(1, 3),
        })
        .collect();
    Tensor::stack(rows, 0)
}

impl LockstepDqn {
    /// Fresh runs of `config` for each of `seeds` on `device`: each seed's network drawn as
    /// [`DqnTrainer::new`](super::DqnTrainer::new) draws it. The Nature CNN has no ensemble: a
    /// configuration error.
    pub fn new(config: DqnConfig, spec: EnvSpec, seeds: &[u64], device: &Device) -> Result<Self> {
        config.validate().map_err(Error::Config)?;
        if !trains_in_lockstep(&config.network) {
            return Err(Error::Config(format!(
                "seeds train in lockstep on the MLP and centred MLP Q-networks, not on {:?}",
                config.network
            )));
        }
        if seeds.is_empty() {
            return Err(Error::Config(
                "a lockstep run needs at least one seed".into(),
            ));
        }
        let device = device.clone().autodiff();
        let members = seeds
            .iter()
            .map(|&seed| {
                let network = build_network(&config.network, &spec, &device)?;
                Ok(initialise_seeded(network, &device, seed))
            })
            .collect::<Result<Vec<_>>>()?;
        let online = EnsembleQNetwork::stack(&members).map_err(Error::Config)?;
        let seeds = seeds
            .iter()
            .map(|&seed| {
                Ok(SeedRun {
                    seed,
                    buffer: ReplayBuffer::new(spec.observation, config.buffer_capacity)?,
                    rng: run_rng(seed),
                    evaluations: Vec::new(),
                    best: None,
                    finished: None,
                })
            })
            .collect::<Result<_>>()?;
        // Clipped member by member in `gradient_step`: burn's clipping of the ensemble's whole
        // tensors would let one seed's large gradient shrink every other seed's step.
        let optimizer = adam(&DqnConfig {
            max_grad_norm: None,
            ..config.clone()
        });
        Ok(Self {
            target: online.valid(),
            online,
            optimizer,
            seeds,
            config,
            spec,
            device,
            env_steps: 0,
            gradient_steps: 0,
        })
    }

    /// Trains every seed until `total_env_steps` or its target return. `envs[s]` and
    /// `rewards[s]` are seed `s`'s environment and reward; `make_eval_env` builds the
    /// environments greedy evaluation runs on. Returns each seed's outcome, in the seeds' order,
    /// as [`DqnTrainer::run`](super::DqnTrainer::run) would have returned it.
    pub fn run(
        mut self,
        envs: &mut [Box<dyn Env>],
        make_eval_env: &dyn Fn(usize) -> Box<dyn Env>,
        rewards: &mut [Box<dyn RewardSource + '_>],
        bootstrap: &dyn BootstrapTarget,
    ) -> Result<Vec<DqnOutcome>> {
        let members = self.seeds.len();
        if envs.len() != members || rewards.len() != members {
            return Err(Error::Config(format!(
                "a lockstep run of {members} seeds needs {members} environments and rewards, got {} and {}",
                envs.len(),
                rewards.len()
            )));
        }
        let started = Instant::now();
        let total = self.config.total_env_steps;
        let space = self.spec.observation;
        let actions = self.spec.num_actions();
        let mut plays: Vec<Interaction> = envs
            .iter_mut()
            .zip(&self.seeds)
            .map(|(env, run)| Interaction::start(env.as_mut(), run.seed, 0))
            .collect();
        let inner = self.device.clone().inner();
        let mut acting = self.online.valid().to_device(&inner);
        let mut last_losses: Vec<Option<f64>> = vec![None; members];
        while self.env_steps < total && self.seeds.iter().any(|run| run.finished.is_none()) {
            let epsilon = self.config.exploration.value(self.env_steps, total);
            let greedy = greedy_actions(&acting, &plays, space, &inner)?;
            self.env_steps += 1;
            for (s, run) in self.seeds.iter_mut().enumerate() {
                if run.finished.is_some() {
                    continue;
                }
                let action = epsilon_greedy_action(&mut run.rng, epsilon, actions, || greedy[s]);
                plays[s].step(action, &mut run.buffer)?;
            }

            let filled = self.seeds[0].buffer.len() >= self.config.learning_starts.max(1);
            if filled && self.env_steps.is_multiple_of(self.config.train_freq) {
                for _ in 0..self.config.gradient_steps {
                    let losses = self.gradient_step(rewards, bootstrap)?;
                    for (last, loss) in last_losses.iter_mut().zip(losses) {
                        *last = loss.or(*last);
                    }
                }
                acting = self.online.valid().to_device(&inner);
            }

            if self.env_steps.is_multiple_of(self.config.eval_every) || self.env_steps == total {
                let wall_seconds = started.elapsed().as_secs_f64();
                for s in 0..members {
                    if self.seeds[s].finished.is_none() {
                        self.evaluate_seed(
                            s,
                            &plays[s],
                            epsilon,
                            last_losses[s],
                            wall_seconds,
                            make_eval_env,
                        );
                    }
                }
            }
        }
        let last = self.online.valid();
        Ok(self
            .seeds
            .into_iter()
            .enumerate()
            .map(|(s, run)| {
                run.finished.unwrap_or_else(|| DqnOutcome {
                    best: run.best,
                    last: last.member(s),
                    evaluations: run.evaluations,
                    env_steps: self.env_steps,
                    gradient_steps: self.gradient_steps,
                    reached_target: false,
                })
            })
            .collect())
    }

    /// Evaluates seed `s`'s greedy policy, keeps its best network, and freezes the seed when it
    /// reached the target return.
    fn evaluate_seed(
        &mut self,
        s: usize,
        play: &Interaction,
        epsilon: f64,
        loss: Option<f64>,
        wall_seconds: f64,
        make_eval_env: &dyn Fn(usize) -> Box<dyn Env>,
    ) {
        let network = self.online.valid().member(s);
        let run = &mut self.seeds[s];
        let mut policy = Greedy::new(&network, self.spec.observation, &self.device);
        let stats = evaluate_exploring(
            &|| make_eval_env(s),
            &mut policy,
            self.config.eval_episodes,
            run.seed,
            self.config.eval_exploration,
        );
        let point = EvalPoint {
            env_steps: self.env_steps,
            gradient_steps: self.gradient_steps,
            episodes: play.episodes(),
            eval_return_mean: stats.mean(),
            eval_return_std: stats.std(),
            epsilon,
            loss,
            wall_seconds,
        };
        if run
            .best
            .as_ref()
            .is_none_or(|(best, _)| point.eval_return_mean > best.eval_return_mean)
        {
            run.best = Some((point.clone(), network.clone()));
        }
        run.evaluations.push(point.clone());
        if self
            .config
            .stop_at_return
            .is_some_and(|goal| point.eval_return_mean >= goal)
        {
            run.finished = Some(DqnOutcome {
                best: run.best.clone(),
                last: network,
                evaluations: run.evaluations.clone(),
                env_steps: self.env_steps,
                gradient_steps: self.gradient_steps,
                reached_target: true,
            });
        }
    }

    /// One Adam step of every running seed's network on a batch from its own buffer, as
    /// [`DqnTrainer::gradient_step`](super::DqnTrainer::gradient_step) takes it; returns each
    /// seed's loss (`None` for a stopped seed, whose network no longer counts).
    fn gradient_step(
        &mut self,
        rewards: &mut [Box<dyn RewardSource + '_>],
        bootstrap: &dyn BootstrapTarget,
    ) -> Result<Vec<Option<f64>>> {
        let inner = self.device.clone().inner();
        let mut batches = Vec::with_capacity(self.seeds.len());
        let mut discounts = Vec::with_capacity(self.seeds.len());
        for (run, reward) in self.seeds.iter_mut().zip(rewards.iter_mut()) {
            run.buffer
                .label_pending(&inner, |batch| reward.rewards(batch))?;
            let NStepBatch {
                transitions,
                discounts: gammas,
            } = run.buffer.sample_n_step(
                self.config.batch_size,
                self.config.n_step,
                self.config.gamma,
                &mut run.rng,
                &inner,
            );
            batches.push(transitions);
            discounts.push(gammas);
        }
        let next_values =
            bootstrap.ensemble_next_state_values(&batches, &self.online.valid(), &self.target);
        let targets: Vec<Tensor<1>> = batches
            .iter()
            .zip(next_values)
            .zip(discounts)
            .map(|((batch, next), gammas)| {
                td_targets(
                    batch.rewards.clone(),
                    batch.terminated.clone(),
                    next,
                    gammas,
                )
            })
            .collect();
        let targets: Tensor<2> = Tensor::stack(targets, 0);
        let taken: Vec<Tensor<2, Int>> = batches
            .iter()
            .map(|b| b.actions.clone().unsqueeze_dim(1))
            .collect();
        let taken: Tensor<3, Int> = Tensor::stack(taken, 0);
        let q_sa: Tensor<2> = self
            .online
            .forward(member_inputs(&batches, |b| &b.observations).autodiff())
            .gather(2, taken.autodiff())
            .squeeze_dim(2);
        // Each member's mean Huber loss, as a separate run computes it; a stopped seed's is
        // left out of the sum, so its network gets no gradient.
        let member_losses: Tensor<1> = HuberLossConfig::new(self.config.huber_delta as f32)
            .init()
            .forward_no_reduction(q_sa, targets.autodiff())
            .mean_dim(1)
            .squeeze_dim(1);
        let running: Vec<f32> = self
            .seeds
            .iter()
            .map(|run| if run.finished.is_none() { 1.0 } else { 0.0 })
            .collect();
        let mask = Tensor::<1>::from_floats(running.as_slice(), &self.device);
        let values = member_losses
            .clone()
            .inner()
            .try_to_vec_as::<f32>()
            .map_err(|e| Error::Model(format!("the lockstep losses could not be read: {e}")))?;
        let mut losses = Vec::with_capacity(values.len());
        for (s, (&loss, &counts)) in values.iter().zip(&running).enumerate() {
            let loss = f64::from(loss);
            if counts > 0.0 && !loss.is_finite() {
                return Err(Error::Diverged(format!(
                    "DQN loss of seed {} is {loss} at env step {} (gradient step {}); lower the learning rate",
                    self.seeds[s].seed, self.env_steps, self.gradient_steps
                )));
            }
            losses.push((counts > 0.0).then_some(loss));
        }
        let total = (member_losses * mask).sum();
        let mut grads = GradientsParams::from_grads(total.backward(), &self.online);
        if let Some(norm) = self.config.max_grad_norm {
            clip_member_gradients(&self.online, &mut grads, norm as f32, self.seeds.len());
        }
        self.gradient_steps += 1;
        (self.online, self.target) = update(
            &mut self.optimizer,
            &self.config,
            (self.online.clone(), self.target.clone()),
            grads,
            self.gradient_steps,
        );
        Ok(losses)
    }
}

/// Every seed's greedy action in its current state, from one forward pass of `acting`.
fn greedy_actions(
    acting: &EnsembleQNetwork,
    plays: &[Interaction],
    space: perceptual_goals_envs::ObservationSpace,
    device: &Device,
) -> Result<Vec<usize>> {
    let states =
        stack(plays.iter().map(Interaction::observation), space, device).ok_or_else(|| {
            Error::Config("an observation does not fit the environment's space".into())
        })?;
    let rows = match states {
        ObservationBatch::Vector(x) => x,
        ObservationBatch::Image(x) => x.flatten(1, 3),
    };
    let q = acting.forward(rows.unsqueeze_dim(1));
    Ok(q.argmax(2)
        .into_data()
        .iter::<i64>()
        .map(|a| a as usize)
        .collect())
}
