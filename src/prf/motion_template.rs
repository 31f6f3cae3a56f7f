//! Motion templates `Psi(I)` (dissertation §2.5.1): where and when motion happened in a sequence
//! of frames, as one grey picture in which recent motion is brighter.

use crate::{Error, Result};
use image::GrayImage;
use serde::{Deserialize, Serialize};

/// How silhouettes are cut and layered into a template.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionTemplateConfig {
    /// A pixel moved when its grey level (0-255) changed by more than this between two frames.
    pub threshold: f32,
    /// `tau` of the first silhouette (appendix A.1: 0.1)...
    pub tau_start: f32,
    /// ...and its increase per frame (appendix A.1: 0.1 for the agent's `T_S`, 0.3 for the goal's).
    pub tau_step: f32,
    /// `delta`, the template's duration (appendix A.1: a third of the agent's sequence length,
    /// a quarter of the goal's), in the units `duration_units` names.
    pub duration: f32,
    /// How `duration` is counted: in frames (the default), so motion more than `delta` frames
    /// old is erased, or in `tau`'s own units.
    #[serde(default)]
    pub duration_units: DurationUnits,
    /// Standard deviation in pixels of the Gaussian blur applied to each frame before
    /// differencing (appendix A.1 blurs both sequences to remove noise); 0 for none.
    pub blur_sigma: f32,
}

/// The two readings of §2.5.1's `delta`.
///
/// The rule erases a pixel once `mu < tau - delta`. Appendix A.1 sets `delta` to a third of the
/// agent's sequence length (20 frames: 6.67) while `tau` grows by 0.1 a frame and never passes
/// 2.0; in `tau`'s units nothing would ever be erased, yet the appendix says the 10 neutral
/// lead-in frames were needed so that "the agent's template did not decay too quickly". Counted
/// in frames (`tau - delta * tau_step`), motion fades after 6.67 frames and that remark holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DurationUnits {
    /// `delta` frames: erase when `mu < tau - delta * tau_step`.
    #[default]
    Frames,
    /// `delta` in `tau`'s units: erase when `mu < tau - delta`.
    Tau,
}

impl DurationUnits {
    pub fn name(self) -> &'static str {
        match self {
            DurationUnits::Frames => "frames",
            DurationUnits::Tau => "tau",
        }
    }
}

impl MotionTemplateConfig {
    /// `delta` in `tau`'s units, whichever way `duration` is counted.
    fn duration_in_tau(&self) -> f32 {
        match self.duration_units {
            DurationUnits::Frames => self.duration * self.tau_step,
            DurationUnits::Tau => self.duration,
        }
    }

