//! Reproducible network initialisation when trainings run side by side.

use burn::module::{Module, ModuleVisitor, Param};
use burn::prelude::*;
use std::sync::Mutex;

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
