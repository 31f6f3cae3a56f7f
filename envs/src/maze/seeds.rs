//! Disjoint train, validation and test levels.
//!
//! A maze is generated from its level seed, and the seed's bits name its split: bit 0 clear is
//! a training level (the other 63 bits its index); bit 0 set and bit 63 clear a validation
//! level, bit 0 set and bit 63 set a test level (the 62 bits between them its index). So no
//! seed is in two splits by construction, and training and validation levels keep the seeds
//! they had when there were only a train and a test split (the validation levels are those
//! former test levels). A [`crate::maze::Maze`] maps every reset seed into its own split: a
//! test maze never shows a training or validation level, whatever seeds a generic trainer
//! passes to `reset`.

use serde::{Deserialize, Serialize};

/// Which set of levels a maze draws from: settings are chosen on `Validation`, and `Test` is
/// only played to report them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MazeSplit {
    #[default]
    Train,
    Validation,
    Test,
}

/// Bit 0 of a level seed: set for validation and test levels.
const HELD_OUT: u64 = 1;
/// Bit 63 of a held-out level seed: set for test levels.
const TEST: u64 = 1 << 63;

impl MazeSplit {
    /// Every split, training first.
    pub const ALL: [MazeSplit; 3] = [MazeSplit::Train, MazeSplit::Validation, MazeSplit::Test];

    /// The seed of level `index` of this split. Training indices that differ only in their top
    /// bit share a level, and validation or test indices that differ only in their top two
    /// bits do (those bits make room for the split's tag), so `0..2^63` are distinct training
    /// levels and `0..2^62` distinct validation and test levels.
    pub fn level_seed(self, index: u64) -> u64 {
        let shifted = index << 1;
        match self {
            MazeSplit::Train => shifted,
            MazeSplit::Validation => (shifted | HELD_OUT) & !TEST,
            MazeSplit::Test => shifted | HELD_OUT | TEST,
        }
    }

    /// The split a level seed belongs to.
    pub fn of_level_seed(level_seed: u64) -> MazeSplit {
        match (level_seed & HELD_OUT, level_seed & TEST) {
            (0, _) => MazeSplit::Train,
            (_, 0) => MazeSplit::Validation,
            _ => MazeSplit::Test,
        }
    }

    /// The split's name, as configuration files spell it.
    pub fn name(self) -> &'static str {
        match self {
            MazeSplit::Train => "train",
            MazeSplit::Validation => "validation",
            MazeSplit::Test => "test",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn the_three_splits_level_seeds_never_overlap() {
        const INDICES: u64 = 10_000;
        let seeds = |split: MazeSplit| -> HashSet<u64> {
            (0..INDICES).map(|i| split.level_seed(i)).collect()
        };
        let [train, validation, test] = MazeSplit::ALL.map(seeds);
        for (split, levels) in MazeSplit::ALL.iter().zip([&train, &validation, &test]) {
            assert_eq!(levels.len() as u64, INDICES, "{split:?}: distinct levels");
            assert!(
                levels
                    .iter()
                    .all(|&s| MazeSplit::of_level_seed(s) == *split),
                "{split:?}: every seed classified as its own split"
            );
        }
        assert!(train.is_disjoint(&validation));
        assert!(train.is_disjoint(&test));
        assert!(validation.is_disjoint(&test));
    }

    #[test]
    fn every_index_keeps_its_split_even_with_the_top_bits_set() {
        for index in [0, 1, u64::MAX, 1 << 63, 1 << 62, 0x9E37_79B9_7F4A_7C15] {
            for split in MazeSplit::ALL {
                assert_eq!(MazeSplit::of_level_seed(split.level_seed(index)), split);
            }
        }
    }

    #[test]
    fn training_and_validation_levels_keep_the_seeds_of_the_former_train_and_test_splits() {
        // Before the validation split, level `i` had seed `(i << 1) | tag`, tag 0 train, 1 test.
        for index in (0..1000).chain([(1 << 62) - 1]) {
            assert_eq!(MazeSplit::Train.level_seed(index), index << 1);
            assert_eq!(MazeSplit::Validation.level_seed(index), (index << 1) | 1);
        }
    }

    #[test]
    fn splits_read_and_write_their_names() {
        for split in MazeSplit::ALL {
            let json = serde_json::to_string(&split).unwrap();
            assert_eq!(json, format!("\"{}\"", split.name()));
            assert_eq!(serde_json::from_str::<MazeSplit>(&json).unwrap(), split);
        }
    }
}
