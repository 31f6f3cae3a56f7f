//! BCO(alpha), behavioural cloning from observation (Torabi et al. 2018), the baseline of
//! ch. 7: learn an inverse dynamics model from the agent's own transitions, label the expert's
//! transitions with it, clone the labels; repeat, collecting more experience with the policy.

use crate::data::Demonstrations;
use crate::rl::evaluation::{CurvePoint, evaluate_exploring};
use crate::rl::interaction::Interaction;
use crate::rl::observations::stack;
use crate::rl::policy::{Policy, argmax_rows, check_random_action_shares};
use crate::rl::replay::ReplayBuffer;
use crate::train::adam::tensorflow_adam;
use crate::train::learner::StepProgress;
use crate::train::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, Observation, ObservationSpace};
use perceptual_goals_models::{BcoNetworksConfig, BcoPolicy, InverseDynamics, ObservationBatch};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// BCO hyperparameters (appendix A.4.1.3). The default takes 3000 gradient steps per iteration
/// where the appendix takes 10,000 (the ILPO experiment's full run): the smallest budget
/// measured whose return is within noise of 10,000's on every setting; on near-optimal Acrobot
/// 300 steps fall 39.7 [6.9, 76.3] below it (`docs/notes/bco-budget.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BcoConfig {
    /// Total environment steps of interaction.
    pub env_steps: usize,
    /// Environment steps per iteration (the first iteration acts randomly).
    pub steps_per_iteration: usize,
    /// Gradient steps per iteration, for the inverse model and for the policy each.
    pub gradient_steps: usize,
    pub batch_size: usize,
    pub learning_rate: f64,
    pub eval_episodes: usize,
    /// Evaluate after the iterations that end on a multiple of this many environment steps,
    /// and after the last; `None` after every iteration.
    #[serde(default)]
    pub eval_every: Option<usize>,
    /// Share of random actions while collecting with the policy (A.4.2 takes 0.2).
    pub exploration: f64,
    /// Share of random actions in evaluations (0: greedy; A.4.2 takes 0.1).
    pub eval_exploration: f64,
}

impl Default for BcoConfig {
    fn default() -> Self {
        Self {
            env_steps: 1000,
            steps_per_iteration: 50,
            gradient_steps: 3000,
            batch_size: 32,
            learning_rate: 2e-4,
            eval_episodes: 10,
            eval_every: None,
            exploration: 0.0,
            eval_exploration: 0.0,
        }
    }
}

impl BcoConfig {
    /// Refuses settings no run can follow.
    pub(super) fn check(&self) -> Result<()> {
        if self.steps_per_iteration == 0
            || self.batch_size == 0
            || self.eval_episodes == 0
            || self.eval_every == Some(0)
        {
            return Err(Error::Config(
                "BCO needs steps_per_iteration, batch_size, eval_episodes and eval_every >= 1"
                    .into(),
            ));
        }
        check_random_action_shares(
            "BCO",
            &[
                ("exploration", self.exploration),
                ("eval_exploration", self.eval_exploration),
            ],
        )
    }

    /// Whether the iteration that ends after `env_steps` is followed by an evaluation.
    pub(super) fn evaluates_after(&self, env_steps: usize) -> bool {
        env_steps >= self.env_steps
            || self
                .eval_every
                .is_none_or(|every| env_steps.is_multiple_of(every))
    }
}

/// Acts greedily on a BCO policy.
pub struct BcoAgent {
    pub policy: BcoPolicy,
    space: ObservationSpace,
    device: Device,
}

impl BcoAgent {
    pub(super) fn new(policy: BcoPolicy, space: ObservationSpace, device: &Device) -> Self {
        Self {
            policy,
            space,
            device: device.clone(),
        }
    }
}

impl Policy for BcoAgent {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let states = stack(observations.iter().copied(), self.space, &self.device)
            .map(ObservationBatch::flatten)
            .expect("observations of the space BCO was trained on");
        argmax_rows(self.policy.forward(states))
    }
}

