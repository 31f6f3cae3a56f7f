//! Rendering a whole video: the scene at every frame, with pixel noise.

use super::PouringConfig;
use super::scene::Scene;
use crate::{EnvError, Frame};
use image::RgbImage;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// A rendered pouring video and the ground truth a value should follow.
#[derive(Debug, Clone, PartialEq)]
pub struct PouringVideo {
    /// RGB frames, the glass empty in the first and fullest in the last.
    pub frames: Vec<Frame>,
    /// Each frame's fill level: the liquid's height as a share of the glass's inner height. It
    /// is 0 in the first frame, never falls, and ends between 0.7 and 0.95.
    pub fill_levels: Vec<f64>,
}

/// The video of `seed`: the same configuration and seed always give the same frames.
pub fn render_pouring_video(config: &PouringConfig, seed: u64) -> Result<PouringVideo, EnvError> {
    config.validate()?;
    let mut rng = StdRng::seed_from_u64(seed);
    let scene = Scene::sample(config, &mut rng);
    let (frames, fill_levels) = (0..config.frames)
        .map(|frame| {
            let mut image = scene.draw(frame);
            add_noise(&mut image, scene.noise, &mut rng);
            (Frame::from_rgb(&image), scene.pour.at(frame).level)
        })
        .unzip();
    Ok(PouringVideo {
        frames,
        fill_levels,
    })
}

/// Adds independent noise of up to `amplitude` levels to every channel, so no two frames of a
/// still scene are identical and a network cannot key on exact colours.
fn add_noise(image: &mut RgbImage, amplitude: u8, rng: &mut StdRng) {
    let amplitude = i16::from(amplitude);
    for channel in image.iter_mut() {
        let noisy = i16::from(*channel) + rng.random_range(-amplitude..=amplitude);
        *channel = noisy.clamp(0, 255) as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(width: usize, height: usize, frames: usize) -> PouringConfig {
        PouringConfig {
            width,
            height,
            frames,
        }
    }

    fn scene(config: &PouringConfig, seed: u64) -> Scene {
        Scene::sample(config, &mut StdRng::seed_from_u64(seed))
    }

    #[test]
    fn same_config_and_seed_give_identical_videos() {
        let config = PouringConfig::default();
        let video = render_pouring_video(&config, 7).unwrap();
        assert_eq!(video, render_pouring_video(&config, 7).unwrap());
    }

    #[test]
    fn every_frame_has_the_configured_size() {
        for (width, height, frames) in [(64, 64, 40), (80, 48, 7), (16, 16, 2), (20, 90, 3)] {
            let video = render_pouring_video(&config(width, height, frames), 3).unwrap();
            assert_eq!(video.frames.len(), frames);
            assert_eq!(video.fill_levels.len(), frames);
            for frame in &video.frames {
                assert_eq!(
                    (frame.width, frame.height, frame.channels),
                    (width, height, 3)
                );
                assert_eq!(frame.pixels.len(), width * height * 3);
            }
        }
    }

    #[test]
    fn different_seeds_give_different_videos() {
        let config = PouringConfig::default();
        let videos: Vec<PouringVideo> = (0..10)
            .map(|seed| render_pouring_video(&config, seed).unwrap())
            .collect();
        for (i, a) in videos.iter().enumerate() {
            for b in &videos[i + 1..] {
                assert_ne!(a.frames[0], b.frames[0]);
                assert_ne!(a.fill_levels, b.fill_levels);
            }
        }
    }

    #[test]
    fn fill_levels_rise_from_empty_to_mostly_full() {
        for seed in 0..20 {
            let video = render_pouring_video(&PouringConfig::default(), seed).unwrap();
            let levels = &video.fill_levels;
            assert_eq!(levels[0], 0.0);
            assert!(
                levels.windows(2).all(|pair| pair[1] >= pair[0]),
                "{levels:?}"
            );
            let last = levels[levels.len() - 1];
            assert!((0.7..=0.95).contains(&last), "seed {seed}: {last}");
        }
    }

    /// Pixels of the liquid's colour within the glass's bounding box.
    fn liquid_pixels(scene: &Scene, image: &RgbImage) -> usize {
        let glass = &scene.glass;
        let half = glass.bottom_half.max(glass.top_half);
        let (left, right) = (glass.centre_x - half, glass.centre_x + half);
        image
            .enumerate_pixels()
            .filter(|&(x, y, &pixel)| {
                let (x, y) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                (left..=right).contains(&x)
                    && (glass.rim_y()..=glass.bottom_y).contains(&y)
                    && pixel == scene.palette.liquid
            })
            .count()
    }

    #[test]
    fn liquid_in_the_glass_grows_from_none_and_never_shrinks() {
        for (width, height) in [(64, 64), (96, 48), (16, 16)] {
            let config = config(width, height, 40);
            for seed in 0..20 {
                let scene = scene(&config, seed);
                let counts: Vec<usize> = (0..config.frames)
                    .map(|frame| liquid_pixels(&scene, &scene.draw(frame)))
                    .collect();
                assert_eq!(counts[0], 0, "{config:?} seed {seed}");
                assert!(counts.windows(2).all(|p| p[1] >= p[0]), "{counts:?}");
                // The glass ends at least 70% full, so more than half its inside is liquid.
                let inside = (2.0 * scene.glass.bottom_half * scene.glass.height) as usize;
                assert!(
                    counts[config.frames - 1] > inside / 2,
                    "{counts:?} of {inside}"
                );
            }
        }
    }

    #[test]
    fn the_jug_tilts_further_while_it_pours_from_a_fixed_spout() {
        let config = PouringConfig::default();
        for seed in 0..20 {
            let scene = scene(&config, seed);
            let moments: Vec<_> = (0..config.frames).map(|f| scene.pour.at(f)).collect();
            let tilts: Vec<f64> = moments.iter().map(|&m| scene.jug.tilt_at(m)).collect();
            assert!(tilts.windows(2).all(|p| p[1] >= p[0]), "{tilts:?}");
            assert!(tilts[config.frames - 1] > tilts[0] + 1.0);
            for &moment in moments.iter().filter(|m| m.pouring) {
                assert_eq!(scene.jug.spout_at(moment), scene.jug.spout);
            }
            // The spout is above the glass's left half, so the stream falls into it.
            let (x, y) = scene.jug.spout;
            assert!(y < scene.glass.rim_y());
            assert!(scene.glass.outer_left() < x && x < scene.glass.centre_x);
        }
    }

    #[test]
    fn noise_is_small_seeded_and_new_every_frame() {
        let config = config(32, 32, 3);
        let video = render_pouring_video(&config, 11).unwrap();
        let scene = scene(&config, 11);
        let mut previous_noise = None;
        for (frame, rendered) in video.frames.iter().enumerate() {
            let clean = scene.draw(frame);
            let noise: Vec<i16> = rendered
                .pixels
                .iter()
                .zip(clean.as_raw())
                .map(|(&a, &b)| i16::from(a) - i16::from(b))
                .collect();
            assert!(noise.iter().all(|n| n.abs() <= i16::from(scene.noise)));
            assert!(noise.iter().any(|&n| n != 0));
            assert_ne!(previous_noise.as_ref(), Some(&noise));
            previous_noise = Some(noise);
        }
    }

    #[test]
    fn bad_configs_are_errors() {
        let error = render_pouring_video(&config(64, 8, 40), 0).unwrap_err();
        assert!(error.to_string().contains("height"), "{error}");
    }
}
