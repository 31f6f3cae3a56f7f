//! A side-scrolling platformer after OpenAI's CoinRun: the visual environment of the
//! dissertation's PVO (section 6.4.0.4) and ILPO (section 7.3.5) experiments. The agent runs and
//! jumps over pits, crates and, in hard levels, saws and patrolling enemies to a coin at the
//! far right of a procedurally generated level, and sees a camera that follows it, with its
//! velocities in a corner of the picture and a sky that shades from one end of the level to the
//! other.
//!
//! [`Platformer`] is the environment, [`PlatformerConfig`] its settings, [`PlatformerLevel`] one
//! generated level, [`PlatformerState`] the agent's physical state that
//! [`PlatformerLevel::simulate`] advances without rendering, and [`PlatformerExpert`] a planner
//! over those dynamics that records demonstrations. Train, validation and test levels come
//! from disjoint seeds, as the grid mazes' do ([`LevelSplit`]).

mod action;
mod config;
mod env;
mod expert;
mod generation;
mod geometry;
mod hazard;
mod level;
mod physics;
mod render;

pub use crate::maze::MazeSplit as LevelSplit;
pub use action::Action;
pub use config::{Difficulty, MIN_IMAGE_SIDE, PlatformerConfig};
pub use env::{COIN_REWARD, Platformer};
pub use expert::{
    PlatformerDemonstration, PlatformerExpert, PlatformerExpertOptions, record_demonstration,
};
pub use geometry::Rect;
pub use hazard::{ENEMY_SIZE, ENEMY_SPEED, Enemy, SAW_RADIUS, Saw};
pub use level::{LEVEL_HEIGHT, PlatformerLevel, Tile};
pub use physics::{
    AGENT_HEIGHT, AGENT_WIDTH, GRAVITY, JUMP_SPEED, MAX_FALL_SPEED, MAX_RUN_SPEED, Outcome,
    PlatformerState,
};
pub use render::{
    AGENT_COLOUR, BACKGROUND_COLOUR, BACKGROUND_END_COLOUR, COIN_COLOUR, CRATE_COLOUR,
    ENEMY_COLOUR, GROUND_COLOUR, SAW_COLOUR, VIEW_TILES, WALL_COLOUR, sky_colour,
};