/// What a BCO run produced.
pub struct BcoOutcome {
    pub agent: BcoAgent,
    /// Greedy evaluations after each iteration's interaction.
    pub curve: Vec<CurvePoint>,
}

/// Flat `[n, dim]` observations of `space` on `device`.
pub(super) fn flat_batch(
    observations: &[&Observation],
    space: ObservationSpace,
    device: &Device,
) -> Tensor<2> {
    stack(observations.iter().copied(), space, device)
        .map(ObservationBatch::flatten)
        .expect("demonstrations checked to be of the environment's space")
}

/// BCO's networks for observations of `space` (A.4.1.3 for vectors, A.4.2.2 for pictures).
pub(super) fn networks_config(
    space: ObservationSpace,
    num_actions: usize,
) -> Result<BcoNetworksConfig> {
    match space {
        ObservationSpace::Vector { dim } => Ok(BcoNetworksConfig::new(dim, num_actions)),
        ObservationSpace::Image {
            height,
            width,
            channels,
        } => {
            let config = BcoNetworksConfig::image(channels, height, width, num_actions);
            if let Some(Err(reason)) = config.image.as_ref().map(|e| e.output_side()) {
                return Err(Error::Config(format!("image BCO: {reason}")));
            }
            Ok(config)
        }
    }
}

