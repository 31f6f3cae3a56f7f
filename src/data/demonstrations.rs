//! Episodes of observations, validated on construction.

use crate::{Error, Result};
use perceptual_goals_envs::{Observation, ObservationSpace};
use std::path::PathBuf;

/// One demonstrated episode: `T + 1` observations and, when known, the `T` actions between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub observations: Vec<Observation>,
    /// Only behavioural cloning reads these; imitation from observation never does.
    pub actions: Option<Vec<usize>>,
    /// The episode's return under the task reward, when it was recorded from an environment.
    pub episode_return: Option<f64>,
}

impl Episode {
    pub fn transitions(&self) -> usize {
        self.observations.len().saturating_sub(1)
    }
}

/// A set of episodes of one observation space.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstrations {
    pub space: ObservationSpace,
    pub episodes: Vec<Episode>,
    /// The environment they come from, when known.
    pub env: Option<String>,
}

impl Demonstrations {
    /// Checks that there is at least one episode, that every episode has a transition, that all
    /// observations share one space, and that actions (if any) match the transitions. `source`
    /// names each episode's file in errors.
    pub fn new(
        episodes: Vec<Episode>,
        env: Option<String>,
        source: &dyn Fn(usize) -> PathBuf,
    ) -> Result<Self> {
        let Some(first) = episodes.first().and_then(|e| e.observations.first()) else {
            return Err(Error::data(
                source(0),
                "no demonstrations: the first episode is empty",
            ));
        };
        let space = first.space();
        if space.is_empty() {
            return Err(Error::data(source(0), "observations are empty"));
        }
        for (i, episode) in episodes.iter().enumerate() {
            if episode.observations.len() < 2 {
                return Err(Error::data(
                    source(i),
                    format!(
                        "episode {i} has {} observation(s); an episode needs at least 2 (one transition)",
                        episode.observations.len()
                    ),
                ));
            }
            if let Some(bad) = episode.observations.iter().position(|o| o.space() != space) {
                return Err(Error::data(
                    source(i),
                    format!(
                        "observation {bad} of episode {i} is {:?}, the demonstrations are {space:?}",
                        episode.observations[bad].space()
                    ),
                ));
            }
            if let Some(actions) = &episode.actions
                && actions.len() != episode.transitions()
            {
                return Err(Error::data(
                    source(i),
                    format!(
                        "episode {i} has {} actions for {} transitions",
                        actions.len(),
                        episode.transitions()
                    ),
                ));
            }
        }
        Ok(Self {
            space,
            episodes,
            env,
        })
    }

    pub fn transitions(&self) -> usize {
        self.episodes.iter().map(Episode::transitions).sum()
    }

    /// Mean return of the episodes that carry one.
    pub fn mean_return(&self) -> Option<f64> {
        let returns: Vec<f64> = self
            .episodes
            .iter()
            .filter_map(|e| e.episode_return)
            .collect();
        (!returns.is_empty()).then(|| returns.iter().sum::<f64>() / returns.len() as f64)
    }

    /// The same episodes without their actions: what imitation from observation may see.
    pub fn without_actions(&self) -> Self {
        Self {
            episodes: self
                .episodes
                .iter()
                .map(|e| Episode {
                    actions: None,
                    ..e.clone()
                })
                .collect(),
            space: self.space,
            env: self.env.clone(),
        }
    }

    /// Every `(s, s')` pair, episode by episode.
    pub fn pairs(&self) -> impl Iterator<Item = (&Observation, &Observation)> {
        self.episodes
            .iter()
            .flat_map(|e| e.observations.windows(2).map(|w| (&w[0], &w[1])))
    }

    /// Every `(s, a)` pair; an error if some episode has no actions.
    pub fn state_actions(&self) -> Result<Vec<(&Observation, usize)>> {
        let mut pairs = Vec::with_capacity(self.transitions());
        for (i, episode) in self.episodes.iter().enumerate() {
            let actions = episode.actions.as_ref().ok_or_else(|| {
                Error::Config(format!(
                    "episode {i} of the demonstrations has no actions (BC needs them)"
                ))
            })?;
            pairs.extend(episode.observations.iter().zip(actions.iter().copied()));
        }
        Ok(pairs)
    }

    /// Fails unless the observations fit `space` (e.g. the environment's).
    pub fn check_space(&self, space: ObservationSpace, env: &str) -> Result<()> {
        if self.space != space {
            return Err(Error::Config(format!(
                "the demonstrations hold {:?} observations but {env} has {space:?}",
                self.space
            )));
        }
        Ok(())
    }

    /// Splits off the last `share` of episodes (at least one when there are two or more), e.g.
    /// for validation.
    pub fn split_episodes(&self, share: f64) -> (Vec<&Episode>, Vec<&Episode>) {
        let n = self.episodes.len();
        let held =
            ((n as f64 * share).round() as usize).clamp(usize::from(n > 1), n.saturating_sub(1));
        let (a, b) = self.episodes.split_at(n - held);
        (a.iter().collect(), b.iter().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(values: &[f32], actions: Option<Vec<usize>>) -> Episode {
        Episode {
            observations: values
                .iter()
                .map(|&v| Observation::Vector(vec![v, v]))
                .collect(),
            actions,
            episode_return: None,
        }
    }

    fn source(i: usize) -> PathBuf {
        PathBuf::from(format!("ep{i}.npy"))
    }

    #[test]
    fn counts_pairs_and_state_actions() {
        let demos = Demonstrations::new(
            vec![
                episode(&[0.0, 1.0, 2.0], Some(vec![1, 0])),
                episode(&[5.0, 6.0], Some(vec![1])),
            ],
            None,
            &source,
        )
        .unwrap();
        assert_eq!(demos.transitions(), 3);
        assert_eq!(demos.pairs().count(), 3);
        assert_eq!(
            demos
                .state_actions()
                .unwrap()
                .iter()
                .map(|p| p.1)
                .collect::<Vec<_>>(),
            vec![1, 0, 1]
        );
    }

    #[test]
    fn names_the_file_of_a_bad_episode() {
        let err = Demonstrations::new(
            vec![episode(&[0.0, 1.0], None), episode(&[3.0], None)],
            None,
            &source,
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("ep1.npy") && err.contains("at least 2"),
            "{err}"
        );
        let err = Demonstrations::new(vec![], None, &source)
            .unwrap_err()
            .to_string();
        assert!(err.contains("no demonstrations"), "{err}");
        let err = Demonstrations::new(vec![episode(&[0.0, 1.0], Some(vec![]))], None, &source)
            .unwrap_err()
            .to_string();
        assert!(err.contains("0 actions for 1 transitions"), "{err}");
        let mixed = Episode {
            observations: vec![
                Observation::Vector(vec![0.0]),
                Observation::Vector(vec![0.0, 1.0]),
            ],
            actions: None,
            episode_return: None,
        };
        let err = Demonstrations::new(vec![mixed], None, &source)
            .unwrap_err()
            .to_string();
        assert!(err.contains("observation 1 of episode 0"), "{err}");
    }
}
