//! What a rooms environment is made from, checked before use.

use crate::EnvError;
use crate::maze::{MAX_IMAGE_SIDE, MazeSplit};
use serde::{Deserialize, Serialize};

/// The smallest maze side accepted: below it three rooms with corridors between them do not fit.
pub const MIN_ROOMS_SIZE: usize = 11;
/// The largest maze side accepted, far past the experiments, so a typo cannot ask for a huge one.
pub const MAX_ROOMS_SIZE: usize = 63;

/// A rooms environment's settings. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RoomsConfig {
    /// Cells per side, the outer wall included: odd (corridors run on the odd rows and columns,
    /// walls between them on the even ones), [`MIN_ROOMS_SIZE`] to [`MAX_ROOMS_SIZE`].
    pub size: usize,
    /// Pixels per cell side in the observation image (at least 1).
    pub cell_pixels: usize,
    /// The levels `reset` draws from.
    pub split: MazeSplit,
    /// Steps after which an episode is truncated (at least 1).
    pub episode_steps: usize,
    /// Make every maze `reset` generates contain the goal's room (a level's other rooms and its
    /// walls stay the same whatever the goal). Off, some mazes lack it, which
    /// [`super::RoomsMaze::has_room`] tells.
    pub goal_in_every_maze: bool,
}

impl Default for RoomsConfig {
    /// 15x15 cells (13x13 inside the outer wall) of 4x4 pixels, a 60x60 picture: a first
    /// convolution of 11x11 filters at stride 4 then steps one cell at a time and sees about
    /// three. Episodes last the dissertation's 50 steps.
    fn default() -> Self {
        Self {
            size: 15,
            cell_pixels: 4,
            split: MazeSplit::Train,
            episode_steps: 50,
            goal_in_every_maze: true,
        }
    }
}

impl RoomsConfig {
    /// An error naming the first value out of its range.
    pub fn validate(&self) -> Result<(), EnvError> {
        let invalid = |reason: String| {
            Err(EnvError::InvalidConfig {
                what: "rooms configuration",
                reason,
            })
        };
        validate_size("rooms configuration", self.size)?;
        if self.cell_pixels == 0 {
            return invalid("cell_pixels must be at least 1, got 0".to_string());
        }
        if self.size.saturating_mul(self.cell_pixels) > MAX_IMAGE_SIDE {
            return invalid(format!(
                "the image side size * cell_pixels = {} * {} is over {MAX_IMAGE_SIDE} pixels",
                self.size, self.cell_pixels
            ));
        }
        if self.episode_steps == 0 {
            return invalid("episode_steps must be at least 1, got 0".to_string());
        }
        Ok(())
    }

    /// Width and height of the observation image in pixels.
    pub fn image_side(&self) -> usize {
        self.size * self.cell_pixels
    }
}

/// An error unless `size` is a side a rooms maze can be generated at; `what` names the caller.
pub(super) fn validate_size(what: &'static str, size: usize) -> Result<(), EnvError> {
    if (MIN_ROOMS_SIZE..=MAX_ROOMS_SIZE).contains(&size) && size % 2 == 1 {
        Ok(())
    } else {
        Err(EnvError::InvalidConfig {
            what,
            reason: format!(
                "size must be odd and in {MIN_ROOMS_SIZE}..={MAX_ROOMS_SIZE} cells, got {size}"
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(config: RoomsConfig) -> String {
        match config.validate() {
            Err(EnvError::InvalidConfig { reason, .. }) => reason,
            other => panic!("{config:?} gave {other:?}"),
        }
    }

    #[test]
    fn bad_values_are_errors_that_name_them() {
        let default = RoomsConfig::default();
        assert!(default.validate().is_ok());
        assert_eq!(default.image_side(), 60);
        for size in [0, 9, 12, MAX_ROOMS_SIZE + 2] {
            let config = RoomsConfig {
                size,
                ..default.clone()
            };
            assert!(reason(config).contains("size"), "{size}");
        }
        let no_pixels = RoomsConfig {
            cell_pixels: 0,
            ..default.clone()
        };
        assert!(reason(no_pixels).contains("cell_pixels"));
        let huge = RoomsConfig {
            size: 63,
            cell_pixels: 100,
            ..default.clone()
        };
        assert!(reason(huge).contains("image side"));
        let no_steps = RoomsConfig {
            episode_steps: 0,
            ..default
        };
        assert!(reason(no_steps).contains("episode_steps"));
    }

    #[test]
    fn configs_read_from_json_with_defaults_and_reject_unknown_fields() {
        let config: RoomsConfig = serde_json::from_str(r#"{"size": 13, "split": "test"}"#).unwrap();
        assert_eq!(
            config,
            RoomsConfig {
                size: 13,
                split: MazeSplit::Test,
                ..RoomsConfig::default()
            }
        );
        assert!(serde_json::from_str::<RoomsConfig>(r#"{"rooms": 2}"#).is_err());
    }
}
