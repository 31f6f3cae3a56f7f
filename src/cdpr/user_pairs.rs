//! Eq. 29's training pairs from a user's data. Pair `i` is a state that satisfies goal `g` and a
//! picture of `g`; pair `j` stands for any other goal: a state that does not satisfy `g`, and a
//! picture of a goal that state `i` does not satisfy. Goals are drawn uniformly, so a goal with
//! few states is learned as well as one with many.

use super::UserGoalData;
use super::training::PairSource;
use crate::rl::observations::rgb_batch;
use crate::{Error, Result};
use burn::data::dataloader::batcher::Batcher;
use burn::prelude::*;
use perceptual_goals_models::GoalPairs;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

/// One row of a batch: each pair's state and (goal, picture of it).
#[derive(Debug, Clone)]
pub(super) struct UserPair {
    state_i: usize,
    goal_i: (usize, usize),
    state_j: usize,
    goal_j: (usize, usize),
}

/// A user's data as a pair source, with the states each goal's pairs draw from.
#[derive(Clone)]
pub(super) struct UserPairs {
    data: Arc<UserGoalData>,
    /// Per goal, the states that satisfy it and leave another goal unsatisfied (pair `i`'s).
    satisfying: Arc<Vec<Vec<usize>>>,
    /// Per goal, the states that do not satisfy it (pair `j`'s).
    others: Arc<Vec<Vec<usize>>>,
}

impl UserPairs {
    /// An error naming the goal and `part` (the data's role, e.g. "training") when a goal has no
    /// state to be pair `i` or none to be pair `j`.
    pub fn new(data: UserGoalData, part: &str) -> Result<Self> {
        let goals = data.goal_ids().len();
        let states = 0..data.states().len();
        let mut satisfying = Vec::with_capacity(goals);
        let mut others = Vec::with_capacity(goals);
        for (g, id) in data.goal_ids().iter().enumerate() {
            let mine: Vec<usize> = states
                .clone()
                .filter(|&k| data.satisfies(k, g) && data.goals_of(k).len() < goals)
                .collect();
            let theirs: Vec<usize> = states.clone().filter(|&k| !data.satisfies(k, g)).collect();
            if mine.is_empty() {
                return Err(Error::Config(format!(
                    "the {part} data has no state that satisfies goal {id:?} (and not every goal)"
                )));
            }
            if theirs.is_empty() {
                return Err(Error::Config(format!(
                    "in the {part} data every state satisfies goal {id:?}: none to rank below it"
                )));
            }
            satisfying.push(mine);
            others.push(theirs);
        }
        Ok(Self {
            data: Arc::new(data),
            satisfying: Arc::new(satisfying),
            others: Arc::new(others),
        })
    }
}

fn pick(items: &[usize], rng: &mut StdRng) -> usize {
    items[rng.random_range(0..items.len())]
}

impl PairSource<UserPair> for UserPairs {
    fn draw(&self, count: usize, seed: u64) -> Vec<UserPair> {
        let mut rng = StdRng::seed_from_u64(seed);
        let data = &self.data;
        let goals = data.goal_ids().len();
        let picture_of = |goal: usize, rng: &mut StdRng| {
            (goal, rng.random_range(0..data.goal_pictures(goal).len()))
        };
        (0..count)
            .map(|_| {
                let g = rng.random_range(0..goals);
                let state_i = pick(&self.satisfying[g], &mut rng);
                let unsatisfied: Vec<usize> = (0..goals)
                    .filter(|&h| !data.satisfies(state_i, h))
                    .collect();
                let goal_i = picture_of(g, &mut rng);
                let state_j = pick(&self.others[g], &mut rng);
                let goal_j = picture_of(pick(&unsatisfied, &mut rng), &mut rng);
                UserPair {
                    state_i,
                    goal_i,
                    state_j,
                    goal_j,
                }
            })
            .collect()
    }
}

impl Batcher<UserPair, GoalPairs> for UserPairs {
    fn batch(&self, items: Vec<UserPair>, device: &Device) -> GoalPairs {
        let states = |state_of: fn(&UserPair) -> usize| {
            let pictures = items.iter().map(|p| &self.data.states()[state_of(p)]);
            rgb_batch(pictures, device).expect("the data's states have one size")
        };
        let goals = |goal_of: fn(&UserPair) -> (usize, usize)| {
            let pictures = items.iter().map(|p| {
                let (goal, k) = goal_of(p);
                &self.data.goal_pictures(goal)[k]
            });
            rgb_batch(pictures, device).expect("the data's goal pictures have one size")
        };
        GoalPairs {
            states_i: states(|p| p.state_i),
            goals_i: goals(|p| p.goal_i),
            states_j: states(|p| p.state_j),
            goals_j: goals(|p| p.goal_j),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};
    use std::collections::BTreeSet;

    /// Goals `a`, `b`, `c`, two pictures each; states satisfying {a}, {a, b}, {b}, {c}, {}.
    fn data() -> UserGoalData {
        let goals = ["a", "b", "c"]
            .into_iter()
            .flat_map(|id| std::iter::repeat_n((id.to_string(), RgbImage::new(3, 3)), 2))
            .collect();
        let sets: [&[&str]; 5] = [&["a"], &["a", "b"], &["b"], &["c"], &[]];
        let states = sets
            .iter()
            .map(|set| {
                let names: BTreeSet<String> = set.iter().map(|s| s.to_string()).collect();
                (RgbImage::from_pixel(5, 5, Rgb([9, 9, 9])), names)
            })
            .collect();
        UserGoalData::new(goals, states).unwrap()
    }

    #[test]
    fn pair_i_satisfies_its_goal_and_pair_j_does_not_nor_is_goal_j_satisfied_by_state_i() {
        let source = UserPairs::new(data(), "training").unwrap();
        let data = &source.data;
        let rows = source.draw(500, 0);
        for row in &rows {
            let g = row.goal_i.0;
            assert!(data.satisfies(row.state_i, g));
            assert!(!data.satisfies(row.state_j, g));
            assert!(!data.satisfies(row.state_i, row.goal_j.0));
            assert!(row.goal_i.1 < 2 && row.goal_j.1 < 2);
        }
        for g in 0..3 {
            assert!(rows.iter().any(|r| r.goal_i.0 == g), "goal {g} is drawn");
        }
        let batch = source.batch(rows[..4].to_vec(), &crate::device::ndarray());
        assert_eq!(batch.states_j.dims(), [4, 3, 5, 5]);
        assert_eq!(batch.goals_i.dims(), [4, 3, 3, 3]);
    }

    #[test]
    fn a_goal_without_states_on_either_side_is_an_error_naming_it() {
        let goals = vec![
            ("a".to_string(), RgbImage::new(3, 3)),
            ("b".to_string(), RgbImage::new(3, 3)),
        ];
        let state = |set: &[&str]| {
            let names = set.iter().map(|s| s.to_string()).collect();
            (RgbImage::new(5, 5), names)
        };
        let only_a = UserGoalData::new(goals.clone(), vec![state(&["a"]), state(&[])]).unwrap();
        let err = UserPairs::new(only_a, "training")
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("training") && err.contains("satisfies goal \"b\""),
            "{err}"
        );
        let everywhere = UserGoalData::new(goals, vec![state(&["a", "b"]), state(&["a"])]);
        let err = UserPairs::new(everywhere.unwrap(), "validation")
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("every state satisfies goal \"a\""), "{err}");
    }
}
