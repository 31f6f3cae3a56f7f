//! A user's own CDPR data: goal pictures from any domain, each showing a named goal, and agent
//! state pictures, each satisfying a set of those goals. It stands where the rooms mazes and the
//! goal banks stand in the built-in experiment.

use crate::{Error, Result};
use image::RgbImage;
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;
use std::collections::{BTreeMap, BTreeSet};

/// Goal pictures by goal id, and state pictures with the goals each satisfies. All goal
/// pictures have one size and all state pictures one size; the two sizes may differ.
#[derive(Debug, Clone, PartialEq)]
pub struct UserGoalData {
    /// Goal ids in name order; a goal's index is its place here.
    ids: Vec<String>,
    /// The pictures of each goal, by index.
    goals: Vec<Vec<RgbImage>>,
    states: Vec<RgbImage>,
    /// The indices of the goals each state satisfies, ascending.
    satisfies: Vec<Vec<usize>>,
}

/// Disjoint parts of one [`UserGoalData`]: training pairs come from `train`, the Learner's
/// validation loss from `validation`, and the reported score from `test`.
#[derive(Debug, Clone)]
pub struct UserGoalSplits {
    pub train: UserGoalData,
    pub validation: UserGoalData,
    pub test: UserGoalData,
}

/// `(height, width)` of a picture.
fn size_of(picture: &RgbImage) -> (usize, usize) {
    (picture.height() as usize, picture.width() as usize)
}

