//! BCO for S seeds in lockstep: the S seeds' inverse models and policies are two ensembles
//! ([`EnsembleInverseDynamics`], [`EnsembleBcoPolicy`]), so each gradient step of all S seeds
//! is one batched computation, where BCO spends its time.
//!
//! Each seed keeps what makes it the run [`train_bco`] would make with its seed: its networks'
//! initial weights, its environment's episode seeds, its replay buffer, its generator (which
//! draws its actions and batches in the same order) and its evaluations. The interaction,
//! the expert's labelling and the evaluations run member by member, on each member's plain
//! networks, since they are a small share of a run.
//!
//! [`train_bco`]: super::bco::train_bco

use super::bco::{
    BcoAgent, BcoConfig, BcoOutcome, collect, evaluation, label_expert, labelled_batch,
    networks_config,
};
use super::lockstep_envs::shared_vector_spec;
use crate::Result;
use crate::data::Demonstrations;
use crate::rl::evaluation::CurvePoint;
use crate::rl::interaction::Interaction;
use crate::rl::replay::ReplayBuffer;
use crate::train::adam::tensorflow_adam;
use crate::train::learner::StepProgress;
use crate::train::seeding::initialise_seeded;
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, Observation};
use perceptual_goals_models::{
    BcoPolicy, EnsembleBcoPolicy, EnsembleInverseDynamics, InverseDynamics,
};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// One seed's part of a lockstep run.
struct SeedRun<'e> {
    seed: u64,
    play: Interaction<'e>,
    buffer: ReplayBuffer,
    rng: StdRng,
    labels: Vec<i64>,
    curve: Vec<CurvePoint>,
}

/// Runs BCO(alpha) with `seeds[i]` in `envs[i]`, every seed against the same observation-only
/// `demos` and `config`; outcome `i` is the one `train_bco` gives with `seeds[i]`. Vector
/// observations only (the ensembles have no convolutional encoder).
pub fn train_bco_lockstep(
    demos: &Demonstrations,
    envs: &mut [Box<dyn Env>],
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &BcoConfig,
    seeds: &[u64],
    device: &Device,
    progress: &mut StepProgress,
) -> Result<Vec<BcoOutcome>> {
    let (spec, _) = shared_vector_spec(envs, seeds.len(), "lockstep BCO")?;
    demos.check_space(spec.observation, &spec.name)?;
    config.check()?;
    let (space, num_actions) = (spec.observation, spec.num_actions());
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let networks = networks_config(space, num_actions)?;
    let (inverses, policies): (Vec<InverseDynamics>, Vec<BcoPolicy>) = seeds
        .iter()
        .map(|&seed| {
            initialise_seeded(
                (
                    networks.init_inverse(&train_device),
                    networks.init_policy(&train_device),
                ),
                &train_device,
                seed,
            )
        })
        .unzip();
    let mut inverse = EnsembleInverseDynamics::stack(&inverses);
    let mut policy = EnsembleBcoPolicy::stack(&policies);
    let (mut inverse_optim, mut policy_optim) =
        (tensorflow_adam().init(), tensorflow_adam().init());
    let expert: Vec<(&Observation, &Observation)> = demos.pairs().collect();
    let mut runs = envs
        .iter_mut()
        .zip(seeds)
        .map(|(env, &seed)| {
            Ok(SeedRun {
                seed,
                play: Interaction::start(env.as_mut(), seed, 0),
                buffer: ReplayBuffer::new(space, config.env_steps.max(1))?,
                rng: StdRng::seed_from_u64(seed),
                labels: Vec::new(),
                curve: Vec::new(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let agent_of = |policy: &EnsembleBcoPolicy, member: usize| {
        BcoAgent::new(policy.member(member).valid(), space, &inner)
    };
    let mut env_steps = 0;
    while env_steps < config.env_steps {
        let mut steps = 0;
        for (member, run) in runs.iter_mut().enumerate() {
            steps = collect(
                &mut run.play,
                &mut run.buffer,
                &mut run.rng,
                &mut agent_of(&policy, member),
                config,
                env_steps,
                num_actions,
            )?;
        }
        env_steps += steps;
        progress.set(env_steps as u64);
        // Inverse dynamics, each member on all its own seed's experience so far.
        for _ in 0..config.gradient_steps {
            let (mut states, mut next_states, mut actions) = (Vec::new(), Vec::new(), Vec::new());
            for run in runs.iter_mut() {
                let batch = run.buffer.sample(config.batch_size, &mut run.rng, &inner);
                states.push(batch.observations.flatten());
                next_states.push(batch.next_observations.flatten());
                actions.push(batch.actions);
            }
            let (s, n, a) = (
                Tensor::stack(states, 0).autodiff(),
                Tensor::stack(next_states, 0).autodiff(),
                Tensor::stack(actions, 0).autodiff(),
            );
            let loss = inverse.loss(s, n, a).sum();
            let grads = GradientsParams::from_grads(loss.backward(), &inverse);
            inverse = inverse_optim.step(config.learning_rate, inverse, grads);
            progress.set(env_steps as u64);
        }
        // Each member labels the expert's transitions, then the members clone their labels.
        let valid_inverse = inverse.valid();
        for (member, run) in runs.iter_mut().enumerate() {
            run.labels = label_expert(&valid_inverse.member(member), &expert, space, &inner);
        }
        let mut policy_loss = None;
        for _ in 0..config.gradient_steps {
            let (states, actions): (Vec<_>, Vec<_>) = runs
                .iter_mut()
                .map(|run| {
                    labelled_batch(&expert, &run.labels, &mut run.rng, config, space, &inner)
                })
                .unzip();
            let loss = policy.loss(
                Tensor::stack(states, 0).autodiff(),
                Tensor::stack(actions, 0).autodiff(),
            );
            let grads = GradientsParams::from_grads(loss.clone().sum().backward(), &policy);
            policy_loss = Some(loss);
            policy = policy_optim.step(config.learning_rate, policy, grads);
            progress.set(env_steps as u64);
        }
        if let Some(losses) = policy_loss.take() {
            progress.set_loss(losses.mean().into_scalar::<f32>() as f64);
        }
        if config.evaluates_after(env_steps) {
            for (member, run) in runs.iter_mut().enumerate() {
                let point = evaluation(
                    make_eval_env,
                    &mut agent_of(&policy, member),
                    config,
                    run.seed,
                    env_steps,
                    progress,
                );
                run.curve.push(point);
            }
        }
    }
    Ok(runs
        .into_iter()
        .enumerate()
        .map(|(member, run)| BcoOutcome {
            agent: agent_of(&policy, member),
            curve: run.curve,
        })
        .collect())
}
