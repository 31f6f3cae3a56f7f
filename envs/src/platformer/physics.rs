//! The game's dynamics on the tile grid: continuous position and velocity, one fixed tick per
//! step, and collisions resolved one axis at a time.
//!
//! Distances are in tiles and times in ticks. A jump from rest rises about 3.1 tiles and stays
//! up about 26 ticks, which at top speed carries the agent about 6.5 tiles: the generator's
//! rises of 2 tiles and gaps of up to 5 are jumpable with room to spare. Speeds stay below a
//! tile per tick, so the agent never passes through a tile between two ticks.

use super::{Action, PlatformerLevel, Rect};

/// Width and height of the agent's box in tiles.
pub const AGENT_WIDTH: f64 = 0.8;
pub const AGENT_HEIGHT: f64 = 0.8;
/// Downward acceleration, in tiles per tick per tick.
pub const GRAVITY: f64 = 0.04;
/// Extra downward acceleration while `down` is held in the air.
const FAST_FALL_GRAVITY: f64 = 0.04;
/// Upward speed a jump starts with.
pub const JUMP_SPEED: f64 = 0.52;
pub const MAX_FALL_SPEED: f64 = 0.6;
pub const MAX_RUN_SPEED: f64 = 0.25;
/// Change of horizontal speed per tick while running, on the ground and in the air alike.
const RUN_ACCELERATION: f64 = 0.05;
/// Share of horizontal speed kept per tick without a run, on the ground and in the air.
const GROUND_FRICTION: f64 = 0.7;
const AIR_FRICTION: f64 = 0.95;
/// Slack in tile-edge tests, so an agent snapped onto an edge counts as touching it, not inside.
const EDGE_SLACK: f64 = 1e-9;
// A move checks only the tiles its box's leading edge enters, which is every tile it crosses
// while no speed reaches a tile per tick.
const _: () = assert!(MAX_RUN_SPEED < 1.0 && MAX_FALL_SPEED < 1.0 && JUMP_SPEED < 1.0);

/// The agent's physical state: everything a tick depends on besides the level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformerState {
    /// The bottom-left corner of the agent's box, in tiles.
    pub x: f64,
    pub y: f64,
    /// Velocity in tiles per tick, x to the right, y up.
    pub vx: f64,
    pub vy: f64,
    /// Standing on something solid after the last tick, so a jump can start.
    pub grounded: bool,
    /// Ticks since the level started; enemies' places follow from it.
    pub tick: usize,
}

impl PlatformerState {
    /// At rest with its bottom-left corner at `(x, y)`, at tick 0.
    pub fn at_rest(x: f64, y: f64) -> Self {
        Self {
            x,
            y,
            vx: 0.0,
            vy: 0.0,
            grounded: false,
            tick: 0,
        }
    }

    /// The agent's box.
    pub fn body(&self) -> Rect {
        Rect::from_corner(self.x, self.y, AGENT_WIDTH, AGENT_HEIGHT)
    }
}

/// How a tick left the episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    Running,
    CollectedCoin,
    /// Fell below the bottom of the level, into a pit.
    Fell,
    /// Touched a saw or an enemy.
    HitHazard,
}

impl Outcome {
    /// The episode ends on this outcome.
    pub fn is_terminal(self) -> bool {
        self != Outcome::Running
    }

    pub fn is_death(self) -> bool {
        matches!(self, Outcome::Fell | Outcome::HitHazard)
    }
}

impl PlatformerLevel {
    /// One tick of the game from `state` under `action`, without rendering: what the
    /// environment steps with and what a planner searches over. Deaths are checked before the
    /// coin, so a tick that does both kills.
    pub fn simulate(&self, state: PlatformerState, action: Action) -> (PlatformerState, Outcome) {
        let mut next = state;
        let run = action.run_direction();
        if run != 0.0 {
            next.vx = (next.vx + run * RUN_ACCELERATION).clamp(-MAX_RUN_SPEED, MAX_RUN_SPEED);
        } else {
            next.vx *= if state.grounded {
                GROUND_FRICTION
            } else {
                AIR_FRICTION
            };
        }
        if action.jumps() && state.grounded {
            next.vy = JUMP_SPEED;
        }
        let fast_fall = action == Action::Down && !state.grounded;
        next.vy -= GRAVITY + if fast_fall { FAST_FALL_GRAVITY } else { 0.0 };
        next.vy = next.vy.max(-MAX_FALL_SPEED);
        self.move_horizontally(&mut next);
        self.move_vertically(&mut next);
        next.tick += 1;
        (next, self.outcome(&next))
    }

