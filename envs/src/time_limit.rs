//! Truncates episodes after a fixed number of steps, as Gymnasium's `TimeLimit` wrapper does.

use crate::{Env, EnvSpec, Observation, RgbImage, Step};

/// Sets `truncated` on the step that reaches `max_steps`; termination is left untouched.
pub struct TimeLimit<E> {
    inner: E,
    max_steps: usize,
    elapsed: usize,
}

impl<E: Env> TimeLimit<E> {
    pub fn new(inner: E, max_steps: usize) -> Self {
        Self {
            inner,
            max_steps,
            elapsed: 0,
        }
    }

    /// The wrapped environment (e.g. to read or set its physical state).
    pub fn inner_mut(&mut self) -> &mut E {
        &mut self.inner
    }

    pub fn inner(&self) -> &E {
        &self.inner
    }
}

impl<E: Env> Env for TimeLimit<E> {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            max_episode_steps: Some(self.max_steps),
            ..self.inner.spec()
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        self.elapsed = 0;
        self.inner.reset(seed)
    }

    fn step(&mut self, action: usize) -> Step {
        let mut step = self.inner.step(action);
        self.elapsed += 1;
        if self.elapsed >= self.max_steps {
            step.truncated = true;
        }
        step
    }

    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}
