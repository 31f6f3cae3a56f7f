//! The colours a room can have, and so the goals of the rooms task.

use crate::EnvError;
use image::Rgb;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A room's colour: the goal names the room of one colour, and each colour is in a maze at most
/// once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoomColour {
    Green,
    Blue,
    Yellow,
}

impl RoomColour {
    pub const ALL: [RoomColour; 3] = [Self::Green, Self::Blue, Self::Yellow];

    pub fn name(self) -> &'static str {
        match self {
            Self::Green => "green",
            Self::Blue => "blue",
            Self::Yellow => "yellow",
        }
    }

    /// The colour's first letter, which the handshape goal fingerspells.
    pub fn letter(self) -> char {
        match self {
            Self::Green => 'G',
            Self::Blue => 'B',
            Self::Yellow => 'Y',
        }
    }

    /// The floor of a room of this colour in maze pictures. None is grey or has red over green
    /// over blue, so no spectrogram or handshape pixel can match it.
    pub const fn tint(self) -> Rgb<u8> {
        match self {
            Self::Green => Rgb([70, 176, 82]),
            Self::Blue => Rgb([62, 110, 226]),
            Self::Yellow => Rgb([232, 232, 60]),
        }
    }
}

impl fmt::Display for RoomColour {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RoomColour {
    type Err = EnvError;

    /// A colour by its name, in any case.
    fn from_str(name: &str) -> Result<Self, EnvError> {
        Self::ALL
            .into_iter()
            .find(|colour| colour.name().eq_ignore_ascii_case(name))
            .ok_or_else(|| EnvError::UnknownRoomColour {
                name: name.to_string(),
                known: Self::ALL.map(Self::name).join(", "),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_in_any_case_and_unknown_ones_list_the_known() {
        for colour in RoomColour::ALL {
            assert_eq!(colour.name().parse::<RoomColour>().unwrap(), colour);
            let shouted = colour.name().to_uppercase();
            assert_eq!(shouted.parse::<RoomColour>().unwrap(), colour);
            assert_eq!(colour.to_string(), colour.name());
        }
        let error = "red".parse::<RoomColour>().unwrap_err();
        assert!(matches!(error, EnvError::UnknownRoomColour { .. }));
        assert_eq!(
            error.to_string(),
            "unknown room colour 'red'; known colours: green, blue, yellow"
        );
    }

    #[test]
    fn letters_are_the_first_letters_and_serde_uses_the_names() {
        for colour in RoomColour::ALL {
            let first = colour.name().chars().next().unwrap();
            assert_eq!(colour.letter(), first.to_ascii_uppercase());
            let json = serde_json::to_string(&colour).unwrap();
            assert_eq!(json, format!("\"{}\"", colour.name()));
        }
    }
}
