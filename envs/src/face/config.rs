//! The robot face environment's settings, checked before use.

use crate::EnvError;
use crate::maze::MAX_IMAGE_SIDE;
use serde::{Deserialize, Serialize};

/// The smallest picture side accepted: below it lids, lips and brows are under a pixel and
/// some action units stop showing.
pub const MIN_FACE_SIDE: usize = 36;

/// A robot face environment's settings. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaceConfig {
    /// Side of the square grayscale observation in pixels ([`MIN_FACE_SIDE`] to
    /// [`MAX_IMAGE_SIDE`]).
    pub size: usize,
    /// Steps after which an episode is truncated (at least 1).
    pub episode_steps: usize,
}

impl Default for FaceConfig {
    /// 64x64 pictures and the dissertation's 10-step episodes.
    fn default() -> Self {
        Self {
            size: 64,
            episode_steps: 10,
        }
    }
}

impl FaceConfig {
    /// An error naming the first value out of its range.
    pub fn validate(&self) -> Result<(), EnvError> {
        validate_side("face configuration", self.size)?;
        if self.episode_steps == 0 {
            return Err(EnvError::InvalidConfig {
                what: "face configuration",
                reason: "episode_steps must be at least 1, got 0".to_string(),
            });
        }
        Ok(())
    }
}

/// An error unless `size` is a picture side a face can be drawn at; `what` names the caller.
pub(super) fn validate_side(what: &'static str, size: usize) -> Result<(), EnvError> {
    if (MIN_FACE_SIDE..=MAX_IMAGE_SIDE).contains(&size) {
        Ok(())
    } else {
        Err(EnvError::InvalidConfig {
            what,
            reason: format!(
                "size must be in {MIN_FACE_SIDE}..={MAX_IMAGE_SIDE} pixels, got {size}"
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(config: FaceConfig) -> String {
        match config.validate() {
            Err(EnvError::InvalidConfig { reason, .. }) => reason,
            other => panic!("{config:?} gave {other:?}"),
        }
    }

    #[test]
    fn bad_values_are_errors_that_name_them() {
        assert!(FaceConfig::default().validate().is_ok());
        for size in [0, MIN_FACE_SIDE - 1, MAX_IMAGE_SIDE + 1] {
            let config = FaceConfig {
                size,
                ..FaceConfig::default()
            };
            assert!(reason(config).contains("size"));
        }
        let no_steps = FaceConfig {
            episode_steps: 0,
            ..FaceConfig::default()
        };
        assert!(reason(no_steps).contains("episode_steps"));
        let smallest = FaceConfig {
            size: MIN_FACE_SIDE,
            episode_steps: 1,
        };
        assert!(smallest.validate().is_ok());
    }

    #[test]
    fn configs_read_from_json_with_defaults_and_reject_unknown_fields() {
        let config: FaceConfig = serde_json::from_str(r#"{"size": 84}"#).unwrap();
        assert_eq!(
            config,
            FaceConfig {
                size: 84,
                ..FaceConfig::default()
            }
        );
        assert!(serde_json::from_str::<FaceConfig>(r#"{"steps": 5}"#).is_err());
    }
}
