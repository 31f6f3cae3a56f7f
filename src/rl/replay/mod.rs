//! The replay buffer every interaction loop shares (DQN, ILPO's remapping step, BCO).
//!
//! A ring buffer of `(s, a, r, s', terminated, truncated)`. Termination and truncation are kept
//! apart so a learner bootstraps through a time limit but not through a terminal state. Images
//! stay u8 (4x smaller than f32) and become f32 tensors only when a batch is sampled.

mod file;

use crate::rl::observations::{batch_from_f32, batch_from_u8};
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::ObservationBatch;
use rand::RngExt;

/// One transition to store.
#[derive(Debug, Clone, Copy)]
pub struct Transition<'a> {
    pub observation: &'a Observation,
    pub action: usize,
    pub reward: f32,
    pub next_observation: &'a Observation,
    pub terminated: bool,
    pub truncated: bool,
}

/// A sampled batch, as tensors on one device.
#[derive(Debug, Clone)]
pub struct TransitionBatch {
    pub observations: ObservationBatch,
    /// `[batch]` action indices.
    pub actions: Tensor<1, Int>,
    /// `[batch]` environment rewards.
    pub rewards: Tensor<1>,
    pub next_observations: ObservationBatch,
    /// `[batch]` 1.0 where `s'` is terminal (no bootstrapping), else 0.0.
    pub terminated: Tensor<1>,
    /// `[batch]` 1.0 where the episode was cut by a time limit at `s'`, else 0.0.
    pub truncated: Tensor<1>,
}

/// Sampled n-step transitions (Sutton 1988; Hessel et al. 2018): each one runs from `s_t` for
/// `m <= n` stored steps, fewer where the episode ends or the buffer holds no later step.
/// `transitions.rewards` is `sum_{k<m} gamma^k r_{t+k}`, `transitions.next_observations` is
/// `s_{t+m}` with the termination flags of that last step, and `discounts` is `gamma^m`: the
/// factor of the value a learner bootstraps from. Value propagates `n` steps per update instead
/// of one, which matters in sparse mazes where the goal is tens of steps away.
#[derive(Debug, Clone)]
pub struct NStepBatch {
    pub transitions: TransitionBatch,
    /// `[batch]` `gamma^m`.
    pub discounts: Tensor<1>,
}

/// Observations of one space, stored flat.
#[derive(Debug, Clone, PartialEq)]
enum Storage {
    Vectors(Vec<f32>),
    Images(Vec<u8>),
}

impl Storage {
    fn new(space: ObservationSpace) -> Self {
        match space {
            ObservationSpace::Vector { .. } => Storage::Vectors(Vec::new()),
            ObservationSpace::Image { .. } => Storage::Images(Vec::new()),
        }
    }

    /// Writes `observation` into slot `slot` (appending when `slot` is one past the end).
    fn put(&mut self, slot: usize, observation: &Observation) {
        fn put<T: Copy>(store: &mut Vec<T>, slot: usize, values: &[T]) {
            let start = slot * values.len();
            if start == store.len() {
                store.extend_from_slice(values);
            } else {
                store[start..start + values.len()].copy_from_slice(values);
            }
        }
        match (self, observation) {
            (Storage::Vectors(store), Observation::Vector(v)) => put(store, slot, v),
            (Storage::Images(store), Observation::Image(f)) => put(store, slot, &f.pixels),
            _ => unreachable!("observation kinds are checked in push"),
        }
    }

    /// The rows `indices`, batched on `device`.
    fn gather(
        &self,
        indices: &[usize],
        space: ObservationSpace,
        device: &Device,
    ) -> ObservationBatch {
        let width = space.len();
        match self {
            Storage::Vectors(store) => {
                let mut values = Vec::with_capacity(indices.len() * width);
                for &i in indices {
                    values.extend_from_slice(&store[i * width..(i + 1) * width]);
                }
                batch_from_f32(values, space, indices.len(), device)
            }
            Storage::Images(store) => {
                let mut pixels = Vec::with_capacity(indices.len() * width);
                for &i in indices {
                    pixels.extend_from_slice(&store[i * width..(i + 1) * width]);
                }
                batch_from_u8(&pixels, space, indices.len(), device)
            }
        }
    }
}

