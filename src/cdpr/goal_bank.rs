//! A fixed set of goal pictures per colour, drawn once: the "dataset" of a goal domain. Training
//! and testing banks come from disjoint seeds, so test goals are unseen samples.

use super::GoalDomain;
use image::RgbImage;
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_envs::rooms::RoomColour;

/// `per_colour` pictures of each room colour in one domain and split.
#[derive(Debug, Clone)]
pub struct GoalBank {
    domain: GoalDomain,
    /// Indexed by the colour's place in [`RoomColour::ALL`].
    pictures: [Vec<RgbImage>; 3],
}

/// The place of `colour` in [`RoomColour::ALL`].
pub(super) fn colour_index(colour: RoomColour) -> usize {
    RoomColour::ALL
        .iter()
        .position(|&c| c == colour)
        .expect("ALL lists every colour")
}

impl GoalBank {
    /// Draws sample seeds `split.level_seed(0..per_colour)` of every colour, one thread per
    /// colour (spectrograms take milliseconds each).
    pub fn new(domain: GoalDomain, split: MazeSplit, per_colour: usize, side: usize) -> Self {
        let pictures = std::thread::scope(|scope| {
            let handles = RoomColour::ALL.map(|colour| {
                scope.spawn(move || {
                    (0..per_colour as u64)
                        .map(|k| domain.picture(colour, split.level_seed(k), side))
                        .collect::<Vec<_>>()
                })
            });
            handles.map(|h| h.join().expect("drawing goal pictures does not panic"))
        });
        Self { domain, pictures }
    }

    pub fn domain(&self) -> GoalDomain {
        self.domain
    }

    /// Pictures per colour.
    pub fn per_colour(&self) -> usize {
        self.pictures[0].len()
    }

    /// Picture `k` of `colour`.
    pub fn picture(&self, colour: RoomColour, k: usize) -> &RgbImage {
        &self.pictures[colour_index(colour)][k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn train_and_test_banks_share_no_picture() {
        let train = GoalBank::new(GoalDomain::Handshape, MazeSplit::Train, 3, 32);
        let test = GoalBank::new(GoalDomain::Handshape, MazeSplit::Test, 3, 32);
        assert_eq!(train.per_colour(), 3);
        for colour in RoomColour::ALL {
            for a in 0..3 {
                for b in 0..3 {
                    assert_ne!(train.picture(colour, a), test.picture(colour, b));
                }
            }
        }
    }
}
