//! Reproducible randomness: network initialisation when trainings run side by side, and the
//! interaction loops' generator, whose position a checkpoint saves.

use burn::module::{Module, ModuleVisitor, Param};
use burn::prelude::*;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// The generator of exploration and replay sampling: ChaCha12, the algorithm of rand's
/// `StdRng` (the same stream for the same seed), under its own name because `StdRng` hides its
/// position and this type can report and restore it ([`RngPosition`]).
pub type RunRng = chacha20::ChaCha12Rng;

/// A [`RunRng`] seeded from `seed` as `StdRng::seed_from_u64(seed)` would be.
pub fn run_rng(seed: u64) -> RunRng {
    RunRng::seed_from_u64(seed)
}

/// Where a [`RunRng`] is in its stream: enough to continue it exactly, after a restart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngPosition {
    seed: [u8; 32],
    /// Words of the stream drawn so far (the stream has 2^68; a run draws far fewer than 2^64).
    word: u64,
}

impl RngPosition {
    pub fn of(rng: &RunRng) -> Self {
        Self {
            seed: rng.get_seed(),
            word: u64::try_from(rng.get_word_pos()).expect("fewer than 2^64 words drawn"),
        }
    }

    /// The generator at this position.
    pub fn restore(&self) -> RunRng {
        let mut rng = RunRng::from_seed(self.seed);
        rng.set_word_pos(u128::from(self.word));
        rng
    }
}

/// The streams episode starts are drawn from, one per use, so training, evaluation and
/// recorded episodes do not share starts. Each is one derivation,
/// `base * multiplier + offset + index * stride` (wrapping), with its own constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedStream {
    /// Episode `index` of an interaction loop seeded `base`.
    Training,
    /// Evaluation episode `index`: far from training seeds, and the same at every evaluation
    /// point, so learning curves compare policies on the same starts.
    Evaluation,
    /// Evaluation points with starts of their own (distinct for each point of each run),
    /// `index` the point's environment steps plus one.
    FreshEvaluation,
    /// Recorded demonstration episode `index`.
    Demonstration,
}

impl SeedStream {
    /// `(multiplier, offset, stride)`.
    const fn constants(self) -> (u64, u64, u64) {
        match self {
            Self::Training => (0x9E37_79B9_7F4A_7C15, 0, 1),
            Self::Evaluation => (1_000_003, 10_000_000, 1),
            Self::FreshEvaluation => (1, 0, 1 << 32),
            Self::Demonstration => (7919, 0, 7919),
        }
    }

    /// The seed of start `index` of a run seeded `base`.
    pub fn seed(self, base: u64, index: u64) -> u64 {
        let (multiplier, offset, stride) = self.constants();
        base.wrapping_mul(multiplier)
            .wrapping_add(offset)
            .wrapping_add(index.wrapping_mul(stride))
    }
}

/// burn's CPU backends keep one random generator per process: seeding it and drawing a
/// network's initial weights must not interleave with another thread doing the same.
static INITIALISING: Mutex<()> = Mutex::new(());

/// Touches every float parameter, which draws the weights of those not yet drawn.
struct DrawWeights;

impl ModuleVisitor for DrawWeights {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let _ = param.val();
    }
}

/// Draws the initial weights of a freshly built `module` from `seed`. burn draws a parameter's
/// weights lazily, at its first use, from the process-wide generator; drawing them all here,
/// under a lock and right after seeding, gives a seed the same network whether other trainings
/// run in parallel or not.
pub fn initialise_seeded<M: Module>(module: M, device: &Device, seed: u64) -> M {
    let _guard = INITIALISING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    device.seed(seed);
    module.visit(&mut DrawWeights);
    module
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::LinearConfig;
    use rand::RngExt;
    use rand::rngs::StdRng;

    #[test]
    fn the_run_generator_draws_std_rng_s_stream_and_resumes_where_it_stopped() {
        let mut standard = StdRng::seed_from_u64(42);
        let mut ours = run_rng(42);
        let draws = |rng: &mut dyn FnMut() -> u64| (0..1000).map(|_| rng()).collect::<Vec<_>>();
        let a = draws(&mut || standard.random_range(0..1_000_000u64));
        let b = draws(&mut || ours.random_range(0..1_000_000u64));
        assert_eq!(a, b, "the same stream as StdRng for the same seed");

        // Mixed draws, then a save: the restored generator continues the stream exactly.
        let _ = (
            ours.random_bool(0.3),
            ours.random_range(0..7usize),
            ours.random::<u32>(),
        );
        let saved = RngPosition::of(&ours);
        let json = serde_json::to_string(&saved).unwrap();
        let mut restored = serde_json::from_str::<RngPosition>(&json)
            .unwrap()
            .restore();
        let next = |rng: &mut RunRng| (0..100).map(|_| rng.random::<u64>()).collect::<Vec<_>>();
        assert_eq!(next(&mut restored), next(&mut ours));
    }

    fn weights(device: &Device, seed: u64) -> Vec<f32> {
        let layer = initialise_seeded(LinearConfig::new(8, 8).init(device), device, seed);
        // Use the layer only after other threads had the chance to draw.
        std::thread::yield_now();
        layer.weight.val().into_data().iter().collect()
    }

    #[test]
    fn a_seed_draws_the_same_weights_while_other_threads_draw_too() {
        let device = crate::device::ndarray();
        let alone = weights(&device, 7);
        let in_parallel = std::thread::scope(|scope| {
            let noise: Vec<_> = (0..3)
                .map(|i| {
                    let device = device.clone();
                    scope.spawn(move || (0..50).for_each(|_| drop(weights(&device, 100 + i))))
                })
                .collect();
            let mine: Vec<_> = (0..50).map(|_| weights(&device, 7)).collect();
            noise.into_iter().for_each(|h| h.join().unwrap());
            mine
        });
        assert!(in_parallel.iter().all(|w| *w == alone));
        assert_ne!(alone, weights(&device, 8));
    }
}
