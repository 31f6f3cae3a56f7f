//! ILPO step 2 (§7.2.3): interact, label each transition with the latent it looks like, and
//! learn `pi_xi(a | z, s)` by cross-entropy, with the latent network frozen.

use super::remap_checkpoint::{RemapCheckpoint, RemapState};
use super::{IlpoConfig, IlpoPolicy, remap_network_config};
use crate::rl::evaluation::{CurvePoint, evaluate_exploring};
use crate::rl::interaction::Interaction;
use crate::rl::observations::stack;
use crate::rl::policy::{Policy, check_random_action_shares, epsilon_greedy_probability};
use crate::rl::replay::ReplayBuffer;
use crate::train::adam::tensorflow_adam;
use crate::train::learner::StepProgress;
use crate::train::seeding::{RunRng, SeedStream, initialise_seeded, run_rng};
use crate::{Error, Result};
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, EnvSpec, Observation};
use perceptual_goals_models::{LatentPolicyNetwork, ObservationBatch};
use rand::RngExt;

/// What step 2 produced.
pub struct RemapOutcome {
    pub policy: IlpoPolicy,
    /// Greedy evaluations, the first before any interaction.
    pub curve: Vec<CurvePoint>,
    pub env_steps: usize,
}

/// The evaluation seed of the point after `steps` env steps of a run seeded `seed`, when
/// every point has start states of its own (distinct for each point of each run).
fn fresh_eval_seed(seed: u64, steps: usize) -> u64 {
    SeedStream::FreshEvaluation.seed(seed, steps as u64 + 1)
}

/// What a remapping run needs beyond its settings: where it reports progress, and where it
/// keeps its checkpoint (`None`: it keeps none).
pub struct RemapSession<'a> {
    pub progress: &'a mut StepProgress,
    pub checkpoint: Option<&'a RemapCheckpoint>,
}

/// Learns the action remapping for a trained latent policy network in `env`.
pub fn remap_actions(
    latent: &LatentPolicyNetwork,
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &IlpoConfig,
    seed: u64,
    device: &Device,
    progress: &mut StepProgress,
) -> Result<RemapOutcome> {
    let session = RemapSession {
        progress,
        checkpoint: None,
    };
    remap_actions_in(latent, env, make_eval_env, config, seed, device, session)
}

/// [`remap_actions`], saving the run's whole state at each evaluation point into
/// `session.checkpoint` and, when that holds a checkpoint of this run, continuing from it: a run
/// stopped and resumed gives the curve and the network of the run never stopped.
pub fn remap_actions_in(
    latent: &LatentPolicyNetwork,
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &IlpoConfig,
    seed: u64,
    device: &Device,
    session: RemapSession,
) -> Result<RemapOutcome> {
    let RemapSession {
        progress,
        checkpoint,
    } = session;
    let spec = env.spec();
    check_remapping(latent, &spec, config)?;
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let latent = latent.valid();
    let network = remap_network_config(
        spec.observation,
        latent.num_latents(),
        spec.num_actions(),
        config,
    )?;
    let fresh = initialise_seeded(network.init(&train_device), &train_device, seed);
    let mut state = match checkpoint.filter(|c| c.exists()) {
        Some(checkpoint) => checkpoint.load(config, seed, fresh, tensorflow_adam().init())?,
        None => fresh_state(fresh, spec.observation, config, seed)?,
    };

    // The acting copy (no autodiff) is refreshed after each update, not rebuilt every step.
    let mut agent = IlpoPolicy::new(&latent, &state.remap, spec.observation, &inner);
    if state.curve.is_empty() {
        state
            .curve
            .push(evaluation_point(make_eval_env, &mut agent, config, seed, 0));
    }
    let mut play = Interaction::resume(env, seed, state.episodes, &state.episode_actions)?;
    for step in state.step + 1..=config.remap_env_steps {
        let experience = Experience {
            buffer: &mut state.buffer,
            labels: &mut state.labels,
            weights: &mut state.weights,
            rng: &mut state.rng,
        };
        interaction_step(&mut play, experience, &latent, config, &spec, &inner, |o| {
            agent.act(&[o])[0]
        })?;
        if state.buffer.len() >= config.remap_batch_size {
            train_step(&mut state, config, &inner);
            agent.remap = state.remap.valid();
        }
        progress.set(step as u64);
        if step % config.eval_every == 0 || step == config.remap_env_steps {
            let point = evaluation_point(make_eval_env, &mut agent, config, seed, step);
            report_point(progress, &point);
            state.curve.push(point);
            if config.reset_after_eval {
                play.restart();
            }
            if let Some(checkpoint) = checkpoint {
                state.step = step;
                state.episodes = play.episodes();
                state.episode_actions = play.episode_actions().to_vec();
                checkpoint.save(&state, config, seed)?;
            }
        }
    }
    Ok(RemapOutcome {
        policy: agent,
        curve: state.curve,
        env_steps: config.remap_env_steps,
    })
}