    /// The outcome of being in `state`.
    pub fn outcome(&self, state: &PlatformerState) -> Outcome {
        if state.y < 0.0 {
            return Outcome::Fell;
        }
        let body = state.body();
        let hit_saw = self.saws.iter().any(|saw| saw.deadly_box().overlaps(&body));
        let hit_enemy = || {
            self.enemies
                .iter()
                .any(|enemy| enemy.deadly_box_at(state.tick).overlaps(&body))
        };
        if hit_saw || hit_enemy() {
            Outcome::HitHazard
        } else if self.coin_box().overlaps(&body) {
            Outcome::CollectedCoin
        } else {
            Outcome::Running
        }
    }

    /// Whether the agent's box in `state` overlaps a solid tile (which the dynamics never let
    /// happen from a state that does not).
    pub fn overlaps_solid(&self, state: &PlatformerState) -> bool {
        let (left, right) = tile_span(state.x, AGENT_WIDTH);
        let (bottom, top) = tile_span(state.y, AGENT_HEIGHT);
        (left..=right).any(|column| self.any_solid(column, bottom, top))
    }

    /// Moves by `vx`, stopping flush against the first solid column entered.
    fn move_horizontally(&self, state: &mut PlatformerState) {
        let x = state.x + state.vx;
        let (bottom, top) = tile_span(state.y, AGENT_HEIGHT);
        let (left, right) = tile_span(x, AGENT_WIDTH);
        if state.vx > 0.0 && self.any_solid(right, bottom, top) {
            state.x = right as f64 - AGENT_WIDTH;
            state.vx = 0.0;
        } else if state.vx < 0.0 && self.any_solid(left, bottom, top) {
            state.x = (left + 1) as f64;
            state.vx = 0.0;
        } else {
            state.x = x;
        }
    }

    /// Moves by `vy`, landing on or bumping against the first solid row entered.
    fn move_vertically(&self, state: &mut PlatformerState) {
        let y = state.y + state.vy;
        let (left, right) = tile_span(state.x, AGENT_WIDTH);
        let (bottom, top) = tile_span(y, AGENT_HEIGHT);
        let row_solid = |row| (left..=right).any(|column| self.tile(column, row).is_solid());
        state.grounded = false;
        if state.vy < 0.0 && row_solid(bottom) {
            state.y = (bottom + 1) as f64;
            state.vy = 0.0;
            state.grounded = true;
        } else if state.vy > 0.0 && row_solid(top) {
            state.y = top as f64 - AGENT_HEIGHT;
            state.vy = 0.0;
        } else {
            state.y = y;
        }
    }

    fn any_solid(&self, column: i64, bottom: i64, top: i64) -> bool {
        (bottom..=top).any(|row| self.tile(column, row).is_solid())
    }
}

/// The first and last tile a span of `size` from `start` overlaps (touching is not overlapping).
fn tile_span(start: f64, size: f64) -> (i64, i64) {
    (
        (start + EDGE_SLACK).floor() as i64,
        (start + size - EDGE_SLACK).ceil() as i64 - 1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_count_touching_edges_out() {
        assert_eq!(tile_span(3.0, 0.8), (3, 3));
        assert_eq!(tile_span(4.2, 0.8), (4, 4));
        assert_eq!(tile_span(4.5, 0.8), (4, 5));
        assert_eq!(tile_span(-0.5, 0.8), (-1, 0));
    }

    #[test]
    fn a_jump_clears_two_tiles_and_half_a_tile() {
        let (mut speed, mut height) = (JUMP_SPEED, 0.0);
        while speed > 0.0 {
            speed -= GRAVITY;
            height += speed.max(0.0);
        }
        assert!(height > 2.0 + 0.5, "peak {height}");
    }
}
