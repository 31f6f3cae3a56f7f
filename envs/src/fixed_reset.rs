//! Plays one episode seed over and over, whatever seed a trainer passes to `reset`: DQN on a
//! single unseen maze or level, as the dissertation's RL runs use one level per run.

use crate::{Env, EnvSpec, Observation, RgbImage, Step};

/// Resets `inner` with `seed` on every `reset`, ignoring the seed asked for.
pub struct FixedReset<E> {
    inner: E,
    seed: u64,
}

impl<E: Env> FixedReset<E> {
    pub fn new(inner: E, seed: u64) -> Self {
        Self { inner, seed }
    }
}

impl<E: Env> Env for FixedReset<E> {
    fn spec(&self) -> EnvSpec {
        self.inner.spec()
    }

    fn reset(&mut self, _seed: u64) -> Observation {
        self.inner.reset(self.seed)
    }

    fn step(&mut self, action: usize) -> Step {
        self.inner.step(action)
    }

    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::{Maze, MazeConfig};

    #[test]
    fn every_reset_starts_the_same_episode() {
        let maze = || Maze::new(MazeConfig::default()).unwrap();
        let mut fixed = FixedReset::new(maze(), 7);
        let mut plain = maze();
        let wanted = plain.reset(7);
        assert_ne!(plain.reset(8), wanted, "seeds 7 and 8 are different levels");
        for seed in [0, 7, 8, 1234] {
            assert_eq!(fixed.reset(seed), wanted, "reset({seed})");
        }
    }
}