/// Fixed-capacity ring buffer of transitions; the oldest is overwritten once it is full.
#[derive(Debug, Clone)]
pub struct ReplayBuffer {
    space: ObservationSpace,
    capacity: usize,
    /// Slot the next push writes.
    next: usize,
    len: usize,
    observations: Storage,
    next_observations: Storage,
    actions: Vec<u32>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    /// The newest transitions whose reward [`ReplayBuffer::label_pending`] has not replaced yet.
    pending: usize,
}

impl ReplayBuffer {
    /// An empty buffer for observations of `space`. Memory grows with use, up to `capacity`.
    pub fn new(space: ObservationSpace, capacity: usize) -> Result<Self> {
        if capacity == 0 {
            return Err(Error::Config(
                "replay buffer capacity must be at least 1".into(),
            ));
        }
        Ok(Self {
            space,
            capacity,
            next: 0,
            len: 0,
            observations: Storage::new(space),
            next_observations: Storage::new(space),
            actions: Vec::new(),
            rewards: Vec::new(),
            terminated: Vec::new(),
            truncated: Vec::new(),
            pending: 0,
        })
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn space(&self) -> ObservationSpace {
        self.space
    }

    /// Stores a transition, overwriting the oldest once full. Fails on an observation of
    /// another shape than the buffer's.
    pub fn push(&mut self, t: Transition<'_>) -> Result<()> {
        for (what, obs) in [
            ("observation", t.observation),
            ("next observation", t.next_observation),
        ] {
            if obs.space() != self.space {
                return Err(Error::Config(format!(
                    "replay buffer holds {:?} but the {what} is {:?}",
                    self.space,
                    obs.space()
                )));
            }
        }
        let slot = self.next;
        self.observations.put(slot, t.observation);
        self.next_observations.put(slot, t.next_observation);
        let action = u32::try_from(t.action).expect("action index fits in u32");
        let row = (action, t.reward, t.terminated, t.truncated);
        if slot == self.actions.len() {
            self.actions.push(row.0);
            self.rewards.push(row.1);
            self.terminated.push(row.2);
            self.truncated.push(row.3);
        } else {
            self.actions[slot] = row.0;
            self.rewards[slot] = row.1;
            self.terminated[slot] = row.2;
            self.truncated[slot] = row.3;
        }
        self.next = (slot + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
        self.pending = (self.pending + 1).min(self.capacity);
        Ok(())
    }

    /// Replaces the stored rewards of the transitions pushed since the last call by
    /// `label(batch of them)`: the rewards a learner trains on when they are not the
    /// environment's (a learned reward, a shaping term). Each reward is computed once, in one
    /// batch, and n-step returns can add them up. An error if `label` returns another number of
    /// rewards or a non-finite one.
    pub fn label_pending(
        &mut self,
        device: &Device,
        label: impl FnOnce(&TransitionBatch) -> Tensor<1>,
    ) -> Result<()> {
        if self.pending == 0 {
            return Ok(());
        }
        let newest_first = self.next + self.capacity - self.pending;
        let slots: Vec<usize> = (0..self.pending)
            .map(|k| (newest_first + k) % self.capacity)
            .collect();
        let labels: Vec<f32> = label(&self.batch(&slots, device))
            .into_data()
            .iter::<f32>()
            .collect();
        if labels.len() != slots.len() {
            return Err(Error::Config(format!(
                "the reward source gave {} rewards for {} transitions",
                labels.len(),
                slots.len()
            )));
        }
        if let Some(bad) = labels.iter().find(|r| !r.is_finite()) {
            return Err(Error::Diverged(format!(
                "the reward source gave a reward of {bad}"
            )));
        }
        for (&slot, reward) in slots.iter().zip(labels) {
            self.rewards[slot] = reward;
        }
        self.pending = 0;
        Ok(())
    }

    /// How many transitions were stored after the one in `slot`.
    fn stored_after(&self, slot: usize) -> usize {
        (self.next + self.capacity - 1 - slot) % self.capacity
    }

    /// `batch_size` n-step transitions (see [`NStepBatch`]) from uniformly drawn starts; `n = 1`
    /// gives one-step transitions with `discounts = gamma`. Panics on an empty buffer.
    pub fn sample_n_step(
        &self,
        batch_size: usize,
        n: usize,
        gamma: f64,
        rng: &mut impl RngExt,
        device: &Device,
    ) -> NStepBatch {
        self.n_step_batch(&self.draw_slots(batch_size, rng), n, gamma, device)
    }

    /// `count` slots drawn uniformly with replacement, for [`Self::batch`] (what
    /// [`Self::sample`] draws). Panics on an empty buffer.
    pub fn draw_slots(&self, count: usize, rng: &mut impl RngExt) -> Vec<usize> {
        assert!(
            !self.is_empty(),
            "cannot sample from an empty replay buffer"
        );
        (0..count).map(|_| rng.random_range(0..self.len)).collect()
    }

    /// The n-step transitions starting at slots `starts` (see [`NStepBatch`]).
    pub fn n_step_batch(
        &self,
        starts: &[usize],
        n: usize,
        gamma: f64,
        device: &Device,
    ) -> NStepBatch {
        let batch_size = starts.len();
        let mut lasts = Vec::with_capacity(batch_size);
        let mut returns = Vec::with_capacity(batch_size);
        let mut discounts = Vec::with_capacity(batch_size);
        for &start in starts {
            let steps = n.max(1).min(self.stored_after(start) + 1);
            let (mut total, mut discount, mut last) = (0.0f64, 1.0f64, start);
            for k in 0..steps {
                last = (start + k) % self.capacity;
                total += discount * f64::from(self.rewards[last]);
                discount *= gamma;
                if self.terminated[last] || self.truncated[last] {
                    break;
                }
            }
            lasts.push(last);
            returns.push(total as f32);
            discounts.push(discount as f32);
        }
        NStepBatch {
            transitions: self.assemble(starts, &lasts, returns, device),
            discounts: Tensor::from_data(TensorData::new(discounts, [batch_size]), device),
        }
    }

    /// `batch_size` transitions drawn uniformly with replacement, as tensors on `device`.
    /// Panics on an empty buffer (callers wait for `learning_starts`).
    pub fn sample(
        &self,
        batch_size: usize,
        rng: &mut impl RngExt,
        device: &Device,
    ) -> TransitionBatch {
        self.batch(&self.draw_slots(batch_size, rng), device)
    }

    /// The transitions at `indices` (slot numbers, `0..len`), as tensors on `device`.
    pub fn batch(&self, indices: &[usize], device: &Device) -> TransitionBatch {
        let rewards = indices.iter().map(|&i| self.rewards[i]).collect();
        self.assemble(indices, indices, rewards, device)
    }

    /// Transitions from `s` of slots `firsts` (with their actions) to `s'` of slots `lasts`
    /// (with their termination flags), rewarded `rewards`.
    fn assemble(
        &self,
        firsts: &[usize],
        lasts: &[usize],
        rewards: Vec<f32>,
        device: &Device,
    ) -> TransitionBatch {
        let n = firsts.len();
        let flags = |v: &[bool]| -> Tensor<1> {
            let f: Vec<f32> = lasts
                .iter()
                .map(|&i| if v[i] { 1.0 } else { 0.0 })
                .collect();
            Tensor::from_data(TensorData::new(f, [n]), device)
        };
        let actions: Vec<i64> = firsts.iter().map(|&i| i64::from(self.actions[i])).collect();
        TransitionBatch {
            observations: self.observations.gather(firsts, self.space, device),
            actions: Tensor::from_data(TensorData::new(actions, [n]), device),
            rewards: Tensor::from_data(TensorData::new(rewards, [n]), device),
            next_observations: self.next_observations.gather(lasts, self.space, device),
            terminated: flags(&self.terminated),
            truncated: flags(&self.truncated),
        }
    }

    /// The stored actions in slot order (for tests and for labelled data such as BCO's).
    pub fn actions(&self) -> impl Iterator<Item = usize> + '_ {
        self.actions.iter().map(|&a| a as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::Frame;
    use rand::SeedableRng;
    use rand::rngs::StdRng;

    fn vector(x: f32) -> Observation {
        Observation::Vector(vec![x, -x])
    }

    fn push(buffer: &mut ReplayBuffer, x: f32, terminated: bool, truncated: bool) {
        buffer
            .push(Transition {
                observation: &vector(x),
                action: x as usize % 3,
                reward: x,
                next_observation: &vector(x + 0.5),
                terminated,
                truncated,
            })
            .unwrap();
    }

    #[test]
    fn wraps_around_and_overwrites_the_oldest() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 3).unwrap();
        for x in 0..5 {
            push(&mut buffer, x as f32, false, false);
        }
        assert_eq!(buffer.len(), 3);
        // Slots hold 3, 4, 2 after two overwrites.
        let batch = buffer.batch(&[0, 1, 2], &device);
        let rewards = batch.rewards.into_data().try_into_vec::<f32>().unwrap();
        assert_eq!(rewards, vec![3.0, 4.0, 2.0]);
        let ObservationBatch::Vector(next) = batch.next_observations else {
            panic!()
        };
        let next = next.into_data().try_into_vec::<f32>().unwrap();
        assert_eq!(next, vec![3.5, -3.5, 4.5, -4.5, 2.5, -2.5]);
        assert_eq!(buffer.actions().collect::<Vec<_>>(), vec![0, 1, 2]);
    }

    fn floats(t: Tensor<1>) -> Vec<f32> {
        t.into_data().try_into_vec::<f32>().unwrap()
    }

    #[test]
    fn n_step_returns_stop_at_episode_ends_and_the_newest_step() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 8).unwrap();
        for x in 0..5 {
            push(&mut buffer, x as f32, x == 2, false);
        }
        let batch = buffer.n_step_batch(&[0, 1, 3, 4], 3, 0.5, &device);
        // 0 + 0.5 * 1 + 0.25 * 2 (ends at the terminal step 2); 1 + 0.5 * 2; 3 + 0.5 * 4 (step 4
        // is the newest); 4.
        assert_eq!(floats(batch.transitions.rewards), vec![1.0, 2.0, 5.0, 4.0]);
        assert_eq!(floats(batch.discounts), vec![0.125, 0.25, 0.25, 0.5]);
        assert_eq!(
            floats(batch.transitions.terminated),
            vec![1.0, 1.0, 0.0, 0.0]
        );
        let ObservationBatch::Vector(next) = batch.transitions.next_observations else {
            panic!()
        };
        let next = next.into_data().try_into_vec::<f32>().unwrap();
        assert_eq!(next, vec![2.5, -2.5, 2.5, -2.5, 4.5, -4.5, 4.5, -4.5]);
        assert_eq!(
            floats(batch.transitions.actions.float()),
            vec![0.0, 1.0, 0.0, 1.0]
        );