/// An error unless every picture has the first one's size; `what(i)` names picture `i`.
fn one_size<'a>(
    pictures: impl IntoIterator<Item = &'a RgbImage>,
    what: &dyn Fn(usize) -> String,
) -> Result<()> {
    let mut first = None;
    for (i, picture) in pictures.into_iter().enumerate() {
        let (height, width) = size_of(picture);
        match first {
            None => first = Some((height, width)),
            Some((h, w)) if (h, w) != (height, width) => {
                return Err(Error::Config(format!(
                    "{} is {width}x{height} pixels but {} is {w}x{h}",
                    what(i),
                    what(0)
                )));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

impl UserGoalData {
    /// The data from `(goal id, picture)` pairs and `(picture, ids of the goals it satisfies)`
    /// pairs; a state may satisfy no goal. An error for fewer than two goal ids, no states, a
    /// picture of another size than the rest of its kind, or a state naming an unknown goal.
    pub fn new(
        goals: Vec<(String, RgbImage)>,
        states: Vec<(RgbImage, BTreeSet<String>)>,
    ) -> Result<Self> {
        let mut by_id: BTreeMap<String, Vec<RgbImage>> = BTreeMap::new();
        for (id, picture) in goals {
            by_id.entry(id).or_default().push(picture);
        }
        if by_id.len() < 2 {
            return Err(Error::Config(format!(
                "CDPR needs goal pictures of at least two goals to rank one above another, got {}",
                by_id.len()
            )));
        }
        if states.is_empty() {
            return Err(Error::Config("CDPR needs state pictures, got none".into()));
        }
        let ids: Vec<String> = by_id.keys().cloned().collect();
        let index: BTreeMap<&str, usize> = ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.as_str(), i))
            .collect();
        let satisfies = states
            .iter()
            .enumerate()
            .map(|(k, (_, names))| {
                names
                    .iter()
                    .map(|name| {
                        index.get(name.as_str()).copied().ok_or_else(|| {
                            Error::Config(format!(
                                "state {k} satisfies goal {name:?}, which has no goal pictures; \
                                 the goals are {}",
                                ids.join(", ")
                            ))
                        })
                    })
                    .collect::<Result<Vec<usize>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        let data = Self {
            goals: by_id.into_values().collect(),
            ids,
            states: states.into_iter().map(|(picture, _)| picture).collect(),
            satisfies,
        };
        let pictures: Vec<(usize, usize)> = data
            .goals
            .iter()
            .enumerate()
            .flat_map(|(g, pictures)| (0..pictures.len()).map(move |k| (g, k)))
            .collect();
        one_size(pictures.iter().map(|&(g, k)| &data.goals[g][k]), &|i| {
            let (g, k) = pictures[i];
            format!("goal picture {k} of {:?}", data.ids[g])
        })?;
        one_size(&data.states, &|k| format!("state picture {k}"))?;
        Ok(data)
    }

    /// The goal ids, in name order.
    pub fn goal_ids(&self) -> &[String] {
        &self.ids
    }

    /// The pictures of goal `goal` (an index into [`UserGoalData::goal_ids`]).
    pub fn goal_pictures(&self, goal: usize) -> &[RgbImage] {
        &self.goals[goal]
    }

    pub fn states(&self) -> &[RgbImage] {
        &self.states
    }

    /// Whether state `state` satisfies goal `goal`.
    pub fn satisfies(&self, state: usize, goal: usize) -> bool {
        self.satisfies[state].binary_search(&goal).is_ok()
    }

    /// The indices of the goals state `state` satisfies, ascending.
    pub fn goals_of(&self, state: usize) -> &[usize] {
        &self.satisfies[state]
    }

    /// `(height, width)` of the goal pictures.
    pub fn goal_size(&self) -> (usize, usize) {
        size_of(&self.goals[0][0])
    }

    /// `(height, width)` of the state pictures.
    pub fn state_size(&self) -> (usize, usize) {
        size_of(&self.states[0])
    }

    /// Goal pictures of every goal.
    pub fn goal_picture_count(&self) -> usize {
        self.goals.iter().map(Vec::len).sum()
    }

    /// Three disjoint parts, drawn with `seed`: about `validation` and `test` of each goal's
    /// pictures, and of the states that satisfy each set of goals, in the two held-out parts
    /// (each goal keeps one picture in every part), the rest in `train`. An error naming the
    /// goal when one has fewer than three pictures, or for shares outside [0, 1) that leave
    /// training nothing.
    pub fn split(&self, validation: f64, test: f64, seed: u64) -> Result<UserGoalSplits> {
        let shares_fit = [validation, test].iter().all(|s| (0.0..1.0).contains(s));
        if !(shares_fit && validation + test < 1.0 && validation > 0.0 && test > 0.0) {
            return Err(Error::Config(format!(
                "held-out shares must be positive and leave data to train on, got validation \
                 {validation} and test {test}"
            )));
        }
        let mut rng = StdRng::seed_from_u64(seed);
        // Parts 0 (train), 1 (validation) and 2 (test) of `n` shuffled items; `keep_one` gives
        // every part at least one.
        let mut parts = |n: usize, keep_one: bool| -> Vec<u8> {
            let held = |share: f64| {
                let count = (share * n as f64).round() as usize;
                if keep_one { count.max(1) } else { count }
            };
            let (v, t) = (held(validation), held(test));
            let mut labels: Vec<u8> = (0..n)
                .map(|i| match i {
                    i if i < t => 2,
                    i if i < t + v => 1,
                    _ => 0,
                })
                .collect();
            labels.shuffle(&mut rng);
            labels
        };
        let mut goals: [Vec<(String, RgbImage)>; 3] = Default::default();
        for (id, pictures) in self.ids.iter().zip(&self.goals) {
            if pictures.len() < 3 {
                return Err(Error::Config(format!(
                    "goal {id:?} has {} pictures; training, validation and test need one each",
                    pictures.len()
                )));
            }
            for (picture, part) in pictures.iter().zip(parts(pictures.len(), true)) {
                goals[usize::from(part)].push((id.clone(), picture.clone()));
            }
        }
        let mut by_goals: BTreeMap<&[usize], Vec<usize>> = BTreeMap::new();
        for (k, satisfied) in self.satisfies.iter().enumerate() {
            by_goals.entry(satisfied).or_default().push(k);
        }
        let mut states: [Vec<(RgbImage, BTreeSet<String>)>; 3] = Default::default();
        for (satisfied, members) in by_goals {
            let names: BTreeSet<String> = satisfied.iter().map(|&g| self.ids[g].clone()).collect();
            for (&k, part) in members.iter().zip(parts(members.len(), false)) {
                states[usize::from(part)].push((self.states[k].clone(), names.clone()));
            }
        }
        let [train, validation, test] = [0, 1, 2].map(|part| {
            Self::new(
                std::mem::take(&mut goals[part]),
                std::mem::take(&mut states[part]),
            )
        });
        Ok(UserGoalSplits {
            train: train?,
            validation: validation?,
            test: test?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    fn picture(side: u32, shade: u8) -> RgbImage {
        RgbImage::from_pixel(side, side, Rgb([shade, 0, 0]))
    }

    fn names(ids: &[&str]) -> BTreeSet<String> {
        ids.iter().map(|id| id.to_string()).collect()
    }

    /// Goals `a` and `b` with `per_goal` pictures each, 8-pixel states that satisfy `a`, `b`
    /// or nothing in turn.
    fn data(per_goal: usize, states: usize) -> UserGoalData {
        let goals = (0..per_goal)
            .flat_map(|k| [("a", k), ("b", k)])
            .map(|(id, k)| (id.to_string(), picture(4, k as u8)))
            .collect();
        let states = (0..states)
            .map(|k| (picture(8, k as u8), names([&["a"], &["b"], &[][..]][k % 3])))
            .collect();
        UserGoalData::new(goals, states).unwrap()
    }

    #[test]
    fn goals_are_indexed_by_name_and_states_know_their_goals() {
        let data = data(2, 6);
        assert_eq!(data.goal_ids(), ["a", "b"]);
        assert_eq!(data.goal_pictures(1).len(), 2);
        assert_eq!((data.goal_size(), data.state_size()), ((4, 4), (8, 8)));
        assert!(data.satisfies(0, 0) && !data.satisfies(0, 1));
        assert!(data.goals_of(2).is_empty());
        assert_eq!(data.goal_picture_count(), 4);
    }

    #[test]
    fn bad_data_is_an_error_that_names_the_problem() {
        let one_goal = vec![("a".to_string(), picture(4, 0))];
        let err = UserGoalData::new(one_goal, vec![(picture(8, 0), names(&["a"]))]);
        assert!(err.unwrap_err().to_string().contains("at least two goals"));

        let goals = || vec![("a".into(), picture(4, 0)), ("b".into(), picture(4, 1))];
        let err = UserGoalData::new(goals(), vec![(picture(8, 0), names(&["c"]))]);
        let err = err.unwrap_err().to_string();
        assert!(err.contains("\"c\"") && err.contains("a, b"), "{err}");

        let states = vec![(picture(8, 0), names(&[])), (picture(6, 0), names(&[]))];
        let err = UserGoalData::new(goals(), states).unwrap_err().to_string();
        assert!(err.contains("state picture 1 is 6x6"), "{err}");

        let mut mixed = goals();
        mixed.push(("b".into(), picture(5, 0)));
        let err = UserGoalData::new(mixed, vec![(picture(8, 0), names(&[]))]);
        let err = err.unwrap_err().to_string();
        assert!(err.contains("goal picture 1 of \"b\" is 5x5"), "{err}");

        assert!(UserGoalData::new(goals(), vec![]).is_err());
    }

    #[test]
    fn splits_are_disjoint_keep_every_goal_and_follow_the_shares() {
        let data = data(10, 60);
        let splits = data.split(0.1, 0.2, 3).unwrap();
        let parts = [&splits.train, &splits.validation, &splits.test];
        for part in parts {
            assert_eq!(part.goal_ids(), data.goal_ids());
        }
        let counts = parts.map(|p| (p.goal_picture_count(), p.states().len()));
        assert_eq!(counts, [(14, 42), (2, 6), (4, 12)]);
        // Every state and goal picture is in exactly one part (the shades tell them apart).
        let mut shades: Vec<u8> = parts
            .iter()
            .flat_map(|p| p.states().iter().map(|s| s.get_pixel(0, 0)[0]))
            .collect();
        shades.sort();
        assert_eq!(shades, (0..60).collect::<Vec<u8>>());
        // Each state keeps its goals: shade k satisfies `a`, `b` or nothing as k % 3 says.
        for part in parts {
            for (k, state) in part.states().iter().enumerate() {
                let shade = usize::from(state.get_pixel(0, 0)[0]);
                let expected: &[usize] = [&[0][..], &[1], &[]][shade % 3];
                assert_eq!(part.goals_of(k), expected);
            }
        }
        assert_eq!(data.split(0.1, 0.2, 3).unwrap().test, splits.test);
    }

    #[test]
    fn a_split_needs_three_pictures_a_goal_and_sensible_shares() {
        let err = data(2, 6).split(0.1, 0.2, 0).unwrap_err().to_string();
        assert!(err.contains("\"a\" has 2 pictures"), "{err}");
        for (validation, test) in [(0.0, 0.2), (0.5, 0.5), (-0.1, 0.2)] {
            assert!(data(3, 6).split(validation, test, 0).is_err());
        }
    }
}