/// Refuses settings no remapping can follow, and a latent network for other states.
pub(super) fn check_remapping(
    latent: &LatentPolicyNetwork,
    spec: &EnvSpec,
    config: &IlpoConfig,
) -> Result<()> {
    if config.remap_batch_size == 0 || config.eval_every == 0 || config.eval_episodes == 0 {
        return Err(Error::Config(
            "remap_batch_size, eval_every and eval_episodes must be at least 1".into(),
        ));
    }
    check_random_action_shares(
        "ILPO's remapping",
        &[
            ("exploration", config.exploration),
            ("eval_exploration", config.eval_exploration),
        ],
    )?;
    if latent.state_dim() != spec.observation.len() {
        return Err(Error::Config(format!(
            "the latent policy network takes states of {} values but {} observes {:?}",
            latent.state_dim(),
            spec.name,
            spec.observation
        )));
    }
    Ok(())
}

/// The evaluation after `steps` env steps of a run seeded `seed`: from the run's own start
/// states, or from fresh ones for each point (`eval_fresh_starts`).
pub(super) fn evaluation_point(
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    agent: &mut IlpoPolicy,
    config: &IlpoConfig,
    seed: u64,
    steps: usize,
) -> CurvePoint {
    let starts = if config.eval_fresh_starts {
        fresh_eval_seed(seed, steps)
    } else {
        seed
    };
    CurvePoint::new(
        steps,
        &evaluate_exploring(
            make_eval_env,
            agent,
            config.eval_episodes,
            starts,
            config.eval_exploration,
        ),
    )
}

/// What one seed's remapping keeps of its interaction: the stored transitions, each with the
/// latent it was labelled with (and its importance weight), and the generator.
pub(super) struct Experience<'a> {
    pub buffer: &'a mut ReplayBuffer,
    pub labels: &'a mut Vec<i64>,
    pub weights: &'a mut Vec<f32>,
    pub rng: &'a mut RunRng,
}

/// One env step of a remapping: explore or take `greedy()`'s action, store the transition and
/// label it with the latent whose prediction is closest to what happened.
pub(super) fn interaction_step(
    play: &mut Interaction,
    experience: Experience,
    latent: &LatentPolicyNetwork,
    config: &IlpoConfig,
    spec: &EnvSpec,
    device: &Device,
    greedy: impl FnOnce(&Observation) -> usize,
) -> Result<()> {
    let Experience {
        buffer,
        labels,
        weights,
        rng,
    } = experience;
    let num_actions = spec.num_actions();
    let explore = rng.random_bool(config.exploration);
    // The weights need the greedy action on exploring steps too.
    let greedy = (!explore || config.remap_importance_weights).then(|| greedy(play.observation()));
    let action = match greedy {
        Some(greedy) if !explore => greedy,
        _ => rng.random_range(0..num_actions),
    };
    if let Some(greedy) = greedy.filter(|_| config.remap_importance_weights) {
        let probability =
            epsilon_greedy_probability(action, greedy, config.exploration, num_actions);
        weights.push((1.0 / probability) as f32);
    }
    let space = spec.observation;
    let before = play.observation().clone();
    let next = play.step(action, buffer)?.observation;
    let flat = |o: &_| {
        stack([o], space, device)
            .map(ObservationBatch::flatten)
            .expect("the environment's own observations")
    };
    let label = latent.closest_latent(flat(&before), flat(&next), config.latent_distance);
    labels.push(
        label
            .into_data()
            .iter::<i64>()
            .next()
            .expect("one transition"),
    );
    Ok(())
}

