//! Which held-out split an experiment reports its figures on. Settings are chosen on the
//! validation split only; the test split is run for the report, so its figures were never
//! looked at while tuning (docs/splits.md).

use perceptual_goals_envs::maze::MazeSplit;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// What a test-split run adds to every seed of its validation-split twin. The seeds settings
/// were tuned with start at 0 and stay below it, so a reported run never reuses one.
pub const TEST_SEED_OFFSET: u64 = 1000;

/// The split an experiment's reported figures come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum EvalSplit {
    /// The levels, goal samples, videos and seeds every setting was tuned on.
    Validation,
    /// Levels, goal samples, videos and seeds no setting was chosen on.
    #[default]
    Test,
}

impl EvalSplit {
    /// The levels (mazes, rooms, platformer levels) and goal samples scored or played.
    pub fn levels(self) -> MazeSplit {
        match self {
            EvalSplit::Validation => MazeSplit::Validation,
            EvalSplit::Test => MazeSplit::Test,
        }
    }

    /// The seed a run on this split uses where its validation twin uses `seed`.
    pub fn seed(self, seed: u64) -> u64 {
        match self {
            EvalSplit::Validation => seed,
            EvalSplit::Test => seed + TEST_SEED_OFFSET,
        }
    }

    /// The seeds of `count` held-out videos (pouring): from 1000 on validation, from
    /// 1,000,000 on test, both past any training video's seed.
    pub fn video_seeds(self, count: usize) -> Range<u64> {
        let first = match self {
            EvalSplit::Validation => 1000,
            EvalSplit::Test => 1_000_000,
        };
        first..first + count as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_runs_use_other_levels_seeds_and_videos_than_validation_runs() {
        let (validation, test) = (EvalSplit::Validation, EvalSplit::Test);
        assert_eq!(validation.levels(), MazeSplit::Validation);
        assert_eq!(test.levels(), MazeSplit::Test);
        assert_eq!(validation.seed(3), 3, "validation keeps the tuned seeds");
        assert_eq!(test.seed(3), 1003);
        let tuned: Vec<u64> = (0..TEST_SEED_OFFSET).map(|s| validation.seed(s)).collect();
        assert!((0..100).all(|s| !tuned.contains(&test.seed(s))));
        let (seen, unseen) = (validation.video_seeds(5), test.video_seeds(5));
        assert_eq!(seen, 1000..1005, "validation keeps the tuned videos");
        assert!(unseen.start >= seen.end);
    }

    #[test]
    fn splits_default_to_test_and_read_their_names() {
        assert_eq!(EvalSplit::default(), EvalSplit::Test);
        for (split, name) in [
            (EvalSplit::Validation, "\"validation\""),
            (EvalSplit::Test, "\"test\""),
        ] {
            assert_eq!(serde_json::to_string(&split).unwrap(), name);
            assert_eq!(serde_json::from_str::<EvalSplit>(name).unwrap(), split);
        }
    }
}
