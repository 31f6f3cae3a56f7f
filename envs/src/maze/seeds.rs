//! Disjoint train and test levels.
//!
//! A maze is generated from its level seed. The lowest bit of a level seed names its split (0
//! train, 1 test) and the other 63 bits the level's index in the split, so no seed is in both
//! splits by construction. A [`crate::maze::Maze`] maps every reset seed into its own split: a
//! test maze never shows a training level, whatever seeds a generic trainer passes to `reset`.

use serde::{Deserialize, Serialize};

/// Which set of levels a maze draws from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MazeSplit {
    #[default]
    Train,
    Test,
}

impl MazeSplit {
    /// The seed of level `index` of this split. Indices that differ only in their top bit share
    /// a level (the bit makes room for the split's tag), so `0..2^63` are distinct levels.
    pub fn level_seed(self, index: u64) -> u64 {
        (index << 1) | self.tag()
    }

    /// The split a level seed belongs to.
    pub fn of_level_seed(level_seed: u64) -> MazeSplit {
        if level_seed & 1 == 0 {
            MazeSplit::Train
        } else {
            MazeSplit::Test
        }
    }

    fn tag(self) -> u64 {
        match self {
            MazeSplit::Train => 0,
            MazeSplit::Test => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn train_and_test_level_seeds_never_overlap() {
        const INDICES: u64 = 10_000;
        let train: HashSet<u64> = (0..INDICES)
            .map(|i| MazeSplit::Train.level_seed(i))
            .collect();
        let test: HashSet<u64> = (0..INDICES)
            .map(|i| MazeSplit::Test.level_seed(i))
            .collect();
        assert_eq!(train.len() as u64, INDICES);
        assert_eq!(test.len() as u64, INDICES);
        assert!(train.is_disjoint(&test));
        assert!(
            train
                .iter()
                .all(|&s| MazeSplit::of_level_seed(s) == MazeSplit::Train)
        );
        assert!(
            test.iter()
                .all(|&s| MazeSplit::of_level_seed(s) == MazeSplit::Test)
        );
    }

    #[test]
    fn every_index_keeps_its_split_even_with_the_top_bit_set() {
        for index in [0, 1, u64::MAX, 1 << 63, 0x9E37_79B9_7F4A_7C15] {
            for split in [MazeSplit::Train, MazeSplit::Test] {
                assert_eq!(MazeSplit::of_level_seed(split.level_seed(index)), split);
            }
        }
    }
}
