//! BCO(alpha), behavioural cloning from observation (Torabi et al. 2018), the baseline of
//! ch. 7: learn an inverse dynamics model from the agent's own transitions, label the expert's
//! transitions with it, clone the labels; repeat, collecting more experience with the policy.

use crate::adam::tensorflow_adam;
use crate::data::Demonstrations;
use crate::evaluation::{CurvePoint, evaluate};
use crate::interaction::Interaction;
use crate::observations::stack;
use crate::policy::{Policy, argmax_rows};
use crate::replay::ReplayBuffer;
use crate::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, Observation, ObservationSpace};
use perceptual_goals_models::{BcoNetworksConfig, BcoPolicy, InverseDynamics};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// BCO hyperparameters (appendix A.4.1.3, with fewer gradient steps per iteration).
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
}

impl Default for BcoConfig {
    fn default() -> Self {
        Self {
            env_steps: 1000,
            steps_per_iteration: 50,
            gradient_steps: 300,
            batch_size: 32,
            learning_rate: 2e-4,
            eval_episodes: 10,
        }
    }
}

/// Acts greedily on a BCO policy.
pub struct BcoAgent {
    pub policy: BcoPolicy,
    space: ObservationSpace,
    device: Device,
}

impl Policy for BcoAgent {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        let states = stack(observations.iter().copied(), self.space, &self.device)
            .and_then(|b| b.into_vectors())
            .expect("BCO here takes vector states of the environment's space");
        argmax_rows(self.policy.forward(states))
    }
}

/// What a BCO run produced.
pub struct BcoOutcome {
    pub agent: BcoAgent,
    /// Greedy evaluations after each iteration's interaction.
    pub curve: Vec<CurvePoint>,
}

/// `(s, s')` of the demonstrations as two `[n, dim]` tensors on `device`.
fn expert_pairs(demos: &Demonstrations, device: &Device) -> Result<(Tensor<2>, Tensor<2>)> {
    let (states, next): (Vec<&Observation>, Vec<&Observation>) = demos.pairs().unzip();
    let batch =
        |obs: Vec<&Observation>| stack(obs, demos.space, device).and_then(|b| b.into_vectors());
    match (batch(states), batch(next)) {
        (Some(s), Some(n)) => Ok((s, n)),
        _ => Err(Error::Config("BCO here takes vector states".into())),
    }
}

/// Runs BCO(alpha) in `env` against observation-only `demos`.
pub fn train_bco(
    demos: &Demonstrations,
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &BcoConfig,
    seed: u64,
    device: &Device,
) -> Result<BcoOutcome> {
    let spec = env.spec();
    demos.check_space(spec.observation, &spec.name)?;
    let ObservationSpace::Vector { dim } = spec.observation else {
        return Err(Error::Config("BCO here takes vector states".into()));
    };
    if config.steps_per_iteration == 0 || config.batch_size == 0 || config.eval_episodes == 0 {
        return Err(Error::Config(
            "BCO needs steps_per_iteration, batch_size and eval_episodes >= 1".into(),
        ));
    }
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let networks = BcoNetworksConfig::new(dim, spec.num_actions());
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
    let (expert_states, expert_next) = expert_pairs(demos, &inner)?;
    let n_expert = expert_states.dims()[0];
    let mut buffer = ReplayBuffer::new(spec.observation, config.env_steps.max(1))?;
    let mut rng = StdRng::seed_from_u64(seed);
    let mut curve = Vec::new();
    let mut play = Interaction::start(env, seed, 0);
    let mut env_steps = 0;
    while env_steps < config.env_steps {
        // Collect: random actions in iteration 0 (the pre-demonstration policy), then the policy.
        let mut agent = BcoAgent {
            policy: policy.valid(),
            space: spec.observation,
            device: inner.clone(),
        };
        let steps = config.steps_per_iteration.min(config.env_steps - env_steps);
        for _ in 0..steps {
            let action = if env_steps < config.steps_per_iteration {
                rng.random_range(0..spec.num_actions())
            } else {
                agent.act(&[play.observation()])[0]
            };
            play.step(action, &mut buffer)?;
            env_steps += 1;
        }
        // Inverse dynamics on all the agent's experience so far.
        for _ in 0..config.gradient_steps {
            let batch = buffer.sample(config.batch_size, &mut rng, &inner);
            let s = batch
                .observations
                .into_vectors()
                .expect("vector states")
                .autodiff();
            let n = batch
                .next_observations
                .into_vectors()
                .expect("vector states")
                .autodiff();
            let loss = inverse.loss(s, n, batch.actions.autodiff());
            let grads = GradientsParams::from_grads(loss.backward(), &inverse);
            inverse = inverse_optim.step(config.learning_rate, inverse, grads);
        }
        // Label the expert's transitions, then clone the labels.
        let labels: Tensor<1, Int> = inverse
            .valid()
            .forward(expert_states.clone(), expert_next.clone())
            .argmax(1)
            .squeeze_dim(1);
        for _ in 0..config.gradient_steps {
            let picks: Vec<i64> = (0..config.batch_size)
                .map(|_| rng.random_range(0..n_expert) as i64)
                .collect();
            let picks =
                Tensor::<1, Int>::from_data(TensorData::new(picks, [config.batch_size]), &inner);
            let s = expert_states.clone().select(0, picks.clone()).autodiff();
            let a = labels.clone().select(0, picks).autodiff();
            let loss = policy.loss(s, a);
            let grads = GradientsParams::from_grads(loss.backward(), &policy);
            policy = policy_optim.step(config.learning_rate, policy, grads);
        }
        agent = BcoAgent {
            policy: policy.valid(),
            space: spec.observation,
            device: inner.clone(),
        };
        curve.push(CurvePoint::new(
            env_steps,
            &evaluate(make_eval_env, &mut agent, config.eval_episodes, seed),
        ));
    }
    Ok(BcoOutcome {
        agent: BcoAgent {
            policy: policy.valid(),
            space: spec.observation,
            device: inner,
        },
        curve,
    })
}
