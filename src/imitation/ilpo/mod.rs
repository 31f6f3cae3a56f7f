//! ILPO: imitating latent policies from observation (dissertation ch. 7).
//!
//! Step 1 learns, offline and from observations only, a latent forward model and a latent
//! policy ([`train_latent_policy`]). Step 2 spends a few environment steps learning which real
//! action causes each latent transition ([`remap_actions`]). The agent then acts with
//! `a = argmax_a pi_xi(a | z*, s)`, `z* = argmax_z pi(z|s)`.

mod latent_training;
mod latent_usage;
mod remap_checkpoint;
mod remap_lockstep;
mod remapping;

pub use latent_training::train_latent_policy;
pub use latent_usage::{LatentUsage, latent_usage};
pub use perceptual_goals_models::LatentDistance;
pub use remap_checkpoint::RemapCheckpoint;
pub use remap_lockstep::remap_actions_lockstep;
pub use remapping::{RemapOutcome, RemapSession, remap_actions, remap_actions_in};

use crate::rl::observations::stack;
use crate::rl::policy::{Policy, argmax_rows};
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::{
    ActionRemapNetwork, ActionRemapNetworkConfig, ConvEncoderConfig, LatentPolicyNetwork,
    LatentPolicyNetworkConfig, ObservationBatch,
};
use serde::{Deserialize, Serialize};

/// A.4.2's convolutional embedding for pictures of `space`, or `None` for vector states; an
/// error for pictures its stride-2 layers do not halve evenly.
fn image_encoder(space: ObservationSpace) -> Result<Option<ConvEncoderConfig>> {
    let ObservationSpace::Image {
        height,
        width,
        channels,
    } = space
    else {
        return Ok(None);
    };
    let encoder = ConvEncoderConfig::ilpo(channels, height, width);
    encoder
        .output_side()
        .map_err(|reason| Error::Config(format!("image ILPO: {reason}")))?;
    Ok(Some(encoder))
}

/// The latent policy network for observations of `space`: A.4.1.1's for vectors, A.4.2.1's
/// for pictures.
fn latent_network_config(
    space: ObservationSpace,
    num_latents: usize,
) -> Result<LatentPolicyNetworkConfig> {
    if num_latents == 0 {
        return Err(Error::Config(
            "ILPO needs at least one latent action (num_latents = 0)".into(),
        ));
    }
    Ok(match image_encoder(space)? {
        Some(encoder) => LatentPolicyNetworkConfig::image(encoder, num_latents),
        None => LatentPolicyNetworkConfig::new(space.len(), num_latents),
    })
}

/// The latent policy network step 1 trains with `config` on observations of `space`, for an
/// environment of `num_actions` actions (the default |Z|); the same network loads a saved one.
pub fn latent_network(
    space: ObservationSpace,
    num_actions: usize,
    config: &IlpoConfig,
) -> Result<LatentPolicyNetworkConfig> {
    latent_network_config(space, config.num_latents.unwrap_or(num_actions))
}

/// The action remapping network for observations of `space` (A.4.1.1 or A.4.2.1).
fn remap_network_config(
    space: ObservationSpace,
    num_latents: usize,
    num_actions: usize,
    config: &IlpoConfig,
) -> Result<ActionRemapNetworkConfig> {
    let network = match image_encoder(space)? {
        Some(encoder) => ActionRemapNetworkConfig::image(encoder, num_latents, num_actions),
        None => ActionRemapNetworkConfig::new(space.len(), num_latents, num_actions),
    };
    Ok(network.with_activate_second_hidden(config.remap_second_hidden_activation))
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
    /// Step 1: share of the demonstration episodes (the last ones) held out to log a
    /// validation loss. At 0 every transition trains, as in the dissertation's code, and the
    /// loss is logged on every tenth training transition.
    #[serde(default = "default_validation_share")]
    pub validation_share: f64,
    /// Step 2: environment steps of interaction.
    pub remap_env_steps: usize,
    pub remap_batch_size: usize,
    pub remap_learning_rate: f64,
    /// Step 2: share of random actions while interacting.
    pub exploration: f64,
    /// Step 2: weight each transition in eq. 45 by `1 / p(a | s)` of the policy that took it,
    /// so that the remapping learns which action causes a latent as if every action had been
    /// equally likely. Unweighted, the acting policy's own choices fill the data: where several
    /// actions look like the same latent (on the platformer, no-op, jump and down all look most
    /// like "right"), the remapping learns whichever it happened to play first, and keeps
    /// playing it.
    #[serde(default)]
    pub remap_importance_weights: bool,
    /// Share of random actions in evaluations (0: greedy; A.4.2 takes 0.1 on the platformer).
    pub eval_exploration: f64,
    pub latent_distance: LatentDistance,
    /// Step 2: greedy evaluation every this many environment steps (never counted).
    pub eval_every: usize,
    pub eval_episodes: usize,
    /// Step 2: start a new training episode after every evaluation. The dissertation's code
    /// evaluated on its training environment and then reset it, so none of its training
    /// episodes was longer than `eval_every` steps.
    #[serde(default)]
    pub reset_after_eval: bool,
    /// Step 2: evaluate every point from start states of its own, as the dissertation's code
    /// did (one fresh episode per point), instead of the same `eval_episodes` starts at every
    /// point of a run.
    #[serde(default)]
    pub eval_fresh_starts: bool,
    /// The remapping network's leaky ReLU after its second hidden layer: the dissertation's
    /// code has it, A.4.1.1's text ("FC_64 -> lrelu -> FC_32 -> FC_|A|") does not.
    #[serde(default)]
    pub remap_second_hidden_activation: bool,
}

fn default_validation_share() -> f64 {
    0.1
}

impl Default for IlpoConfig {
    fn default() -> Self {
        Self {
            num_latents: None,
            epochs: 10,
            batch_size: 32,
            learning_rate: 2e-4,
            validation_share: default_validation_share(),
            remap_env_steps: 1000,
            remap_batch_size: 32,
            remap_learning_rate: 2e-3,
            exploration: 0.2,
            remap_importance_weights: false,
            eval_exploration: 0.0,
            latent_distance: LatentDistance::State,
            eval_every: 50,
            eval_episodes: 10,
            reset_after_eval: false,
            eval_fresh_starts: false,
            remap_second_hidden_activation: false,
        }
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
            .map(ObservationBatch::flatten)
            .expect("observations of the space ILPO was trained on");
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
