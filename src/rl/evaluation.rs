//! Evaluation: whole episodes on fresh environments, never counted as training interaction;
//! greedy, or with a share of random actions where a protocol asks for it.

use crate::rl::policy::{EpsilonGreedy, Policy};
use crate::stats::statistics::{mean, std};
use crate::train::seeding::SeedStream;
use perceptual_goals_envs::{Env, Observation};
use rand::SeedableRng;
use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};

/// Returns of a set of evaluation episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalStats {
    pub returns: Vec<f64>,
    pub lengths: Vec<usize>,
}

impl EvalStats {
    pub fn mean(&self) -> f64 {
        mean(&self.returns)
    }

    /// Population standard deviation of the returns.
    pub fn std(&self) -> f64 {
        std(&self.returns)
    }

    pub fn episodes(&self) -> usize {
        self.returns.len()
    }
}

/// One point of a learning curve: greedy returns after `env_steps` of training interaction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    pub env_steps: usize,
    pub eval_return_mean: f64,
    pub eval_return_std: f64,
}

impl CurvePoint {
    pub fn new(env_steps: usize, stats: &EvalStats) -> Self {
        Self {
            env_steps,
            eval_return_mean: stats.mean(),
            eval_return_std: stats.std(),
        }
    }
}

/// Seed of evaluation episode `episode` of a run seeded `base`.
fn eval_seed(base: u64, episode: usize) -> u64 {
    SeedStream::Evaluation.seed(base, episode as u64)
}

/// [`evaluate`] with a share `epsilon` of uniformly random actions (0 is greedy), drawn from
/// `seed`.
pub fn evaluate_exploring(
    make_env: &dyn Fn() -> Box<dyn Env>,
    policy: &mut dyn Policy,
    episodes: usize,
    seed: u64,
    epsilon: f64,
) -> EvalStats {
    if epsilon <= 0.0 {
        return evaluate(make_env, policy, episodes, seed);
    }
    let mut exploring = EpsilonGreedy {
        policy,
        epsilon: epsilon.min(1.0),
        num_actions: make_env().spec().num_actions(),
        rng: StdRng::seed_from_u64(eval_seed(seed, usize::MAX)),
    };
    evaluate(make_env, &mut exploring, episodes, seed)
}

/// Runs `episodes` episodes side by side (one batched policy call per step) until each ends by
/// termination or truncation. `make_env` builds one environment per episode.
pub fn evaluate(
    make_env: &dyn Fn() -> Box<dyn Env>,
    policy: &mut dyn Policy,
    episodes: usize,
    seed: u64,
) -> EvalStats {
    let mut envs: Vec<Box<dyn Env>> = (0..episodes).map(|_| make_env()).collect();
    let mut observations: Vec<Observation> = envs
        .iter_mut()
        .enumerate()
        .map(|(i, env)| env.reset(eval_seed(seed, i)))
        .collect();
    let mut returns = vec![0.0; episodes];
    let mut lengths = vec![0; episodes];
    let mut running: Vec<usize> = (0..episodes).collect();
    while !running.is_empty() {
        let batch: Vec<&Observation> = running.iter().map(|&i| &observations[i]).collect();
        let actions = policy.act(&batch);
        let mut still = Vec::with_capacity(running.len());
        for (&i, action) in running.iter().zip(actions) {
            let step = envs[i].step(action);
            returns[i] += step.reward;
            lengths[i] += 1;
            let done = step.done();
            observations[i] = step.observation;
            if !done {
                still.push(i);
            }
        }
        running = still;
    }
    EvalStats { returns, lengths }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::policy::RandomPolicy;
    use rand::SeedableRng;

    #[test]
    fn random_cartpole_returns_are_short_and_reproducible() {
        let make = || perceptual_goals_envs::make("cartpole").unwrap();
        let run = |s| {
            let mut policy = RandomPolicy {
                num_actions: 2,
                rng: rand::rngs::StdRng::seed_from_u64(s),
            };
            evaluate(&make, &mut policy, 10, 3)
        };
        let a = run(1);
        assert_eq!(a, run(1));
        assert_eq!(a.episodes(), 10);
        assert!(
            a.mean() > 8.0 && a.mean() < 60.0,
            "random CartPole mean {}",
            a.mean()
        );
        assert!(
            a.lengths
                .iter()
                .zip(&a.returns)
                .all(|(&l, &r)| l as f64 == r)
        );
    }
}
