//! ILPO's remapping (step 2) for S seeds in lockstep: the S remapping networks are one
//! ensemble ([`EnsembleActionRemapNetwork`]), so each env step picks the S greedy actions with
//! one batched forward pass and takes one batched gradient step for all S.
//!
//! Each seed keeps what makes it the run [`remap_actions`] would make with its seed: its
//! network's initial weights, its latent policy network, its environment's episodes, its
//! replay buffer with the latent labels (and weights), its generator and its evaluations. The
//! labelling and the evaluations run seed by seed on the plain networks.
//!
//! [`remap_actions`]: super::remap_actions

use super::remapping::{
    Experience, RemapBatch, RemapOutcome, check_remapping, evaluation_point, interaction_step,
    remap_batch, report_point,
};
use super::{IlpoConfig, IlpoPolicy, remap_network_config};
use crate::imitation::lockstep_envs::shared_vector_spec;
use crate::rl::evaluation::CurvePoint;
use crate::rl::interaction::Interaction;
use crate::rl::observations::stack;
use crate::rl::replay::ReplayBuffer;
use crate::train::adam::tensorflow_adam;
use crate::train::learner::StepProgress;
use crate::train::seeding::{RunRng, initialise_seeded, run_rng};
use crate::{Error, Result};
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, ObservationSpace};
use perceptual_goals_models::{
    ActionRemapNetwork, EnsembleActionRemapNetwork, LatentPolicyNetwork, ObservationBatch,
};

/// One seed's part of a lockstep remapping.
struct SeedRun<'e> {
    seed: u64,
    latent: LatentPolicyNetwork,
    play: Interaction<'e>,
    buffer: ReplayBuffer,
    labels: Vec<i64>,
    weights: Vec<f32>,
    rng: RunRng,
    curve: Vec<CurvePoint>,
}

impl SeedRun<'_> {
    fn experience(&mut self) -> Experience<'_> {
        Experience {
            buffer: &mut self.buffer,
            labels: &mut self.labels,
            weights: &mut self.weights,
            rng: &mut self.rng,
        }
    }
}

