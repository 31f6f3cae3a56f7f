//! Learned values over a whole maze (Fig. 20), and how well they order cells by distance to the
//! goal (`value_spearman`).

use super::network_values::values_of;
use crate::Result;
use crate::stats::rank_correlation::{mean_rho, spearman};
use burn::prelude::*;
use perceptual_goals_envs::Observation;
use perceptual_goals_envs::maze::{Cell, Maze};
use perceptual_goals_models::ValueNetwork;

/// The value at every cell of a maze level, row-major; `None` on obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueMap {
    pub size: usize,
    pub values: Vec<Option<f32>>,
    /// Where the goal is.
    pub goal: Cell,
    /// Spearman's rho between the values and minus the shortest-path distance to the goal over
    /// every free cell; `None` if undefined (e.g. a constant value).
    pub spearman: Option<f64>,
}

/// Places the agent on every free cell of `maze`'s current level, values each picture with
/// `value`, and puts the agent back.
pub fn value_map(maze: &mut Maze, value: &ValueNetwork, device: &Device) -> Result<ValueMap> {
    let value = value.valid();
    value_map_with(maze, |pictures| values_of(&value, pictures, device))
}

/// [`value_map`] with the pictures valued by `value_of` (one value per picture, in order), for
/// values that are not one network's forward pass, such as an average over transformed
/// pictures.
pub fn value_map_with(
    maze: &mut Maze,
    value_of: impl FnOnce(&[Observation]) -> Result<Vec<f32>>,
) -> Result<ValueMap> {
    let start = maze.agent();
    let cells: Vec<_> = maze.layout().free_cells().collect();
    let mut observations = Vec::with_capacity(cells.len());
    for &cell in &cells {
        maze.set_agent(cell)?;
        observations.push(maze.observation());
    }
    maze.set_agent(start)?;
    let free_values = value_of(&observations)?;
    let size = maze.config().size;
    let layout = maze.layout();
    let mut values = vec![None; size * size];
    for (cell, v) in cells.iter().zip(&free_values) {
        values[layout.index(*cell)] = Some(*v);
    }
    let distances = maze.shortest_path_lengths_to_goal();
    let minus_distance: Vec<f64> = cells
        .iter()
        .map(|&c| -(distances[layout.index(c)].expect("every free cell reaches the goal") as f64))
        .collect();
    let as_f64: Vec<f64> = free_values.iter().map(|&v| f64::from(v)).collect();
    Ok(ValueMap {
        size,
        goal: maze.goal(),
        values,
        spearman: spearman(&as_f64, &minus_distance),
    })
}

/// The mean Spearman correlation of `maps`, an undefined one counted as 0.
pub fn mean_spearman(maps: &[ValueMap]) -> f64 {
    mean_rho(maps.iter().map(|m| m.spearman))
}
