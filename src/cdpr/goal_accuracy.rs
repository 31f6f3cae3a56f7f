//! `goal_accuracy`: `room_accuracy` for a user's own data. There the states of each room are the
//! candidates; here the states that satisfy each goal are. Scored on goal pictures and states the
//! CDPR never trained on.

use super::{Cdpr, UserGoalData};
use crate::rl::observations::rgb_batch;
use crate::{Error, Result};
use burn::prelude::*;
use image::RgbImage;
use serde::Serialize;

/// Pictures embedded per forward pass.
const CHUNK: usize = 256;

/// How well a CDPR tells held-out goals apart on held-out states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GoalAccuracy {
    /// The share of goal pictures for which the states that satisfy the pictured goal have a
    /// higher mean reward than those that satisfy any other goal.
    pub goal_accuracy: f64,
    /// `goal_accuracy` by chance: one over the goals scored.
    pub chance: f64,
    /// The mean over goal pictures of the share of (satisfying state, other state) pairs whose
    /// satisfying state has the higher reward, ties counting half: 0.5 by chance.
    pub ranking_accuracy: f64,
    /// Goals scored: those with a satisfying state and another state in the data.
    pub goals: usize,
    /// Goal pictures scored (those of the goals scored).
    pub goal_pictures: usize,
    pub states: usize,
}

/// `[n, embedding]` rows of `embed` over `pictures`, a chunk at a time, as host vectors.
fn embeddings(
    pictures: &[RgbImage],
    embed: impl Fn(Tensor<4>) -> Tensor<2>,
    device: &Device,
) -> Vec<Vec<f32>> {
    let mut rows = Vec::with_capacity(pictures.len());
    for chunk in pictures.chunks(CHUNK) {
        let batch = rgb_batch(chunk, device).expect("the data's pictures of a kind have one size");
        let embedded = embed(batch);
        let width = embedded.dims()[1];
        let values: Vec<f32> = embedded.into_data().iter().collect();
        rows.extend(values.chunks(width).map(<[f32]>::to_vec));
    }
    rows
}

/// Scores `cdpr` on `data`'s goal pictures and states (held out from its training); an error if
/// the sizes are not the CDPR's or fewer than two goals can be scored.
pub fn goal_accuracy(cdpr: &Cdpr, data: &UserGoalData, device: &Device) -> Result<GoalAccuracy> {
    let towers = cdpr.towers();
    let expected = [
        ("goal", data.goal_size(), towers.goal_tower_config()),
        ("state", data.state_size(), towers.tower_config()),
    ];
    for (kind, (height, width), config) in expected {
        if (height, width) != (config.height, config.width) {
            return Err(Error::Config(format!(
                "the {kind} pictures are {width}x{height} pixels; this CDPR takes {}x{}",
                config.width, config.height
            )));
        }
    }
    let states = embeddings(data.states(), |b| towers.embed_states(b), device);
    let rewards = (0..data.goal_ids().len())
        .map(|g| {
            embeddings(data.goal_pictures(g), |b| towers.embed_goals(b), device)
                .iter()
                .map(|goal| {
                    let dot = |s: &Vec<f32>| s.iter().zip(goal).map(|(a, b)| a * b).sum();
                    states.iter().map(dot).collect()
                })
                .collect()
        })
        .collect::<Vec<_>>();
    tally(data, &rewards)
}

