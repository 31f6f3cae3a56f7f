//! What a platformer environment is made from, checked before use.

use super::LevelSplit;
use crate::EnvError;
use crate::maze::MAX_IMAGE_SIDE;
use serde::{Deserialize, Serialize};

/// The smallest observation side in pixels accepted: the velocity patches take a sixteenth of
/// the side each, so below 16 they vanish.
pub const MIN_IMAGE_SIDE: usize = 16;

/// How hard the generated levels are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Difficulty {
    /// 40 to 56 tiles long, pits of 1 to 3 tiles, crates; nothing that moves.
    #[default]
    Easy,
    /// 64 to 96 tiles long, pits of 2 to 5 tiles, crates, saws and patrolling enemies.
    Hard,
}

impl Difficulty {
    pub fn name(self) -> &'static str {
        match self {
            Difficulty::Easy => "easy",
            Difficulty::Hard => "hard",
        }
    }
}

/// A platformer environment's settings. Missing fields take their defaults when deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlatformerConfig {
    pub difficulty: Difficulty,
    /// The set of levels `reset` draws from.
    pub split: LevelSplit,
    /// Levels in the set (at least 1): `reset(seed)` plays level `seed % levels` of the set
    /// (the split's level `first_level + seed % levels`), and
    /// [`super::Platformer::reset_to_level`] takes an index below it. 1 trains and
    /// evaluates on a single level, as the dissertation's ILPO experiments do.
    pub levels: u64,
    /// Index in the split of the set's first level: the set is levels `first_level` to
    /// `first_level + levels - 1` of the split. 0 by default; a single level of choice is
    /// `levels: 1` with its index here.
    pub first_level: u64,
    /// Steps after which an episode is truncated (at least 1).
    pub max_steps: usize,
    /// Width and height of the observation image in pixels ([`MIN_IMAGE_SIDE`] to
    /// [`MAX_IMAGE_SIDE`]).
    pub image_side: usize,
    /// Side of each of the two velocity patches, in sixteenths of the picture (1 to 8): 1 is
    /// CoinRun's small block. One tick of an action changes the velocities by a fifth of their
    /// range but moves the scene by a fraction of a pixel, so the patches are nearly all a
    /// single frame shows of it; larger patches make it a visible share of the frame.
    pub velocity_patch: usize,
}

impl Default for PlatformerConfig {
    /// Easy training levels from a set of 500 (as CoinRun's generalisation benchmark trains on),
    /// 1000-step episodes and 64x64 pictures.
    fn default() -> Self {
        Self {
            difficulty: Difficulty::Easy,
            split: LevelSplit::Train,
            levels: 500,
            first_level: 0,
            max_steps: 1000,
            image_side: 64,
            velocity_patch: 1,
        }
    }
}

impl PlatformerConfig {
    /// An error naming the first value out of its range.
    pub fn validate(&self) -> Result<(), EnvError> {
        let invalid = |reason: String| {
            Err(EnvError::InvalidConfig {
                what: "platformer configuration",
                reason,
            })
        };
        if self.levels == 0 {
            return invalid("levels must be at least 1, got 0".to_string());
        }
        if self.first_level.checked_add(self.levels).is_none() {
            return invalid(format!(
                "first_level {} plus levels {} is past the last level index",
                self.first_level, self.levels
            ));
        }
        if self.max_steps == 0 {
            return invalid("max_steps must be at least 1, got 0".to_string());
        }
        if !(MIN_IMAGE_SIDE..=MAX_IMAGE_SIDE).contains(&self.image_side) {
            return invalid(format!(
                "image_side must be in {MIN_IMAGE_SIDE}..={MAX_IMAGE_SIDE} pixels, got {}",
                self.image_side
            ));
        }
        if !(1..=MAX_VELOCITY_PATCH).contains(&self.velocity_patch) {
            return invalid(format!(
                "velocity_patch must be 1 to {MAX_VELOCITY_PATCH} sixteenths of the picture, got {}",
                self.velocity_patch
            ));
        }
        Ok(())
    }
}

/// Two patches side by side fill at most the picture's width.
const MAX_VELOCITY_PATCH: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configs_read_from_json_with_defaults_and_reject_unknown_fields() {
        let config: PlatformerConfig =
            serde_json::from_str(r#"{"difficulty": "hard", "split": "test", "levels": 1}"#)
                .unwrap();
        assert_eq!(
            config,
            PlatformerConfig {
                difficulty: Difficulty::Hard,
                split: LevelSplit::Test,
                levels: 1,
                ..PlatformerConfig::default()
            }
        );
        let round_trip: PlatformerConfig =
            serde_json::from_str(&serde_json::to_string(&config).unwrap()).unwrap();
        assert_eq!(round_trip, config);
        assert!(serde_json::from_str::<PlatformerConfig>(r#"{"level": 3}"#).is_err());
    }
}
