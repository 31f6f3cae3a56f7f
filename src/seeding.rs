//! Reproducible network initialisation when trainings run side by side.

use burn::prelude::Device;
use std::sync::Mutex;

/// burn's CPU backends keep one random generator per process: seeding it and drawing a
/// network's initial weights must not interleave with another thread doing the same.
static INITIALISING: Mutex<()> = Mutex::new(());

/// Seeds `device` and runs `init` (which draws initial weights) with no other thread seeding
/// or initialising in between, so a seed gives the same network in parallel runs as alone.
pub fn seeded_init<T>(device: &Device, seed: u64, init: impl FnOnce() -> T) -> T {
    let _guard = INITIALISING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    device.seed(seed);
    init()
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::prelude::*;

    #[test]
    fn a_seed_draws_the_same_weights_while_other_threads_draw_too() {
        let device = crate::device::ndarray();
        let draw = |seed| {
            seeded_init(&device, seed, || {
                let t: Tensor<1> =
                    Tensor::random([64], burn::tensor::Distribution::Default, &device);
                t.into_data().iter::<f32>().collect::<Vec<_>>()
            })
        };
        let alone = draw(7);
        let in_parallel = std::thread::scope(|scope| {
            let noise: Vec<_> = (0..3)
                .map(|i| scope.spawn(move || (0..50).for_each(|_| drop(draw(100 + i)))))
                .collect();
            let mine: Vec<_> = (0..50).map(|_| draw(7)).collect();
            noise.into_iter().for_each(|h| h.join().unwrap());
            mine
        });
        assert!(in_parallel.iter().all(|w| *w == alone));
    }
}
