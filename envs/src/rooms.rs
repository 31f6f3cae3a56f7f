//! Mazes with coloured rooms, where a goal names the room to reach: the environment of the
//! dissertation's cross-domain perceptual reward experiments (chapter 5). A goal is given as a
//! picture from another domain (a handshape, a spoken command: see [`crate::goals`]), so a
//! learned reward, not the room's coordinates, must tell the agent where to go.
//!
//! [`Rooms`] is the environment, [`RoomsConfig`] its settings, [`RoomsMaze`] one generated maze
//! with its [`Room`]s, and [`RoomColour`] the goals. Levels come from disjoint train,
//! validation and test seeds, as the grid mazes' do ([`crate::maze::MazeSplit`]).

mod colour;
mod config;
mod env;
mod generation;
mod layout;
mod render;
mod room;

pub use colour::RoomColour;
pub use config::{MAX_ROOMS_SIZE, MIN_ROOMS_SIZE, RoomsConfig};
pub use env::Rooms;
pub use layout::RoomsMaze;
pub use render::{AGENT_COLOUR, FLOOR_COLOUR, MAZE_COLOURS, WALL_COLOUR};
pub use room::Room;
