//! Shows the agent its motion template instead of its mirror state (appendix A.1: the motion
//! PRF's DQN sees `T_A`), the template of all mirror states of the episode so far.

use super::{MotionTemplate, MotionTemplateConfig};
use crate::{Error, Result};
use image::GrayImage;
use perceptual_goals_envs::{Env, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};

/// An env wrapper whose observation is `Psi(S)`, where `S` starts as `lead_in` copies of the
/// first mirror state (appendix A.1 prepends 10 neutral faces, so the template does not decay
/// too fast) and grows by the mirror state of every step. The inner env must show grey frames.
pub struct MotionTemplateObservation<E> {
    inner: E,
    config: MotionTemplateConfig,
    lead_in: usize,
    /// The tau of an episode's last silhouette: the template's full brightness.
    max_tau: f32,
    template: MotionTemplate,
}

impl<E: Env> MotionTemplateObservation<E> {
    pub fn new(inner: E, config: MotionTemplateConfig, lead_in: usize) -> Result<Self> {
        let spec = inner.spec();
        let (width, height) = grey_frame_size(&spec)?;
        let Some(episode_steps) = spec.max_episode_steps else {
            return Err(Error::Config(format!(
                "motion templates need episodes of a fixed length; {} has no step limit",
                spec.name
            )));
        };
        let template = MotionTemplate::new(config.clone(), width, height)?;
        let max_tau = template.tau_after(lead_in.saturating_sub(1) + episode_steps);
        Ok(Self {
            inner,
            config,
            lead_in: lead_in.max(1),
            max_tau,
            template,
        })
    }

    pub fn inner(&self) -> &E {
        &self.inner
    }

    /// The agent's template so far, `T_A`.
    pub fn template(&self) -> &MotionTemplate {
        &self.template
    }

    fn add(&mut self, observation: &Observation) {
        let frame = grey_image(observation);
        self.template
            .push(&frame)
            .expect("the inner env's frames keep the size its spec declared");
    }

    fn observation(&self) -> Observation {
        let image = self.template.to_image(self.max_tau);
        let (width, height) = image.dimensions();
        Observation::Image(
            Frame::new(height as usize, width as usize, 1, image.into_raw())
                .expect("a grey image has one byte per pixel"),
        )
    }
}

impl<E: Env> Env for MotionTemplateObservation<E> {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: format!("{}+motion-template", self.inner.spec().name),
            ..self.inner.spec()
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let first = self.inner.reset(seed);
        self.template = MotionTemplate::new(
            self.config.clone(),
            self.template.width(),
            self.template.height(),
        )
        .expect("the configuration was checked when the wrapper was made");
        for _ in 0..self.lead_in {
            self.add(&first);
        }
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let mut step = self.inner.step(action);
        self.add(&step.observation);
        step.observation = self.observation();
        step
    }

    fn render(&self) -> RgbImage {
        self.inner.render()
    }
}

/// `(width, height)` of an env's grey image observations, or why it has none.
pub(super) fn grey_frame_size(spec: &EnvSpec) -> Result<(u32, u32)> {
    match spec.observation {
        ObservationSpace::Image {
            height,
            width,
            channels: 1,
        } => Ok((width as u32, height as u32)),
        other => Err(Error::Config(format!(
            "perceptual templates need grey image observations; {} observes {other:?}",
            spec.name
        ))),
    }
}

/// A grey frame as an image; callers checked the env's spec with [`grey_frame_size`].
pub fn grey_image(observation: &Observation) -> GrayImage {
    let frame = observation
        .as_image()
        .expect("the env's spec declares image observations");
    GrayImage::from_raw(
        frame.width as u32,
        frame.height as u32,
        frame.pixels.clone(),
    )
    .expect("a grey frame has one byte per pixel")
}
