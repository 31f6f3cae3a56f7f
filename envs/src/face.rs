//! A simulated robot face learning facial expressions, and the people it learns them from: the
//! environments of the dissertation's perceptual reward experiments (chapter 4), after the
//! Kobian robot's face.
//!
//! [`RobotFace`] is the environment: 24 internal variables ([`FaceState`]) moved by 14 action
//! units ([`ActionUnit`]) and a no-op, seen as a grayscale picture of the face
//! ([`render_robot_face`]), rewarded by the distance to an [`Expression`]'s goal state.
//! [`render_human_face`] and [`human_expression_video`] draw a person of a seeded
//! [`HumanStyle`] making the same expression: the cross-domain goal that perceptual rewards
//! compare with the robot's face.

mod action_unit;
mod canvas;
mod config;
mod env;
mod expression;
mod geometry;
mod human;
mod human_style;
mod robot;
mod state;

pub use action_unit::{ActionUnit, FaceAction};
pub use config::{FaceConfig, MIN_FACE_SIDE};
pub use env::RobotFace;
pub use expression::Expression;
pub use human::{human_expression_video, render_human_face};
pub use human_style::{HairStyle, HumanStyle, MAX_FRAMING_SHIFT};
pub use robot::render_robot_face;
pub use state::{FACE_BOUND, FACE_VARIABLES, FaceState, FaceVariable};
