//! What a maze environment is made from, checked before use.

use super::MazeSplit;
use crate::EnvError;
use serde::{Deserialize, Serialize};

/// The largest maze side accepted. Obstacle generation checks connectivity once per obstacle
/// cell (about `size^4` cell visits per reset), which is milliseconds at 25 but seconds past a
/// few hundred; larger sizes are far outside the experiments and more likely a typo.
pub const MAX_MAZE_SIZE: usize = 128;
/// The largest observation side in pixels accepted, so a typo cannot ask for gigabytes.
pub const MAX_IMAGE_SIDE: usize = 4096;

/// The kind of maze generated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MazeFamily {
    /// No obstacles: the agent only has to find the goal; the image's edge is the wall.
    #[default]
    Empty,
    /// Random wall segments cover about 30% of the cells; the agent must go around them. Every
    /// free cell stays reachable from every other.
    Obstacles,
}

/// A maze environment's settings. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MazeConfig {
    /// Cells per side (at least 2, at most [`MAX_MAZE_SIZE`]).
    pub size: usize,
    pub family: MazeFamily,
    /// The levels `reset` draws from; see [`MazeSplit`].
    pub split: MazeSplit,
    /// Pixels per cell side in the observation image (at least 1).
    pub cell_pixels: usize,
    /// Side of the observation in cells (at least `size`); `None` for `size`. A larger canvas
    /// shows the maze in its top-left corner, the rest drawn as obstacles, so mazes of several
    /// sizes share one image size and one value network can see them all.
    pub canvas_cells: Option<usize>,
    /// On a larger canvas, put each level at an offset drawn from its seed instead of the
    /// top-left corner, so smaller training mazes cover every part of the canvas.
    pub place_randomly: bool,
    /// Steps after which an episode is truncated; `None` for `4 * size^2`, which stays in step
    /// with the size when a configuration changes it. A shortest path visits each cell at most
    /// once, so is shorter than `size^2`: four times that leaves an exploring agent room to
    /// wander and still bounds a failed episode.
    pub max_steps: Option<usize>,
    /// Reward on every step, added to the +1 for reaching the goal (e.g. -0.01 for a step cost).
    pub step_reward: f64,
}

impl Default for MazeConfig {
    /// A 10x10 empty training maze with 2x2-pixel cells and a sparse +1 at the goal.
    fn default() -> Self {
        Self {
            size: 10,
            family: MazeFamily::Empty,
            split: MazeSplit::Train,
            cell_pixels: 2,
            canvas_cells: None,
            place_randomly: false,
            max_steps: None,
            step_reward: 0.0,
        }
    }
}

impl MazeConfig {
    /// An error naming the first value out of its range.
    pub fn validate(&self) -> Result<(), EnvError> {
        let invalid = |reason: String| {
            Err(EnvError::InvalidConfig {
                what: "maze configuration",
                reason,
            })
        };
        if !(2..=MAX_MAZE_SIZE).contains(&self.size) {
            return invalid(format!(
                "size must be in 2..={MAX_MAZE_SIZE} cells, got {}",
                self.size
            ));
        }
        if self.cell_pixels == 0 {
            return invalid("cell_pixels must be at least 1, got 0".to_string());
        }
        if let Some(canvas) = self.canvas_cells
            && canvas < self.size
        {
            return invalid(format!(
                "canvas_cells must be at least the size {}, got {canvas}",
                self.size
            ));
        }
        if self.canvas().saturating_mul(self.cell_pixels) > MAX_IMAGE_SIDE {
            return invalid(format!(
                "the image side canvas * cell_pixels = {} * {} is over {MAX_IMAGE_SIDE} pixels",
                self.canvas(),
                self.cell_pixels
            ));
        }
        if self.max_steps == Some(0) {
            return invalid("max_steps must be at least 1, got 0".to_string());
        }
        if !self.step_reward.is_finite() {
            return invalid(format!(
                "step_reward must be finite, got {}",
                self.step_reward
            ));
        }
        Ok(())
    }

    /// The step at which episodes are truncated.
    pub fn step_limit(&self) -> usize {
        self.max_steps.unwrap_or(4 * self.size * self.size)
    }

    /// Side of the observation in cells.
    pub fn canvas(&self) -> usize {
        self.canvas_cells.unwrap_or(self.size)
    }

    /// Width and height of the observation image in pixels.
    pub fn image_side(&self) -> usize {
        self.canvas() * self.cell_pixels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(config: MazeConfig) -> String {
        match config.validate() {
            Err(EnvError::InvalidConfig { reason, .. }) => reason,
            other => panic!("{config:?} gave {other:?}"),
        }
    }

    #[test]
    fn bad_values_are_errors_that_name_them() {
        let default = MazeConfig::default();
        assert!(default.validate().is_ok());
        for size in [0, 1, MAX_MAZE_SIZE + 1] {
            assert!(
                reason(MazeConfig {
                    size,
                    ..default.clone()
                })
                .contains("size")
            );
        }
        let no_pixels = MazeConfig {
            cell_pixels: 0,
            ..default.clone()
        };
        assert!(reason(no_pixels).contains("cell_pixels"));
        let huge_image = MazeConfig {
            size: 100,
            cell_pixels: 100,
            ..default.clone()
        };
        assert!(reason(huge_image).contains("image side"));
        let no_steps = MazeConfig {
            max_steps: Some(0),
            ..default.clone()
        };
        assert!(reason(no_steps).contains("max_steps"));
        let nan_reward = MazeConfig {
            step_reward: f64::NAN,
            ..default
        };
        assert!(reason(nan_reward).contains("step_reward"));
    }

    #[test]
    fn the_default_step_limit_follows_the_size() {
        let config = MazeConfig {
            size: 7,
            ..MazeConfig::default()
        };
        assert_eq!(config.step_limit(), 4 * 49);
        let fixed = MazeConfig {
            max_steps: Some(30),
            ..config
        };
        assert_eq!(fixed.step_limit(), 30);
    }

    #[test]
    fn configs_read_from_json_with_defaults_and_reject_unknown_fields() {
        let config: MazeConfig =
            serde_json::from_str(r#"{"size": 25, "family": "obstacles", "split": "test"}"#)
                .unwrap();
        assert_eq!(
            config,
            MazeConfig {
                size: 25,
                family: MazeFamily::Obstacles,
                split: MazeSplit::Test,
                ..MazeConfig::default()
            }
        );
        let round_trip: MazeConfig =
            serde_json::from_str(&serde_json::to_string(&config).unwrap()).unwrap();
        assert_eq!(round_trip, config);
        assert!(serde_json::from_str::<MazeConfig>(r#"{"sise": 25}"#).is_err());
    }
}