/// The score of `rewards[g][k][s]`, the reward of state `s` for picture `k` of goal `g`.
fn tally(data: &UserGoalData, rewards: &[Vec<Vec<f32>>]) -> Result<GoalAccuracy> {
    let states = data.states().len();
    let scored: Vec<(usize, Vec<usize>)> = (0..data.goal_ids().len())
        .map(|g| (g, (0..states).filter(|&k| data.satisfies(k, g)).collect()))
        .filter(|(_, mine): &(usize, Vec<usize>)| !mine.is_empty() && mine.len() < states)
        .collect();
    if scored.len() < 2 {
        return Err(Error::Config(format!(
            "goal_accuracy needs two goals each satisfied by some states but not all; {} of the \
             {} goals are",
            scored.len(),
            data.goal_ids().len()
        )));
    }
    let (mut right, mut ranking, mut pictures) = (0usize, 0.0f64, 0usize);
    for (g, mine) in &scored {
        let others: Vec<usize> = (0..states).filter(|&k| !data.satisfies(k, *g)).collect();
        for reward in &rewards[*g] {
            let mean_over =
                |ks: &[usize]| ks.iter().map(|&k| reward[k]).sum::<f32>() / ks.len() as f32;
            let best = scored
                .iter()
                .map(|(h, theirs)| (*h, mean_over(theirs)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(h, _)| h);
            right += usize::from(best == Some(*g));
            let won: f64 = mine
                .iter()
                .flat_map(|&k| others.iter().map(move |&o| reward[k].total_cmp(&reward[o])))
                .map(|order| match order {
                    std::cmp::Ordering::Greater => 1.0,
                    std::cmp::Ordering::Equal => 0.5,
                    std::cmp::Ordering::Less => 0.0,
                })
                .sum();
            ranking += won / (mine.len() * others.len()) as f64;
            pictures += 1;
        }
    }
    Ok(GoalAccuracy {
        goal_accuracy: right as f64 / pictures as f64,
        chance: 1.0 / scored.len() as f64,
        ranking_accuracy: ranking / pictures as f64,
        goals: scored.len(),
        goal_pictures: pictures,
        states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::RgbImage;
    use std::collections::BTreeSet;

    /// Goals `a`, `b`, `c` (one picture each, `c` satisfied by no state) and four states:
    /// two satisfy `a`, one `b`, one nothing.
    fn data() -> UserGoalData {
        let goals = ["a", "b", "c"]
            .map(|id| (id.to_string(), RgbImage::new(2, 2)))
            .to_vec();
        let sets: [&[&str]; 4] = [&["a"], &["a"], &["b"], &[]];
        let states = sets
            .iter()
            .map(|set| {
                let names: BTreeSet<String> = set.iter().map(|s| s.to_string()).collect();
                (RgbImage::new(3, 3), names)
            })
            .collect();
        UserGoalData::new(goals, states).unwrap()
    }

    #[test]
    fn a_perfect_reward_scores_one_and_ties_score_half_the_ranking() {
        let perfect = [
            vec![vec![2.0, 2.0, 0.0, 0.0]],
            vec![vec![0.0, 0.0, 2.0, 0.0]],
            vec![vec![9.0, 9.0, 9.0, 9.0]],
        ];
        let score = tally(&data(), &perfect).unwrap();
        assert_eq!((score.goal_accuracy, score.ranking_accuracy), (1.0, 1.0));
        assert_eq!(
            (score.goals, score.goal_pictures, score.chance),
            (2, 2, 0.5)
        );

        // Goal `b`'s picture favours `a`'s states; goal `a`'s ties its states with one other.
        let mixed = [
            vec![vec![2.0, 1.0, 1.0, 0.0]],
            vec![vec![3.0, 3.0, 2.0, 0.0]],
            vec![vec![0.0; 4]],
        ];
        let score = tally(&data(), &mixed).unwrap();
        assert_eq!(score.goal_accuracy, 0.5);
        // a: (2 > 1, 2 > 0, 1 = 1, 1 > 0) = 3.5 of 4; b: (2 beats 0 only) = 1 of 3.
        let expected = (3.5 / 4.0 + 1.0 / 3.0) / 2.0;
        assert!((score.ranking_accuracy - expected).abs() < 1e-12);
    }

    #[test]
    fn data_with_fewer_than_two_scorable_goals_is_an_error() {
        let goals = ["a", "b"]
            .map(|id| (id.to_string(), RgbImage::new(2, 2)))
            .to_vec();
        let a: BTreeSet<String> = ["a".to_string()].into();
        let states = vec![
            (RgbImage::new(3, 3), a),
            (RgbImage::new(3, 3), BTreeSet::new()),
        ];
        let data = UserGoalData::new(goals, states).unwrap();
        let rewards = [vec![vec![1.0, 0.0]], vec![vec![1.0, 0.0]]];
        let err = tally(&data, &rewards).unwrap_err().to_string();
        assert!(err.contains("1 of the 2 goals"), "{err}");
    }
}
