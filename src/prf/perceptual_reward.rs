//! The perceptual reward function `F(T_A, T_G) = 1 / e^{D(T_A, T_G)}` with
//! `D = ||H(T_A) - H(T_G)||^2` over HOG features (eq. 24-25).

use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_models::{Hog, HogConfig};
use serde::{Deserialize, Serialize};

/// A grey picture as f32 values, row-major: a mirror state, a goal image or a motion template.
#[derive(Debug, Clone, PartialEq)]
pub struct Template {
    pub height: usize,
    pub width: usize,
    pub values: Vec<f32>,
}

impl Template {
    /// A template of `values`, which must hold `height * width` of them.
    pub fn new(height: usize, width: usize, values: Vec<f32>) -> Result<Self> {
        if values.len() != height * width || values.is_empty() {
            return Err(Error::Config(format!(
                "a {height}x{width} template needs {} values, got {}",
                height * width,
                values.len()
            )));
        }
        Ok(Self {
            height,
            width,
            values,
        })
    }

    /// The square around what differs from the background (the top-left value by more than
    /// `tolerance`), with `margin` of its side added around it, resampled to this template's
    /// size: the "cropped template" that eq. 25 compares, so the same motion or face gives the
    /// same features wherever and however large it appears in the frame. A template with no
    /// content becomes all background.
    pub fn cropped_to_content(&self, tolerance: f32, margin: f32) -> Template {
        let background = self.values[0];
        let (mut top, mut left, mut bottom, mut right) = (usize::MAX, usize::MAX, 0, 0);
        for (i, v) in self.values.iter().enumerate() {
            if (v - background).abs() > tolerance {
                let (y, x) = (i / self.width, i % self.width);
                top = top.min(y);
                bottom = bottom.max(y);
                left = left.min(x);
                right = right.max(x);
            }
        }
        if top == usize::MAX {
            return Template {
                values: vec![background; self.values.len()],
                ..self.clone()
            };
        }
        let side = ((bottom - top + 1).max(right - left + 1) as f32) * (1.0 + 2.0 * margin);
        let centre_y = (top + bottom + 1) as f32 / 2.0;
        let centre_x = (left + right + 1) as f32 / 2.0;
        let mut values = Vec::with_capacity(self.values.len());
        for y in 0..self.height {
            for x in 0..self.width {
                let source_y =
                    centre_y + ((y as f32 + 0.5) / self.height as f32 - 0.5) * side - 0.5;
                let source_x = centre_x + ((x as f32 + 0.5) / self.width as f32 - 0.5) * side - 0.5;
                values.push(self.bilinear(source_y, source_x, background));
            }
        }
        Template {
            values,
            ..self.clone()
        }
    }

    /// The value at fractional pixel `(y, x)`, interpolated; `outside` beyond the edges.
    fn bilinear(&self, y: f32, x: f32, outside: f32) -> f32 {
        let at = |yy: isize, xx: isize| {
            if yy < 0 || xx < 0 || yy >= self.height as isize || xx >= self.width as isize {
                outside
            } else {
                self.values[yy as usize * self.width + xx as usize]
            }
        };
        let (y0, x0) = (y.floor(), x.floor());
        let (fy, fx) = (y - y0, x - x0);
        let (y0, x0) = (y0 as isize, x0 as isize);
        let top = at(y0, x0) * (1.0 - fx) + at(y0, x0 + 1) * fx;
        let bottom = at(y0 + 1, x0) * (1.0 - fx) + at(y0 + 1, x0 + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// The grey levels of a one-channel observation frame.
    pub fn from_grey_frame(frame: &perceptual_goals_envs::Frame) -> Self {
        Self {
            height: frame.height,
            width: frame.width,
            values: frame.pixels.iter().map(|&p| f32::from(p)).collect(),
        }
    }

    /// The grey levels of a picture.
    pub fn from_gray(image: &image::GrayImage) -> Self {
        Self {
            height: image.height() as usize,
            width: image.width() as usize,
            values: image.as_raw().iter().map(|&p| f32::from(p)).collect(),
        }
    }
}

/// How templates are cropped before HOG: see [`Template::cropped_to_content`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cropping {
    /// How far from the background value a pixel must be to count as content.
    pub tolerance: f32,
    /// Border added on each side, as a share of the content's side.
    pub margin: f32,
}

/// `F` against one fixed goal template, with the goal's HOG computed once.
///
/// One deliberate difference from eq. 25: `D` is averaged over HOG blocks instead of summed.
/// Every block has unit norm, so the summed distance grows with the number of blocks (a 64x64
/// template at 0.05 h cells has 361 of them) and `e^{-D}` of any two different pictures
/// underflows to 0, a reward that does not vary. Per block, `D` lies in [0, 2] and `F` in
/// [e^-2, 1]; its order over templates, and so the optimal policy's aim, is eq. 25's.
pub struct PerceptualReward {
    hog: Hog,
    goal: Tensor<2>,
    blocks: usize,
    crop: Option<Cropping>,
    device: Device,
}

impl PerceptualReward {
    /// The reward for reaching `goal`, with HOG cells of `cell_fraction` of its height
    /// (appendix A.1: 0.05), on templates cropped by `crop` (`None`: whole frames).
    pub fn new(
        goal: &Template,
        cell_fraction: f64,
        crop: Option<Cropping>,
        device: &Device,
    ) -> Result<Self> {
        let config = HogConfig::with_cell_fraction(goal.height, goal.width, cell_fraction);
        let hog = config.try_init().map_err(Error::Config)?;
        let blocks = config.blocks_wide() * config.blocks_high();
        let mut reward = Self {
            hog,
            goal: Tensor::zeros([1, config.features()], device),
            blocks,
            crop,
            device: device.clone(),
        };
        reward.goal = reward.features(std::slice::from_ref(goal))?;
        Ok(reward)
    }

