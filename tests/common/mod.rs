//! Helpers shared by the integration tests.

use perceptual_goals::envs::Observation;
use perceptual_goals::policy::Policy;

/// A hand-written CartPole controller: push towards where the pole is falling.
pub struct Balancer;

impl Policy for Balancer {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        observations
            .iter()
            .map(|o| {
                let s = o.as_vector().unwrap();
                usize::from(s[2] + 0.5 * s[3] > 0.0)
            })
            .collect()
    }
}
