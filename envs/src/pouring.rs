//! Synthetic videos of a glass filling from a tilting jug: the demonstrations of the
//! dissertation's "Perceptual Values from Observation" pouring experiment (chapter 6, Fig. 21),
//! where a value learnt from frames alone should rise as the glass fills.
//!
//! A seed draws everything that should not matter to that value (glass, liquid, jug, colours,
//! pouring speed, camera offset, pixel noise), so a value network has to read the fill level
//! rather than memorise one video. [`render_pouring_video`] returns the frames with the true
//! fill level of each.

mod config;
mod glass;
mod jug;
mod palette;
mod pour;
mod scene;
mod video;

pub use config::PouringConfig;
pub use video::{PouringVideo, render_pouring_video};
