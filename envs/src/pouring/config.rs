//! The size of a pouring video, checked before rendering.

use crate::EnvError;
use crate::maze::MAX_IMAGE_SIDE;
use serde::{Deserialize, Serialize};

/// The smallest frame side accepted: below it the glass walls, stream and jug are a pixel or two
/// and merge into one another.
const MIN_SIDE: usize = 16;

/// A pouring video's size. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PouringConfig {
    /// Frame width in pixels (16 to [`MAX_IMAGE_SIDE`]).
    pub width: usize,
    /// Frame height in pixels (16 to [`MAX_IMAGE_SIDE`]).
    pub height: usize,
    /// Frames per video (at least 2: the empty glass and the full one).
    pub frames: usize,
}

impl Default for PouringConfig {
    /// 64x64 frames, 40 per video.
    fn default() -> Self {
        Self {
            width: 64,
            height: 64,
            frames: 40,
        }
    }
}

impl PouringConfig {
    /// An error naming the first value out of its range.
    pub fn validate(&self) -> Result<(), EnvError> {
        let invalid = |reason: String| {
            Err(EnvError::InvalidConfig {
                what: "pouring configuration",
                reason,
            })
        };
        for (name, side) in [("width", self.width), ("height", self.height)] {
            if !(MIN_SIDE..=MAX_IMAGE_SIDE).contains(&side) {
                return invalid(format!(
                    "{name} must be in {MIN_SIDE}..={MAX_IMAGE_SIDE} pixels, got {side}"
                ));
            }
        }
        if self.frames < 2 {
            return invalid(format!(
                "frames must be at least 2 (an empty and a full glass), got {}",
                self.frames
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(config: PouringConfig) -> String {
        match config.validate() {
            Err(EnvError::InvalidConfig { reason, .. }) => reason,
            other => panic!("{config:?} gave {other:?}"),
        }
    }

    #[test]
    fn bad_values_are_errors_that_name_them() {
        let default = PouringConfig::default();
        assert!(default.validate().is_ok());
        for width in [0, 15, MAX_IMAGE_SIDE + 1] {
            let config = PouringConfig {
                width,
                ..default.clone()
            };
            assert!(reason(config).contains("width"));
        }
        for height in [0, 15, MAX_IMAGE_SIDE + 1] {
            let config = PouringConfig {
                height,
                ..default.clone()
            };
            assert!(reason(config).contains("height"));
        }
        for frames in [0, 1] {
            let config = PouringConfig {
                frames,
                ..default.clone()
            };
            assert!(reason(config).contains("frames"));
        }
        let smallest = PouringConfig {
            width: 16,
            height: 16,
            frames: 2,
        };
        assert!(smallest.validate().is_ok());
    }

    #[test]
    fn configs_read_from_json_with_defaults_and_reject_unknown_fields() {
        let config: PouringConfig = serde_json::from_str(r#"{"frames": 12}"#).unwrap();
        assert_eq!(
            config,
            PouringConfig {
                frames: 12,
                ..PouringConfig::default()
            }
        );
        let round_trip: PouringConfig =
            serde_json::from_str(&serde_json::to_string(&config).unwrap()).unwrap();
        assert_eq!(round_trip, config);
        assert!(serde_json::from_str::<PouringConfig>(r#"{"frame": 12}"#).is_err());
    }
}
