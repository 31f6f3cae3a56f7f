//! The environments of a lockstep run: one per seed, all the same vector-observation task.

use crate::{Error, Result};
use perceptual_goals_envs::{Env, EnvSpec, ObservationSpace};

/// The spec and state width shared by `envs`, one per seed of `seeds` seeds, for `method`'s
/// errors ("lockstep BCO"); refused when there are none, when the counts differ, when the
/// environments differ, or when they observe pictures (the ensembles have no convolutional
/// encoder).
pub(super) fn shared_vector_spec(
    envs: &[Box<dyn Env>],
    seeds: usize,
    method: &str,
) -> Result<(EnvSpec, usize)> {
    let Some(first) = envs.first() else {
        return Err(Error::Config(format!("{method} needs at least one seed")));
    };
    if envs.len() != seeds {
        return Err(Error::Config(format!(
            "{method} got {} environments for {seeds} seeds",
            envs.len()
        )));
    }
    let spec = first.spec();
    if let Some(other) = envs.iter().find(|env| env.spec() != spec) {
        return Err(Error::Config(format!(
            "{method} runs one environment, but got {} beside {}",
            other.spec().name,
            spec.name
        )));
    }
    let ObservationSpace::Vector { dim } = spec.observation else {
        return Err(Error::Config(format!(
            "{method} needs vector observations, but {} observes {:?}",
            spec.name, spec.observation
        )));
    };
    Ok((spec, dim))
}
