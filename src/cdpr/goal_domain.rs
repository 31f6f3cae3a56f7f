//! The two cross-domain goal domains of chapter 5: a handshape fingerspelling the room colour's
//! first letter, and a spectrogram of the spoken command "Go to the \[colour\] room.".

use crate::Error;
use image::RgbImage;
use perceptual_goals_envs::goals::{SpeechCommands, handshape_image};
use perceptual_goals_envs::rooms::RoomColour;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Where a goal picture comes from. Each domain has its own CDPR, unchanged across goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GoalDomain {
    Handshape,
    Speech,
}

impl GoalDomain {
    pub const ALL: [GoalDomain; 2] = [GoalDomain::Handshape, GoalDomain::Speech];

    pub fn name(self) -> &'static str {
        match self {
            GoalDomain::Handshape => "handshape",
            GoalDomain::Speech => "speech",
        }
    }

    /// Sample `seed` of the goal `colour`, an RGB picture `side` pixels square; the same seed
    /// always gives the same picture. The speech samples are the embedded recordings,
    /// pitch-shifted and noised.
    pub fn picture(self, colour: RoomColour, seed: u64, side: usize) -> RgbImage {
        match self {
            GoalDomain::Handshape => handshape_image(colour, seed, side),
            GoalDomain::Speech => SpeechCommands::embedded().spectrogram(colour, seed, side),
        }
    }
}

impl fmt::Display for GoalDomain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GoalDomain {
    type Err = Error;

    fn from_str(name: &str) -> Result<Self, Error> {
        GoalDomain::ALL
            .into_iter()
            .find(|domain| domain.name() == name)
            .ok_or_else(|| {
                Error::Config(format!(
                    "unknown goal domain {name:?}: use handshape or speech"
                ))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_ones_are_errors() {
        for domain in GoalDomain::ALL {
            assert_eq!(domain.name().parse::<GoalDomain>().unwrap(), domain);
        }
        let error = "sign".parse::<GoalDomain>().unwrap_err().to_string();
        assert!(error.contains("\"sign\""), "{error}");
    }

    #[test]
    fn pictures_are_square_and_differ_between_colours() {
        for domain in GoalDomain::ALL {
            let green = domain.picture(RoomColour::Green, 1, 60);
            assert_eq!(green.dimensions(), (60, 60));
            assert_eq!(green, domain.picture(RoomColour::Green, 1, 60));
            assert_ne!(green, domain.picture(RoomColour::Blue, 1, 60));
        }
    }
}