/// Prints an evaluation point to `progress`.
pub(super) fn report_point(progress: &mut StepProgress, point: &CurvePoint) {
    progress.report(format!(
        "env_steps {:>7}  eval {:8.2} ± {:6.2}",
        point.env_steps, point.eval_return_mean, point.eval_return_std
    ));
}

/// A remapping at its start: no steps taken, nothing stored, a fresh network and optimizer.
fn fresh_state(
    remap: perceptual_goals_models::ActionRemapNetwork,
    space: perceptual_goals_envs::ObservationSpace,
    config: &IlpoConfig,
    seed: u64,
) -> Result<RemapState> {
    Ok(RemapState {
        step: 0,
        curve: Vec::new(),
        // The latent network is frozen, so each transition's latent is computed once, when it
        // is stored (`labels[slot]`), rather than again every time it is sampled.
        labels: Vec::with_capacity(config.remap_env_steps),
        // With `remap_importance_weights`, `weights[slot]` is 1 / p(a | s) of the acting
        // policy; otherwise it stays empty.
        weights: Vec::new(),
        rng: run_rng(seed),
        episodes: 0,
        episode_actions: Vec::new(),
        remap,
        optimizer: tensorflow_adam().init(),
        buffer: ReplayBuffer::new(space, config.remap_env_steps.max(1))?,
    })
}

/// A batch drawn from one seed's stored transitions: states, the latents they were labelled
/// with, the actions taken and, with `remap_importance_weights`, their weights 1 / p(a | s).
pub(super) struct RemapBatch {
    pub states: Tensor<2>,
    pub latents: Tensor<1, Int>,
    pub actions: Tensor<1, Int>,
    pub weights: Option<Tensor<1>>,
}

/// Draws a [`RemapBatch`] of `remap_batch_size` from `experience`.
pub(super) fn remap_batch(
    experience: Experience,
    config: &IlpoConfig,
    device: &Device,
) -> RemapBatch {
    let slots = experience
        .buffer
        .draw_slots(config.remap_batch_size, experience.rng);
    let batch = experience.buffer.batch(&slots, device);
    let latents: Vec<i64> = slots.iter().map(|&i| experience.labels[i]).collect();
    let weights = config.remap_importance_weights.then(|| {
        let weights: Vec<f32> = slots.iter().map(|&i| experience.weights[i]).collect();
        Tensor::<1>::from_data(TensorData::new(weights, [slots.len()]), device)
    });
    RemapBatch {
        states: batch.observations.flatten(),
        latents: Tensor::from_data(TensorData::new(latents, [slots.len()]), device),
        actions: batch.actions,
        weights,
    }
}

/// One cross-entropy step of `pi_xi` on a batch drawn from the stored transitions, each with
/// the latent it was labelled with (weighted by 1 / p(a | s) if the config asks).
fn train_step(state: &mut RemapState, config: &IlpoConfig, inner: &Device) {
    let experience = Experience {
        buffer: &mut state.buffer,
        labels: &mut state.labels,
        weights: &mut state.weights,
        rng: &mut state.rng,
    };
    let batch = remap_batch(experience, config, inner);
    let (states, latents, actions) = (
        batch.states.autodiff(),
        batch.latents.autodiff(),
        batch.actions.autodiff(),
    );
    let loss = match batch.weights {
        Some(weights) => state
            .remap
            .weighted_loss(states, latents, actions, weights.autodiff()),
        None => state.remap.loss(states, latents, actions),
    };
    let grads = GradientsParams::from_grads(loss.backward(), &state.remap);
    state.remap = state
        .optimizer
        .step(config.remap_learning_rate, state.remap.clone(), grads);
}
