//! Records demonstrations by running a policy in an environment.

use super::{Demonstrations, Episode};
use crate::Result;
use crate::rl::policy::{Policy, check_random_action_shares, epsilon_greedy_action};
use crate::train::seeding::SeedStream;
use perceptual_goals_envs::Env;
use rand::SeedableRng;
use rand::rngs::StdRng;
use std::path::PathBuf;

/// Runs `policy` for `episodes` episodes (or until at least `min_transitions` transitions, if
/// that comes later), taking a uniformly random action instead with probability
/// `random_action_share` (0.25 reproduces the ILPO paper's noisy expert). The actions actually
/// taken are kept beside the observations; the returns are the environment's.
pub fn record_demonstrations(
    env: &mut dyn Env,
    policy: &mut dyn Policy,
    episodes: usize,
    min_transitions: usize,
    random_action_share: f64,
    seed: u64,
) -> Result<Demonstrations> {
    check_random_action_shares(
        "demonstration recording",
        &[("share of random actions", random_action_share)],
    )?;
    let num_actions = env.spec().num_actions();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut recorded = Vec::new();
    let mut transitions = 0;
    while recorded.len() < episodes || transitions < min_transitions {
        let mut observation =
            env.reset(SeedStream::Demonstration.seed(seed, recorded.len() as u64));
        let mut observations = vec![observation.clone()];
        let mut actions = Vec::new();
        let mut episode_return = 0.0;
        loop {
            let action = epsilon_greedy_action(&mut rng, random_action_share, num_actions, || {
                policy.act(&[&observation])[0]
            });
            let step = env.step(action);
            episode_return += step.reward;
            actions.push(action);
            observations.push(step.observation.clone());
            observation = step.observation;
            if step.terminated || step.truncated {
                break;
            }
        }
        transitions += actions.len();
        recorded.push(Episode {
            observations,
            actions: Some(actions),
            episode_return: Some(episode_return),
        });
    }
    Demonstrations::new(recorded, Some(env.spec().name), &|i| {
        PathBuf::from(format!("episode {i}"))
    })
}
