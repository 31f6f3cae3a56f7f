//! ILPO: imitating latent policies from observation (dissertation ch. 7).
//!
//! Step 1 learns, offline and from observations only, a latent forward model and a latent
//! policy ([`train_latent_policy`]). Step 2 spends a few environment steps learning which real
//! action causes each latent transition ([`remap_actions`]). The agent then acts with
//! `a = argmax_a pi_xi(a | z*, s)`, `z* = argmax_z pi(z|s)`.

mod latent_training;
mod remapping;

pub use latent_training::train_latent_policy;
pub use remapping::{RemapOutcome, remap_actions};

use crate::observations::stack;
use crate::policy::{Policy, argmax_rows};
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{ActionRemapNetwork, LatentPolicyNetwork};
use serde::{Deserialize, Serialize};

/// Where step 2 measures which latent a transition looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LatentDistance {
    /// Eq. 43: `||s' - G(s, z)||` in state space.
    State,
    /// Eq. 44: `||E_p(s') - E_p(G(s, z))||` in the learned embedding.
    Embedding,
}

/// ILPO hyperparameters (appendix A.4.1.1 where it gives them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IlpoConfig {
    /// |Z|; `None` uses the number of real actions (the dissertation's first guess).
    pub num_latents: Option<usize>,
    /// Step 1: epochs over the demonstration pairs.
    pub epochs: usize,
    pub batch_size: usize,
    /// Step 1: Adam learning rate (beta1 = 0.5).
    pub learning_rate: f64,
    /// Step 2: environment steps of interaction.
    pub remap_env_steps: usize,
    pub remap_batch_size: usize,
    pub remap_learning_rate: f64,
    /// Step 2: share of random actions while interacting.
    pub exploration: f64,
    pub latent_distance: LatentDistance,
    /// Step 2: greedy evaluation every this many environment steps (never counted).
    pub eval_every: usize,
    pub eval_episodes: usize,
}

impl Default for IlpoConfig {
    fn default() -> Self {
        Self {
            num_latents: None,
            epochs: 10,
            batch_size: 32,
            learning_rate: 2e-4,
            remap_env_steps: 1000,
            remap_batch_size: 32,
            remap_learning_rate: 2e-3,
            exploration: 0.2,
            latent_distance: LatentDistance::State,
            eval_every: 50,
            eval_episodes: 10,
        }
    }
}

/// How a trained latent policy network uses its latents on demonstration transitions: the share
/// each latent has as the closest prediction (eq. 43) and as the prior's choice. One latent with
/// (nearly) all of both is mode collapse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LatentUsage {
    pub closest: Vec<f64>,
    pub prior: Vec<f64>,
}

/// [`LatentUsage`] over every transition of `demos` (vector states).
pub fn latent_usage(
    latent: &LatentPolicyNetwork,
    demos: &crate::data::Demonstrations,
    device: &Device,
) -> LatentUsage {
    let device = device.clone().inner();
    let latent = latent.valid();
    let z = latent.num_latents();
    let (mut closest, mut prior) = (vec![0usize; z], vec![0usize; z]);
    let pairs: Vec<_> = demos.pairs().collect();
    for chunk in pairs.chunks(4096) {
        let states =
            stack(chunk.iter().map(|p| p.0), demos.space, &device).and_then(|b| b.into_vectors());
        let next =
            stack(chunk.iter().map(|p| p.1), demos.space, &device).and_then(|b| b.into_vectors());
        let (Some(states), Some(next)) = (states, next) else {
            continue;
        };
        for k in latent
            .closest_latent(states.clone(), next, false)
            .into_data()
            .iter::<i64>()
        {
            closest[k as usize] += 1;
        }
        for k in latent.greedy_latent(states).into_data().iter::<i64>() {
            prior[k as usize] += 1;
        }
    }
    let share = |counts: Vec<usize>| {
        let total = counts.iter().sum::<usize>().max(1) as f64;
        counts.into_iter().map(|c| c as f64 / total).collect()
    };
    LatentUsage {
        closest: share(closest),
        prior: share(prior),
    }
}

/// The ILPO agent: the latent policy picks a latent, the remapping network an action for it.
#[derive(Clone)]
pub struct IlpoPolicy {
    pub latent: LatentPolicyNetwork,
    pub remap: ActionRemapNetwork,
    space: ObservationSpace,
    device: Device,
}

impl IlpoPolicy {
    /// Inference copies of both networks on `device` (no autodiff).
    pub fn new(
        latent: &LatentPolicyNetwork,
        remap: &ActionRemapNetwork,
        space: ObservationSpace,
        device: &Device,
    ) -> Self {
        let device = device.clone().inner();
        Self {
            latent: latent.valid(),
            remap: remap.valid(),
            space,
            device,
        }
    }

    /// The latent the prior picks for each state, and the action the remapping gives it.
    pub fn latents_and_actions(&self, observations: &[&Observation]) -> (Vec<usize>, Vec<usize>) {
        let states = stack(observations.iter().copied(), self.space, &self.device)
            .and_then(|b| b.into_vectors())
            .expect("ILPO here takes vector states of the environment's space");
        let latents = self.latent.greedy_latent(states.clone());
        let chosen = latents
            .clone()
            .into_data()
            .iter::<i64>()
            .map(|z| z as usize)
            .collect();
        (chosen, argmax_rows(self.remap.forward(states, latents)))
    }
}

impl Policy for IlpoPolicy {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        self.latents_and_actions(observations).1
    }
}