/// Learns the action remapping of `latents[i]` with `seeds[i]` in `envs[i]`, every seed with
/// `config`; outcome `i` is the one `remap_actions` gives with `seeds[i]`. Vector observations
/// only (the ensemble has no convolutional encoder).
pub fn remap_actions_lockstep(
    latents: &[&LatentPolicyNetwork],
    envs: &mut [Box<dyn Env>],
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &IlpoConfig,
    seeds: &[u64],
    device: &Device,
    progress: &mut StepProgress,
) -> Result<Vec<RemapOutcome>> {
    let (spec, dim) = shared_vector_spec(envs, seeds.len(), "a lockstep remapping")?;
    if latents.len() != seeds.len() {
        return Err(Error::Config(format!(
            "a lockstep remapping got {} latent networks for {} seeds",
            latents.len(),
            seeds.len()
        )));
    }
    for latent in latents {
        check_remapping(latent, &spec, config)?;
    }
    let num_latents = latents[0].num_latents();
    if latents.iter().any(|l| l.num_latents() != num_latents) {
        return Err(Error::Config(
            "a lockstep remapping needs latent networks of one |Z|".into(),
        ));
    }
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let network = remap_network_config(spec.observation, num_latents, spec.num_actions(), config)?;
    let members: Vec<ActionRemapNetwork> = seeds
        .iter()
        .map(|&seed| initialise_seeded(network.init(&train_device), &train_device, seed))
        .collect();
    let mut remap = EnsembleActionRemapNetwork::stack(&members);
    let mut optimizer = tensorflow_adam().init();
    let mut runs = envs
        .iter_mut()
        .zip(seeds)
        .zip(latents)
        .map(|((env, &seed), latent)| {
            Ok(SeedRun {
                seed,
                latent: latent.valid(),
                play: Interaction::start(env.as_mut(), seed, 0),
                buffer: ReplayBuffer::new(spec.observation, config.remap_env_steps.max(1))?,
                labels: Vec::with_capacity(config.remap_env_steps),
                weights: Vec::new(),
                rng: run_rng(seed),
                curve: Vec::new(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let policy_of = |remap: &EnsembleActionRemapNetwork, run: &SeedRun, member: usize| {
        IlpoPolicy::new(&run.latent, &remap.member(member), spec.observation, &inner)
    };
    let evaluate_all = |remap: &EnsembleActionRemapNetwork,
                        runs: &mut [SeedRun],
                        steps,
                        progress: &mut StepProgress| {
        for (member, run) in runs.iter_mut().enumerate() {
            let mut agent = policy_of(remap, run, member);
            let point = evaluation_point(make_eval_env, &mut agent, config, run.seed, steps);
            report_point(progress, &point);
            run.curve.push(point);
        }
    };
    evaluate_all(&remap, &mut runs, 0, progress);
    for step in 1..=config.remap_env_steps {
        let greedy = greedy_actions(&remap.valid(), &runs, spec.observation, dim, &inner);
        for (run, greedy) in runs.iter_mut().zip(greedy) {
            let SeedRun {
                latent,
                play,
                buffer,
                labels,
                weights,
                rng,
                ..
            } = run;
            let experience = Experience {
                buffer,
                labels,
                weights,
                rng,
            };
            interaction_step(play, experience, latent, config, &spec, &inner, |_| greedy)?;
        }
        if runs[0].buffer.len() >= config.remap_batch_size {
            let batches: Vec<RemapBatch> = runs
                .iter_mut()
                .map(|run| remap_batch(run.experience(), config, &inner))
                .collect();
            let loss = summed_loss(&remap, batches, config);
            let grads = GradientsParams::from_grads(loss.backward(), &remap);
            remap = optimizer.step(config.remap_learning_rate, remap, grads);
        }
        progress.set(step as u64);
        if step % config.eval_every == 0 || step == config.remap_env_steps {
            evaluate_all(&remap, &mut runs, step, progress);
            if config.reset_after_eval {
                runs.iter_mut().for_each(|run| run.play.restart());
            }
        }
    }
    Ok(runs
        .into_iter()
        .enumerate()
        .map(|(member, run)| RemapOutcome {
            policy: policy_of(&remap, &run, member),
            curve: run.curve,
            env_steps: config.remap_env_steps,
        })
        .collect())
}

/// Each seed's greedy action in its current state: its latent network's greedy latent, then
/// the ensemble's remapping of it, in one batched forward pass.
fn greedy_actions(
    remap: &EnsembleActionRemapNetwork,
    runs: &[SeedRun],
    space: ObservationSpace,
    dim: usize,
    device: &Device,
) -> Vec<usize> {
    let (states, latents): (Vec<Tensor<2>>, Vec<Tensor<1, Int>>) = runs
        .iter()
        .map(|run| {
            let state = stack([run.play.observation()], space, device)
                .map(ObservationBatch::flatten)
                .expect("the environment's own observations");
            let latent = run.latent.greedy_latent(state.clone());
            (state, latent)
        })
        .unzip();
    let members = runs.len();
    let logits = remap.forward(
        Tensor::stack::<3>(states, 0).reshape([members, 1, dim]),
        Tensor::stack::<2>(latents, 0).reshape([members, 1]),
    );
    logits
        .argmax(2)
        .into_data()
        .iter::<i64>()
        .map(|a| a as usize)
        .collect()
}

/// The members' losses, each on its own batch, summed: its gradient is each member's own.
fn summed_loss(
    remap: &EnsembleActionRemapNetwork,
    batches: Vec<RemapBatch>,
    config: &IlpoConfig,
) -> Tensor<1> {
    let (mut states, mut latents, mut actions, mut weights) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for batch in batches {
        states.push(batch.states);
        latents.push(batch.latents);
        actions.push(batch.actions);
        weights.extend(batch.weights);
    }
    let (states, latents, actions) = (
        Tensor::stack::<3>(states, 0).autodiff(),
        Tensor::stack::<2>(latents, 0).autodiff(),
        Tensor::stack::<2>(actions, 0).autodiff(),
    );
    let losses = if config.remap_importance_weights {
        let weights = Tensor::stack::<2>(weights, 0).autodiff();
        remap.weighted_loss(states, latents, actions, weights)
    } else {
        remap.loss(states, latents, actions)
    };
    losses.sum()
}