        let one_step = buffer.n_step_batch(&[0, 1, 3], 1, 0.5, &device);
        assert_eq!(floats(one_step.transitions.rewards), vec![0.0, 1.0, 3.0]);
        assert_eq!(floats(one_step.discounts), vec![0.5; 3]);
    }

    #[test]
    fn n_step_returns_follow_the_ring_past_its_end() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 3).unwrap();
        for x in 0..5 {
            push(&mut buffer, x as f32, false, x == 4);
        }
        // Slots hold 3, 4, 2: slot 2 is the oldest and is followed by slots 0 and 1.
        let batch = buffer.n_step_batch(&[2, 1], 3, 0.5, &device);
        assert_eq!(floats(batch.transitions.rewards), vec![4.5, 4.0]);
        assert_eq!(floats(batch.discounts), vec![0.125, 0.5]);
        assert_eq!(floats(batch.transitions.truncated), vec![1.0, 1.0]);
    }

    #[test]
    fn labels_each_new_transition_once() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 8).unwrap();
        for x in 1..4 {
            push(&mut buffer, x as f32, false, false);
        }
        buffer
            .label_pending(&device, |batch| batch.rewards.clone() * 10.0)
            .unwrap();
        push(&mut buffer, 4.0, false, false);
        buffer
            .label_pending(&device, |batch| batch.rewards.clone().neg())
            .unwrap();
        buffer.label_pending(&device, |_| unreachable!()).unwrap();
        let rewards = floats(buffer.batch(&[0, 1, 2, 3], &device).rewards);
        assert_eq!(rewards, vec![10.0, 20.0, 30.0, -4.0]);

        push(&mut buffer, 5.0, false, false);
        let short = buffer.label_pending(&device, |_| Tensor::zeros([2], &device));
        assert!(short.unwrap_err().to_string().contains("2 rewards for 1"));
        let nan = buffer.label_pending(&device, |_| Tensor::full([1], f32::NAN, &device));
        assert!(nan.unwrap_err().to_string().contains("NaN"));
    }

    #[test]
    fn keeps_terminated_and_truncated_apart() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 8).unwrap();
        push(&mut buffer, 0.0, true, false);
        push(&mut buffer, 1.0, false, true);
        push(&mut buffer, 2.0, false, false);
        let batch = buffer.batch(&[0, 1, 2], &device);
        assert_eq!(
            batch.terminated.into_data().try_into_vec::<f32>().unwrap(),
            vec![1.0, 0.0, 0.0]
        );
        assert_eq!(
            batch.truncated.into_data().try_into_vec::<f32>().unwrap(),
            vec![0.0, 1.0, 0.0]
        );
    }

    #[test]
    fn seeded_sampling_is_uniform_and_reproducible() {
        let device = crate::device::ndarray();
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 4).unwrap();
        for x in 0..4 {
            push(&mut buffer, x as f32, false, false);
        }
        let draw = |seed| {
            let batch = buffer.sample(4000, &mut StdRng::seed_from_u64(seed), &device);
            batch.rewards.into_data().try_into_vec::<f32>().unwrap()
        };
        let a = draw(7);
        assert_eq!(a, draw(7));
        assert_ne!(a, draw(8));
        for x in 0..4 {
            let share = a.iter().filter(|&&r| r == x as f32).count() as f64 / 4000.0;
            assert!(
                (share - 0.25).abs() < 0.03,
                "slot {x} drawn with share {share}"
            );
        }
    }

    #[test]
    fn stores_images_as_bytes_and_samples_nchw() {
        let device = crate::device::ndarray();
        let space = ObservationSpace::Image {
            height: 2,
            width: 2,
            channels: 3,
        };
        let mut buffer = ReplayBuffer::new(space, 2).unwrap();
        let frame = |v: u8| Observation::Image(Frame::new(2, 2, 3, vec![v; 12]).unwrap());
        buffer
            .push(Transition {
                observation: &frame(0),
                action: 1,
                reward: 0.0,
                next_observation: &frame(255),
                terminated: false,
                truncated: false,
            })
            .unwrap();
        let batch = buffer.batch(&[0], &device);
        let ObservationBatch::Image(next) = batch.next_observations else {
            panic!()
        };
        assert_eq!(next.dims(), [1, 3, 2, 2]);
        assert_eq!(next.sum().into_scalar::<f32>(), 12.0);
    }

    #[test]
    fn rejects_observations_of_another_shape() {
        let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 3 }, 2).unwrap();
        let err = buffer
            .push(Transition {
                observation: &vector(1.0),
                action: 0,
                reward: 0.0,
                next_observation: &vector(1.0),
                terminated: false,
                truncated: false,
            })
            .unwrap_err();
        assert!(err.to_string().contains("replay buffer holds"), "{err}");
        assert!(ReplayBuffer::new(ObservationSpace::Vector { dim: 3 }, 0).is_err());
    }
}
