//! Shrinks an image env's observations before a learner sees them, as the DQN paper shrank
//! Atari's 210x160 screens to 84x84: the learner's convolutions cost a fraction, while the
//! wrapped env (and any reward computed inside it) keeps its full pictures.

use crate::{Env, EnvError, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};
use image::imageops::{FilterType, resize};
use image::{GrayImage, ImageBuffer};

/// Resizes every image observation of `inner` to `side x side` (triangle filter).
pub struct Downscaled<E> {
    inner: E,
    side: usize,
}

impl<E: Env> Downscaled<E> {
    /// An error unless `inner` observes grey or RGB images and `side` is at least 1.
    pub fn new(inner: E, side: usize) -> Result<Self, EnvError> {
        let spec = inner.spec();
        let invalid = |reason: String| EnvError::InvalidConfig {
            what: "downscaled observations",
            reason,
        };
        match spec.observation {
            ObservationSpace::Image { channels, .. } if channels == 1 || channels == 3 => {}
            other => {
                return Err(invalid(format!(
                    "{} observes {other:?}; only grey or RGB images can be resized",
                    spec.name
                )));
            }
        }
        if side == 0 {
            return Err(invalid("the side must be at least 1 pixel".into()));
        }
        Ok(Self { inner, side })
    }

    fn shrink(&self, observation: Observation) -> Observation {
        match observation {
            Observation::Image(frame) => Observation::Image(resize_frame(&frame, self.side)),
            vector => vector,
        }
    }
}

/// `frame` resized to `side x side`; `new` checked it has 1 or 3 channels.
fn resize_frame(frame: &Frame, side: usize) -> Frame {
    let (w, h, s) = (frame.width as u32, frame.height as u32, side as u32);
    let pixels = frame.pixels.clone();
    if frame.channels == 1 {
        let image = GrayImage::from_raw(w, h, pixels).expect("the frame's shape holds its bytes");
        Frame::from_gray(&resize(&image, s, s, FilterType::Triangle))
    } else {
        let image: RgbImage =
            ImageBuffer::from_raw(w, h, pixels).expect("the frame's shape holds its bytes");
        Frame::from_rgb(&resize(&image, s, s, FilterType::Triangle))
    }
}

impl<E: Env> Env for Downscaled<E> {
    fn spec(&self) -> EnvSpec {
        let spec = self.inner.spec();
        let channels = match spec.observation {
            ObservationSpace::Image { channels, .. } => channels,
            ObservationSpace::Vector { .. } => unreachable!("new() accepts image envs only"),
        };
        EnvSpec {
            observation: ObservationSpace::Image {
                height: self.side,
                width: self.side,
                channels,
            },
            ..spec
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let observation = self.inner.reset(seed);
        self.shrink(observation)
    }

    fn step(&mut self, action: usize) -> Step {
        let step = self.inner.step(action);
        Step {
            observation: self.shrink(step.observation),
            ..step
        }
    }

    /// The wrapped env's full picture.
    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CartPole;
    use crate::maze::{Maze, MazeConfig};

    #[test]
    fn observations_and_spec_take_the_new_side_and_steps_keep_reward_and_ends() {
        let maze = || Maze::new(MazeConfig::default()).unwrap();
        let mut plain = maze();
        let mut small = Downscaled::new(maze(), 7).unwrap();
        let ObservationSpace::Image { channels, .. } = plain.spec().observation else {
            panic!("mazes observe images");
        };
        assert_eq!(
            small.spec().observation,
            ObservationSpace::Image {
                height: 7,
                width: 7,
                channels
            }
        );
        let first = small.reset(3);
        let frame = first.as_image().expect("an image");
        assert_eq!(
            (frame.height, frame.width, frame.channels),
            (7, 7, channels)
        );
        plain.reset(3);
        for action in [0, 1, 2, 3, 1, 1] {
            let (a, b) = (plain.step(action), small.step(action));
            assert_eq!(
                (a.reward, a.terminated, a.truncated),
                (b.reward, b.terminated, b.truncated)
            );
            assert_eq!(
                b.observation.as_image().unwrap().pixels.len(),
                7 * 7 * channels
            );
        }
    }

    #[test]
    fn a_uniform_picture_stays_uniform() {
        let frame = Frame::new(4, 6, 1, vec![90; 24]).unwrap();
        let small = resize_frame(&frame, 3);
        assert_eq!(small.pixels, vec![90; 9]);
    }

    #[test]
    fn vector_envs_and_a_zero_side_are_refused() {
        let error = Downscaled::new(CartPole::new(), 8).err().expect("vectors");
        assert!(
            error.to_string().contains("only grey or RGB images"),
            "{error}"
        );
        let maze = Maze::new(MazeConfig::default()).unwrap();
        assert!(Downscaled::new(maze, 0).is_err());
    }
}
