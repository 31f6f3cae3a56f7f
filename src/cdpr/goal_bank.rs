//! A fixed set of goal pictures per colour, drawn once: the "dataset" of a goal domain. Training,
//! validation and test banks come from disjoint seeds, so held-out goals are unseen samples.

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
    fn the_three_splits_banks_share_no_picture() {
        let banks = MazeSplit::ALL.map(|split| GoalBank::new(GoalDomain::Handshape, split, 3, 32));
        assert_eq!(banks[0].per_colour(), 3);
        for (i, one) in banks.iter().enumerate() {
            for other in &banks[i + 1..] {
                for colour in RoomColour::ALL {
                    for a in 0..3 {
                        for b in 0..3 {
                            assert_ne!(one.picture(colour, a), other.picture(colour, b));
                        }
                    }
                }
            }
        }
    }
}
