//! How a trained latent policy network uses its latents on demonstration transitions.

use crate::data::Demonstrations;
use crate::rl::observations::stack;
use burn::prelude::*;
use burn::tensor::activation::softmax;
use perceptual_goals_models::{LatentDistance, LatentPolicyNetwork, ObservationBatch};
use serde::{Deserialize, Serialize};

/// The share each latent has as the closest prediction (eq. 43) and as the prior's choice, how
/// sure the prior is, and (for demonstrations with actions) how well the closest latent tells
/// the demonstrated actions apart. One latent with (nearly) all of both shares is mode collapse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LatentUsage {
    pub closest: Vec<f64>,
    pub prior: Vec<f64>,
    /// Mean over transitions of `max_z pi(z|s)`: 1/|Z| for a prior that has learnt nothing.
    pub mean_max_prior: f64,
    /// The share of transitions whose action is the one most often demonstrated with their
    /// closest latent: the accuracy of the best latent-to-action map step 2 could learn from
    /// these labels. `None` for demonstrations without actions.
    pub action_agreement: Option<f64>,
}

/// [`LatentUsage`] over every transition of `demos`.
pub fn latent_usage(
    latent: &LatentPolicyNetwork,
    demos: &Demonstrations,
    device: &Device,
) -> LatentUsage {
    let device = device.clone().inner();
    let latent = latent.valid();
    let z = latent.num_latents();
    let (mut closest, mut prior) = (vec![0usize; z], vec![0usize; z]);
    let mut max_prior_sum = 0.0f64;
    // `pairs[a][z]`: transitions of action a whose closest latent is z.
    let with_actions = demos.episodes.iter().all(|e| e.actions.is_some());
    let mut pairs: Vec<Vec<usize>> = Vec::new();
    let transitions: Vec<_> = demos
        .episodes
        .iter()
        .flat_map(|e| {
            let actions = e.actions.as_deref();
            e.observations
                .windows(2)
                .enumerate()
                .map(move |(t, w)| (&w[0], &w[1], actions.map(|a| a[t])))
        })
        .collect();
    let chunk_size = if demos.space.len() > 1024 { 64 } else { 4096 };
    for chunk in transitions.chunks(chunk_size) {
        let states =
            stack(chunk.iter().map(|p| p.0), demos.space, &device).map(ObservationBatch::flatten);
        let next =
            stack(chunk.iter().map(|p| p.1), demos.space, &device).map(ObservationBatch::flatten);
        let (Some(states), Some(next)) = (states, next) else {
            continue;
        };
        let labels = latent.closest_latent(states.clone(), next, LatentDistance::State);
        for (k, transition) in labels.into_data().iter::<i64>().zip(chunk) {
            closest[k as usize] += 1;
            if let (true, Some(action)) = (with_actions, transition.2) {
                if pairs.len() <= action {
                    pairs.resize(action + 1, vec![0; z]);
                }
                pairs[action][k as usize] += 1;
            }
        }
        let probabilities = softmax(latent.prior_logits(states), 1);
        let (max, chosen) = probabilities.max_dim_with_indices(1);
        max_prior_sum += max.sum().into_scalar::<f64>();
        for k in chosen.into_data().iter::<i64>() {
            prior[k as usize] += 1;
        }
    }
    let counted = closest.iter().sum::<usize>();
    let share = |counts: Vec<usize>| {
        let total = counts.iter().sum::<usize>().max(1) as f64;
        counts.into_iter().map(|c| c as f64 / total).collect()
    };
    let action_agreement = (with_actions && counted > 0).then(|| {
        let agreeing: usize = (0..z)
            .map(|k| pairs.iter().map(|row| row[k]).max().unwrap_or(0))
            .sum();
        agreeing as f64 / counted as f64
    });
    LatentUsage {
        closest: share(closest),
        prior: share(prior),
        mean_max_prior: max_prior_sum / counted.max(1) as f64,
        action_agreement,
    }
}
