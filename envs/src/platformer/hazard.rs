//! What kills on contact in hard levels: saws that sit still on platforms and enemies that walk
//! to and fro along one. An enemy's place is a function of the tick alone, so the game's state
//! stays the agent's and a planner can look ahead without copying enemies.

use super::Rect;

/// Radius of a saw in tiles.
pub const SAW_RADIUS: f64 = 0.4;
/// Side of an enemy's square in tiles.
pub const ENEMY_SIZE: f64 = 0.8;
/// Tiles an enemy walks per tick: a sixth of the agent's top speed, slow enough to jump over.
pub const ENEMY_SPEED: f64 = super::MAX_RUN_SPEED / 6.0;
/// How far inside its drawn shape a hazard's deadly box lies, so grazing a corner is survived.
const HAZARD_MARGIN: f64 = 0.1;

/// A saw resting on a platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saw {
    /// The centre in tiles.
    pub x: f64,
    pub y: f64,
}

impl Saw {
    /// The box that kills the agent.
    pub fn deadly_box(&self) -> Rect {
        Rect::around(self.x, self.y, SAW_RADIUS).shrunk(HAZARD_MARGIN)
    }
}

/// An enemy patrolling a platform: it walks right from its start to the end of its beat, turns,
/// walks back to the beat's start, and so on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enemy {
    /// The leftmost and rightmost x of the enemy's left edge.
    pub beat_start: f64,
    pub beat_end: f64,
    /// The platform top it walks on.
    pub y: f64,
    /// Tiles into its round trip at tick 0 (0 at the beat's start walking right).
    pub phase: f64,
}

impl Enemy {
    /// The x of the enemy's left edge at `tick`.
    pub fn x_at(&self, tick: usize) -> f64 {
        let length = self.beat_end - self.beat_start;
        if length <= 0.0 {
            return self.beat_start;
        }
        let along = (self.phase + tick as f64 * ENEMY_SPEED).rem_euclid(2.0 * length);
        self.beat_start
            + if along <= length {
                along
            } else {
                2.0 * length - along
            }
    }

    /// The enemy's drawn square at `tick`.
    pub fn body_at(&self, tick: usize) -> Rect {
        Rect::from_corner(self.x_at(tick), self.y, ENEMY_SIZE, ENEMY_SIZE)
    }

    /// The box that kills the agent at `tick`.
    pub fn deadly_box_at(&self, tick: usize) -> Rect {
        self.body_at(tick).shrunk(HAZARD_MARGIN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_enemy_walks_its_beat_to_and_fro() {
        let enemy = Enemy {
            beat_start: 2.0,
            beat_end: 4.0,
            y: 3.0,
            phase: 0.0,
        };
        let ticks_per_length = (2.0 / ENEMY_SPEED).round() as usize;
        assert_eq!(enemy.x_at(0), 2.0);
        assert!((enemy.x_at(ticks_per_length) - 4.0).abs() < 1e-9);
        assert!((enemy.x_at(2 * ticks_per_length) - 2.0).abs() < 1e-9);
        assert!(enemy.x_at(ticks_per_length / 2) > 2.0);
        assert!((0..1000).all(|t| (2.0..=4.0).contains(&enemy.x_at(t))));
    }
}