/// The inverse model's action for every demonstrated transition, in chunks that bound memory.
pub(super) fn label_expert(
    inverse: &InverseDynamics,
    pairs: &[(&Observation, &Observation)],
    space: ObservationSpace,
    device: &Device,
) -> Vec<i64> {
    let chunk = if space.len() > 1024 { 256 } else { 8192 };
    pairs
        .chunks(chunk)
        .flat_map(|chunk| {
            let (s, n): (Vec<&Observation>, Vec<&Observation>) = chunk.iter().copied().unzip();
            let logits =
                inverse.forward(flat_batch(&s, space, device), flat_batch(&n, space, device));
            logits
                .argmax(1)
                .into_data()
                .iter::<i64>()
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The steps of one iteration's interaction: random actions in iteration 0 (the
/// pre-demonstration policy), then the policy's (with `exploration`'s share of random ones).
pub(super) fn collect(
    play: &mut Interaction,
    buffer: &mut ReplayBuffer,
    rng: &mut StdRng,
    agent: &mut BcoAgent,
    config: &BcoConfig,
    env_steps: usize,
    num_actions: usize,
) -> Result<usize> {
    let steps = config.steps_per_iteration.min(config.env_steps - env_steps);
    for step in env_steps..env_steps + steps {
        // (No draw at all when exploration is 0, so vector runs keep their random stream.)
        let explore = config.exploration > 0.0 && rng.random_bool(config.exploration);
        let action = if step < config.steps_per_iteration || explore {
            rng.random_range(0..num_actions)
        } else {
            agent.act(&[play.observation()])[0]
        };
        play.step(action, buffer)?;
    }
    Ok(steps)
}

/// A batch of the expert's states with the actions the inverse model labelled them with.
pub(super) fn labelled_batch(
    expert: &[(&Observation, &Observation)],
    labels: &[i64],
    rng: &mut StdRng,
    config: &BcoConfig,
    space: ObservationSpace,
    device: &Device,
) -> (Tensor<2>, Tensor<1, Int>) {
    let picks: Vec<usize> = (0..config.batch_size)
        .map(|_| rng.random_range(0..expert.len()))
        .collect();
    let states: Vec<&Observation> = picks.iter().map(|&i| expert[i].0).collect();
    let actions: Vec<i64> = picks.iter().map(|&i| labels[i]).collect();
    (
        flat_batch(&states, space, device),
        Tensor::from_data(TensorData::new(actions, [config.batch_size]), device),
    )
}

/// The greedy (or `eval_exploration`) evaluation after `env_steps`, reported to `progress`.
pub(super) fn evaluation(
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    agent: &mut BcoAgent,
    config: &BcoConfig,
    seed: u64,
    env_steps: usize,
    progress: &mut StepProgress,
) -> CurvePoint {
    let point = CurvePoint::new(
        env_steps,
        &evaluate_exploring(
            make_eval_env,
            agent,
            config.eval_episodes,
            seed,
            config.eval_exploration,
        ),
    );
    progress.report(format!(
        "env_steps {:>7}  eval {:8.2} ± {:6.2}",
        point.env_steps, point.eval_return_mean, point.eval_return_std
    ));
    point
}

/// Runs BCO(alpha) in `env` against observation-only `demos`.
pub fn train_bco(
    demos: &Demonstrations,
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &BcoConfig,
    seed: u64,
    device: &Device,
    progress: &mut StepProgress,
) -> Result<BcoOutcome> {
    let spec = env.spec();
    demos.check_space(spec.observation, &spec.name)?;
    config.check()?;
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let networks = networks_config(spec.observation, spec.num_actions())?;
    let (mut inverse, mut policy): (InverseDynamics, BcoPolicy) = initialise_seeded(
        (
            networks.init_inverse(&train_device),
            networks.init_policy(&train_device),
        ),
        &train_device,
        seed,
    );
    let (mut inverse_optim, mut policy_optim) =
        (tensorflow_adam().init(), tensorflow_adam().init());
    let expert: Vec<(&Observation, &Observation)> = demos.pairs().collect();
    let mut buffer = ReplayBuffer::new(spec.observation, config.env_steps.max(1))?;
    let mut rng = StdRng::seed_from_u64(seed);
    let mut curve = Vec::new();
    let mut play = Interaction::start(env, seed, 0);
    let mut env_steps = 0;
    while env_steps < config.env_steps {
        let mut agent = BcoAgent::new(policy.valid(), spec.observation, &inner);
        env_steps += collect(
            &mut play,
            &mut buffer,
            &mut rng,
            &mut agent,
            config,
            env_steps,
            spec.num_actions(),
        )?;
        progress.set(env_steps as u64);
        // Inverse dynamics on all the agent's experience so far.
        for _ in 0..config.gradient_steps {
            let batch = buffer.sample(config.batch_size, &mut rng, &inner);
            let s = batch.observations.flatten().autodiff();
            let n = batch.next_observations.flatten().autodiff();
            let loss = inverse.loss(s, n, batch.actions.autodiff());
            let grads = GradientsParams::from_grads(loss.backward(), &inverse);
            inverse = inverse_optim.step(config.learning_rate, inverse, grads);
            progress.set(env_steps as u64);
        }
        // Label the expert's transitions, then clone the labels.
        let labels = label_expert(&inverse.valid(), &expert, spec.observation, &inner);
        let mut policy_loss = None;
        for _ in 0..config.gradient_steps {
            let (s, a) =
                labelled_batch(&expert, &labels, &mut rng, config, spec.observation, &inner);
            let loss = policy.loss(s.autodiff(), a.autodiff());
            policy_loss = Some(loss.clone());
            let grads = GradientsParams::from_grads(loss.backward(), &policy);
            policy = policy_optim.step(config.learning_rate, policy, grads);
            progress.set(env_steps as u64);
        }
        if let Some(loss) = policy_loss.take() {
            progress.set_loss(loss.into_scalar::<f32>() as f64);
        }
        if config.evaluates_after(env_steps) {
            let mut agent = BcoAgent::new(policy.valid(), spec.observation, &inner);
            curve.push(evaluation(
                make_eval_env,
                &mut agent,
                config,
                seed,
                env_steps,
                progress,
            ));
        }
    }
    Ok(BcoOutcome {
        agent: BcoAgent::new(policy.valid(), spec.observation, &inner),
        curve,
    })
}
