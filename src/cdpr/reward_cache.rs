//! Learned rewards of pictures already scored, looked up by their pixels. A CDPR's inference on
//! the states DQN stores cost three times the rest of a rooms run (116 s against 30 for 60,000
//! steps), yet in one maze the agent only ever sees one picture per free cell. Inference is
//! deterministic, so a cached reward is the reward.

use burn::prelude::*;
use std::collections::{HashMap, HashSet};

/// Pictures remembered before the cache starts afresh, so a state space of endless pictures
/// costs bounded memory (a 45x45 RGB picture is a key of 6 kB).
const MAX_PICTURES: usize = 1 << 15;

/// `reward(states)` for `[n, c, h, w]` pictures in [0, 1], computing only those not seen before.
#[derive(Default)]
pub struct RewardCache {
    rewards: HashMap<Vec<u8>, f32>,
}

impl RewardCache {
    /// `[n]` rewards of `states`; `reward` runs once, on the pictures not cached yet.
    pub fn rewards(
        &mut self,
        states: Tensor<4>,
        reward: impl FnOnce(Tensor<4>) -> Tensor<1>,
    ) -> Tensor<1> {
        let [n, channels, height, width] = states.dims();
        let device = states.device();
        let values: Vec<f32> = states.clone().into_data().iter().collect();
        let keys: Vec<Vec<u8>> = values
            .chunks(channels * height * width)
            .map(|picture| picture.iter().map(|&v| (v * 255.0).round() as u8).collect())
            .collect();
        let mut queued = HashSet::new();
        let missing: Vec<usize> = (0..n)
            .filter(|&i| !self.rewards.contains_key(&keys[i]) && queued.insert(&keys[i]))
            .collect();
        if !missing.is_empty() {
            if self.rewards.len() + missing.len() > MAX_PICTURES {
                self.rewards.clear();
            }
            let rows: Vec<i64> = missing.iter().map(|&i| i as i64).collect();
            let rows = Tensor::<1, Int>::from_data(TensorData::new(rows, [missing.len()]), &device);
            let fresh: Vec<f32> = reward(states.select(0, rows)).into_data().iter().collect();
            for (&i, value) in missing.iter().zip(fresh) {
                self.rewards.insert(keys[i].clone(), value);
            }
        }
        let all: Vec<f32> = keys.iter().map(|key| self.rewards[key]).collect();
        Tensor::from_data(TensorData::new(all, [n]), &device)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn each_new_picture_is_scored_once() {
        let device = crate::device::ndarray();
        let mut cache = RewardCache::default();
        let scored = Cell::new(0);
        // The reward is the picture's first pixel; it counts the pictures it is asked to score.
        let reward = |states: Tensor<4>| {
            let n = states.dims()[0];
            scored.set(scored.get() + n);
            states.slice([0..n, 0..1, 0..1, 0..1]).flatten(0, 3)
        };
        let pictures = |firsts: &[f32]| {
            let mut values = Vec::new();
            for &first in firsts {
                values.extend([first, 0.5, 0.25, 1.0]);
            }
            Tensor::<4>::from_data(TensorData::new(values, [firsts.len(), 1, 2, 2]), &device)
        };
        let got: Vec<f32> = cache
            .rewards(pictures(&[0.2, 0.6, 0.2]), reward)
            .into_data()
            .iter()
            .collect();
        assert_eq!(got, [0.2, 0.6, 0.2]);
        assert_eq!(scored.get(), 2, "the repeated picture is scored once");
        let got: Vec<f32> = cache
            .rewards(pictures(&[0.6, 1.0]), reward)
            .into_data()
            .iter()
            .collect();
        assert_eq!(got, [0.6, 1.0]);
        assert_eq!(scored.get(), 3, "only the new picture is scored");
    }
}