    /// `(height, width)` of the goal template, which every agent template must share.
    pub fn template_size(&self) -> (usize, usize) {
        let config = self.hog.config();
        (config.height, config.width)
    }

    /// `[n, features]` HOG descriptors of `templates` (all of the goal's size).
    pub fn features(&self, templates: &[Template]) -> Result<Tensor<2>> {
        let config = self.hog.config();
        if templates.is_empty() {
            return Err(Error::Config("no templates to describe".into()));
        }
        let mut values = Vec::with_capacity(templates.len() * config.height * config.width);
        for template in templates {
            if (template.height, template.width) != (config.height, config.width) {
                return Err(Error::Config(format!(
                    "a template of {}x{} cannot be compared with a goal of {}x{}",
                    template.height, template.width, config.height, config.width
                )));
            }
            match self.crop {
                Some(c) => values.extend(template.cropped_to_content(c.tolerance, c.margin).values),
                None => values.extend_from_slice(&template.values),
            }
        }
        let shape = [templates.len(), 1, config.height, config.width];
        let images = Tensor::from_data(TensorData::new(values, shape), &self.device);
        self.hog.forward(images).map_err(Error::Config)
    }

    /// `D(T_A, T_G)` per block for each template, in one batched HOG pass.
    pub fn distances(&self, templates: &[Template]) -> Result<Vec<f64>> {
        let features = self.features(templates)?;
        let squared = (features - self.goal.clone()).powi_scalar(2).sum_dim(1);
        let values: Vec<f32> = squared
            .div_scalar(self.blocks as f64)
            .into_data()
            .try_to_vec::<f32>()
            .map_err(|e| Error::Model(format!("reading HOG distances: {e:?}")))?;
        Ok(values.into_iter().map(f64::from).collect())
    }

    /// `F(T_A, T_G) = e^{-D}` for one agent template.
    pub fn reward(&self, template: &Template) -> Result<f64> {
        let distance = self.distances(std::slice::from_ref(template))?[0];
        Ok((-distance).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(side: usize, centre: f32, radius: f32) -> Template {
        let values = (0..side * side)
            .map(|i| {
                let (x, y) = ((i % side) as f32, (i / side) as f32);
                let r = ((x - centre).powi(2) + (y - centre).powi(2)).sqrt();
                if r < radius { 255.0 } else { 0.0 }
            })
            .collect();
        Template::new(side, side, values).unwrap()
    }

    #[test]
    fn reward_is_one_at_the_goal_and_falls_as_the_picture_departs() {
        let device = crate::device::ndarray();
        let goal = disc(40, 20.0, 10.0);
        let prf = PerceptualReward::new(&goal, 0.1, None, &device).unwrap();
        let at_goal = prf.reward(&goal).unwrap();
        let near = prf.reward(&disc(40, 20.0, 9.0)).unwrap();
        let far = prf.reward(&disc(40, 20.0, 4.0)).unwrap();
        assert!((at_goal - 1.0).abs() < 1e-6, "{at_goal}");
        assert!(at_goal > near && near > far, "{at_goal} {near} {far}");
        assert!(far >= (-2.0f64).exp() - 1e-6);
    }

    #[test]
    fn cropping_makes_the_same_content_match_wherever_and_however_large_it_is() {
        let device = crate::device::ndarray();
        let crop = Some(Cropping {
            tolerance: 0.0,
            margin: 0.1,
        });
        let goal = disc(40, 20.0, 10.0);
        let elsewhere_smaller = disc(40, 12.0, 6.0);
        let cropped = PerceptualReward::new(&goal, 0.1, crop, &device).unwrap();
        let whole = PerceptualReward::new(&goal, 0.1, None, &device).unwrap();
        let with_crop = cropped.reward(&elsewhere_smaller).unwrap();
        let without = whole.reward(&elsewhere_smaller).unwrap();
        // Resampling softens the smaller disc's edge, so the match is close, not exact.
        assert!(with_crop > without + 0.2, "{with_crop} vs {without}");
        // Nothing to crop: all background.
        let empty = Template::new(4, 4, vec![0.0; 16]).unwrap();
        assert_eq!(empty.cropped_to_content(0.0, 0.1), empty);
    }

    #[test]
    fn templates_of_another_size_are_errors() {
        let device = crate::device::ndarray();
        let prf = PerceptualReward::new(&disc(40, 20.0, 10.0), 0.1, None, &device).unwrap();
        let err = prf.reward(&disc(20, 10.0, 5.0)).unwrap_err();
        assert!(
            err.to_string()
                .contains("20x20 cannot be compared with a goal of 40x40"),
            "{err}"
        );
        assert!(Template::new(2, 2, vec![0.0; 3]).is_err());
    }
}
