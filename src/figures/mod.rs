//! The pictures experiments write: line plots with bands, grid heat maps and image grids.

pub mod heat_map;
pub mod image_grid;
pub mod plot;