    pub fn validate(&self) -> Result<()> {
        let finite = [
            self.threshold,
            self.tau_start,
            self.tau_step,
            self.duration,
            self.blur_sigma,
        ];
        if finite.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(Error::Config(format!(
                "motion template parameters must be finite and non-negative: {self:?}"
            )));
        }
        if self.tau_step <= 0.0 {
            return Err(Error::Config(
                "motion template tau_step must be positive, or later motion cannot outshine earlier"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// A motion template built frame by frame, so an agent's template can follow its episode.
#[derive(Debug, Clone)]
pub struct MotionTemplate {
    config: MotionTemplateConfig,
    width: u32,
    height: u32,
    /// `mu` of the last silhouette, one value per pixel (row-major).
    values: Vec<f32>,
    /// The last frame pushed, blurred.
    previous: Option<Vec<f32>>,
    /// Silhouettes layered so far.
    silhouettes: usize,
}

impl MotionTemplate {
    /// An empty template for frames of `width x height`.
    pub fn new(config: MotionTemplateConfig, width: u32, height: u32) -> Result<Self> {
        config.validate()?;
        if width == 0 || height == 0 {
            return Err(Error::Config(
                "motion template frames must not be empty".into(),
            ));
        }
        Ok(Self {
            config,
            width,
            height,
            values: vec![0.0; (width * height) as usize],
            previous: None,
            silhouettes: 0,
        })
    }

    /// The template of a whole sequence, `Psi(I)` (eq. 26-27); it needs at least two frames.
    pub fn of_sequence(config: MotionTemplateConfig, frames: &[GrayImage]) -> Result<Self> {
        let Some(first) = frames.first() else {
            return Err(Error::Config(
                "a motion template needs frames, got none".into(),
            ));
        };
        if frames.len() < 2 {
            return Err(Error::Config(
                "a motion template needs at least two frames (motion is a difference)".into(),
            ));
        }
        let mut template = Self::new(config, first.width(), first.height())?;
        for frame in frames {
            template.push(frame)?;
        }
        Ok(template)
    }

    /// Adds the next frame: from the second frame on, its silhouette against the previous one
    /// updates every pixel by the piecewise rule of §2.5.1,
    /// `mu_t = tau` where the pixel moved, else `0` if `mu_{t-1} < tau - delta`, else `mu_{t-1}`.
    pub fn push(&mut self, frame: &GrayImage) -> Result<()> {
        if frame.dimensions() != (self.width, self.height) {
            return Err(Error::Config(format!(
                "motion template frames must all be {}x{}, got {}x{}",
                self.width,
                self.height,
                frame.width(),
                frame.height()
            )));
        }
        let current = blurred(frame, self.config.blur_sigma);
        if let Some(previous) = &self.previous {
            let tau = self.config.tau_start + self.config.tau_step * self.silhouettes as f32;
            let erase_below = tau - self.config.duration_in_tau();
            for ((mu, now), before) in self.values.iter_mut().zip(&current).zip(previous) {
                if (now - before).abs() > self.config.threshold {
                    *mu = tau;
                } else if *mu < erase_below {
                    *mu = 0.0;
                }
            }
            self.silhouettes += 1;
        }
        self.previous = Some(current);
        Ok(())
    }

    /// `mu` per pixel, row-major.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The `tau` the next silhouette will carry (the template's brightest possible value
    /// after `n` silhouettes is the tau of the n-th).
    pub fn tau_after(&self, silhouettes: usize) -> f32 {
        self.config.tau_start + self.config.tau_step * silhouettes.saturating_sub(1) as f32
    }

    /// The template as a grey picture, `mu / max_tau` scaled to 0-255 (clipped).
    pub fn to_image(&self, max_tau: f32) -> GrayImage {
        let scale = 255.0 / max_tau.max(f32::MIN_POSITIVE);
        let pixels = self
            .values
            .iter()
            .map(|mu| (mu * scale).round().clamp(0.0, 255.0) as u8)
            .collect();
        GrayImage::from_raw(self.width, self.height, pixels).expect("one value per pixel")
    }
}

/// The frame's grey levels as f32, Gaussian-blurred when `sigma > 0`.
fn blurred(frame: &GrayImage, sigma: f32) -> Vec<f32> {
    let source = if sigma > 0.0 {
        image::imageops::blur(frame, sigma)
    } else {
        frame.clone()
    };
    source.as_raw().iter().map(|&p| f32::from(p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(duration: f32) -> MotionTemplateConfig {
        MotionTemplateConfig {
            threshold: 10.0,
            tau_start: 0.1,
            tau_step: 0.1,
            duration,
            duration_units: DurationUnits::Tau,
            blur_sigma: 0.0,
        }
    }

    #[test]
    fn motion_counted_in_frames_is_kept_for_delta_frames_then_erased() {
        // Pixel 1 moves once (a flash at frame 1), then nothing moves for many frames. With
        // delta = 2.5 frames the pixel is still lit 1 and 2 frames after its motion and gone
        // from 3 on; read in tau's units (0.1 a frame), delta = 2.45 keeps it for 24 frames.
        let frames_config = MotionTemplateConfig {
            duration: 2.5,
            duration_units: DurationUnits::Frames,
            ..config(0.0)
        };
        let mut frames = MotionTemplate::new(frames_config, 4, 1).unwrap();
        let mut tau = MotionTemplate::new(config(2.45), 4, 1).unwrap();
        // Frame 0 dark, frame 1 lit (silhouette 1: the flash), frame 2 dark (silhouette 2: it
        // goes out), then still frames.
        for template in [&mut frames, &mut tau] {
            template.push(&strip(None)).unwrap();
            template.push(&strip(Some(1))).unwrap();
            template.push(&strip(None)).unwrap();
        }
        // The last motion at pixel 1 is silhouette 2. Age k = frames since then.
        for age in 1..=30 {
            frames.push(&strip(None)).unwrap();
            tau.push(&strip(None)).unwrap();
            let kept = frames.values()[1] > 0.0;
            assert_eq!(
                kept,
                age < 3,
                "frames reading at age {age}: {:?}",
                frames.values()
            );
            assert_eq!(tau.values()[1] > 0.0, age < 25, "tau reading at age {age}");
        }
        assert!(frames.values().iter().all(|&v| v == 0.0));
    }

    /// A 4x1 strip whose pixel `lit` is white.
    fn strip(lit: Option<usize>) -> GrayImage {
        GrayImage::from_fn(4, 1, |x, _| {
            image::Luma([if Some(x as usize) == lit { 255 } else { 0 }])
        })
    }

    fn close(a: &[f32], b: &[f32]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
    }

    #[test]
    fn layers_silhouettes_by_time_as_the_piecewise_rule() {
        // A dot moving right: frames lit at 0, 1, 2, 3. Silhouettes (tau 0.1, 0.2, 0.3):
        // s1 = {0, 1}, s2 = {1, 2}, s3 = {2, 3}.
        let frames: Vec<_> = (0..4).map(|i| strip(Some(i))).collect();
        let long = MotionTemplate::of_sequence(config(10.0), &frames).unwrap();
        assert!(
            close(long.values(), &[0.1, 0.2, 0.3, 0.3]),
            "{:?}",
            long.values()
        );
        // delta = 0.15: after s2 (tau 0.2), pixel 0 (0.1 >= 0.05) stays; after s3 (tau 0.3),
        // pixel 0 (0.1 < 0.15) is erased, pixel 1 (0.2) stays.
        let short = MotionTemplate::of_sequence(config(0.15), &frames).unwrap();
        assert!(
            close(short.values(), &[0.0, 0.2, 0.3, 0.3]),
            "{:?}",
            short.values()
        );
    }

    #[test]
    fn still_frames_leave_no_motion_but_advance_time() {
        let mut template = MotionTemplate::new(config(10.0), 4, 1).unwrap();
        for _ in 0..3 {
            template.push(&strip(None)).unwrap();
        }
        template.push(&strip(Some(2))).unwrap();
        assert!(
            close(template.values(), &[0.0, 0.0, 0.3, 0.0]),
            "{:?}",
            template.values()
        );
        assert_eq!(template.to_image(0.3).as_raw(), &[0, 0, 255, 0]);
    }

    #[test]
    fn bad_sequences_are_errors() {
        assert!(MotionTemplate::of_sequence(config(1.0), &[]).is_err());
        assert!(MotionTemplate::of_sequence(config(1.0), &[strip(None)]).is_err());
        let mismatched = [strip(None), GrayImage::new(3, 1)];
        let err = MotionTemplate::of_sequence(config(1.0), &mismatched).unwrap_err();
        assert!(err.to_string().contains("must all be 4x1"), "{err}");
        let mut bad = config(1.0);
        bad.tau_step = 0.0;
        assert!(MotionTemplate::new(bad, 4, 1).is_err());
    }
}
