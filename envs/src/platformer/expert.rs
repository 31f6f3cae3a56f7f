//! The planning expert, optionally imperfect, and demonstrations recorded with it.
//!
//! The expert searches the game's own dynamics ([`PlatformerLevel::simulate`]): a weighted A*
//! over macro-steps (one action held for a few ticks) from the agent's state towards the coin,
//! with states merged when they fall in the same cell of a grid over position, velocity and
//! (where enemies move) time. The search simulates exact states, so a plan it finds is exactly
//! what the environment does. When the coin is beyond the search's budget the expert walks the
//! first part of the plan to the standing state nearest the coin and plans again from there;
//! after a random action it plans again from wherever that led.

use super::{Action, MAX_RUN_SPEED, Outcome, Platformer, PlatformerLevel, PlatformerState};
use crate::{Env, EnvError, Frame};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet, VecDeque};

/// Mixed into a demonstration's seed so the expert's random draws are not the level's.
const EXPERT_STREAM: u64 = 0x5EED_C017_2A11_0001;
/// Ticks one action is held for in the search: a tile of running at top speed, fine enough to
/// time every jump the levels need.
const MACRO_TICKS: usize = 4;
/// The actions searched; `down` only speeds a fall, which no level needs.
const SEARCHED_ACTIONS: [Action; 6] = [
    Action::Right,
    Action::RightJump,
    Action::NoOp,
    Action::Jump,
    Action::Left,
    Action::LeftJump,
];
/// Search nodes expanded before the expert settles for a partial plan.
const EXPANSION_BUDGET: usize = 20_000;
/// How much more the heuristic counts than the ticks spent: above 1 the search heads for the
/// coin first and plans are at most this much longer than the shortest.
const HEURISTIC_WEIGHT: f64 = 2.0;
/// Ticks of a partial plan walked before planning again.
const PARTIAL_PLAN_TICKS: usize = 24;
/// Cells of the grid that merges search states.
const POSITION_CELL: f64 = 0.125;
const SPEED_CELL: f64 = 0.05;
const TIME_CELL: usize = 8;

/// How far the expert departs from its plans.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlatformerExpertOptions {
    /// Probability, at each step, of a uniformly random action (of all seven) instead of the
    /// plan's. Random actions can kill (a step left over a pit's edge), so the success rate
    /// falls as it rises.
    pub random_action_share: f64,
}

impl Default for PlatformerExpertOptions {
    fn default() -> Self {
        Self::OPTIMAL
    }
}

impl PlatformerExpertOptions {
    /// Always the plan's action.
    pub const OPTIMAL: Self = Self {
        random_action_share: 0.0,
    };

    /// An error unless the share is in `[0, 1]`.
    pub fn validate(&self) -> Result<(), EnvError> {
        if (0.0..=1.0).contains(&self.random_action_share) {
            Ok(())
        } else {
            Err(EnvError::InvalidConfig {
                what: "platformer expert options",
                reason: format!(
                    "random_action_share must be in [0, 1], got {}",
                    self.random_action_share
                ),
            })
        }
    }
}

/// A policy that plans over the game's dynamics, or acts at random now and then.
#[derive(Debug)]
pub struct PlatformerExpert {
    options: PlatformerExpertOptions,
    rng: StdRng,
    /// The planned actions still to take, one per tick.
    plan: VecDeque<Action>,
}

impl PlatformerExpert {
    /// An error for options out of range; `seed` fixes the expert's random choices.
    pub fn new(options: PlatformerExpertOptions, seed: u64) -> Result<Self, EnvError> {
        options.validate()?;
        Ok(Self {
            options,
            rng: StdRng::seed_from_u64(seed),
            plan: VecDeque::new(),
        })
    }

    /// Call after every reset: forgets the last episode's plan.
    pub fn start_episode(&mut self) {
        self.plan.clear();
    }

    /// The action to take in `env` now; `None` once the episode is over (coin, death or
    /// truncation).
    pub fn act(&mut self, env: &Platformer) -> Option<usize> {
        if env.outcome().is_terminal() || env.steps() >= env.config().max_steps {
            return None;
        }
        if self.rng.random_bool(self.options.random_action_share) {
            let action = Action::ALL[self.rng.random_range(0..Action::ALL.len())];
            // The plan still holds if the random action is the one it had next.
            if self.plan.front() == Some(&action) {
                self.plan.pop_front();
            } else {
                self.plan.clear();
            }
            return Some(action.index());
        }
        if self.plan.is_empty() {
            self.plan = plan(env.level(), env.state());
        }
        self.plan.pop_front().map(Action::index)
    }
}

/// One search node: an exact state and how it was reached.
struct Node {
    state: PlatformerState,
    parent: usize,
    action: Action,
    /// Ticks the action was held (fewer than [`MACRO_TICKS`] where the coin came sooner).
    ticks: usize,
}

/// The actions, one per tick, from `start` to the coin, or when the search runs out of budget
/// the first [`PARTIAL_PLAN_TICKS`] of those to the standing state nearest it. Never empty.
fn plan(level: &PlatformerLevel, start: PlatformerState) -> VecDeque<Action> {
    let coin_x = level.coin().0;
    let ticks_to_coin =
        |s: &PlatformerState| (coin_x - (s.x + super::AGENT_WIDTH)).max(0.0) / MAX_RUN_SPEED;
    let timed = !level.enemies().is_empty();
    let cell = |s: &PlatformerState| {
        (
            (s.x / POSITION_CELL).floor() as i64,
            (s.y / POSITION_CELL).floor() as i64,
            (s.vx / SPEED_CELL).round() as i64,
            (s.vy / SPEED_CELL).round() as i64,
            s.grounded,
            if timed { s.tick / TIME_CELL } else { 0 },
        )
    };
    let priority = |s: &PlatformerState| {
        let g = (s.tick - start.tick) as f64;
        // Integer priorities order exactly; a sixteenth of a tick is fine enough.
        ((g + HEURISTIC_WEIGHT * ticks_to_coin(s)) * 16.0) as u64
    };
    let mut nodes = vec![Node {
        state: start,
        parent: usize::MAX,
        action: Action::NoOp,
        ticks: 0,
    }];
    let mut seen = HashSet::from([cell(&start)]);
    let mut frontier = BinaryHeap::from([(Reverse(priority(&start)), 0)]);
    let mut nearest = (ticks_to_coin(&start), 0);
    let mut expansions = 0;
    while let Some((_, index)) = frontier.pop() {
        expansions += 1;
        if expansions > EXPANSION_BUDGET {
            break;
        }
        for action in SEARCHED_ACTIONS {
            let mut state = nodes[index].state;
            let mut outcome = Outcome::Running;
            let mut ticks = 0;
            while ticks < MACRO_TICKS && outcome == Outcome::Running {
                (state, outcome) = level.simulate(state, action);
                ticks += 1;
            }
            if outcome.is_death() || !seen.insert(cell(&state)) {
                continue;
            }
            nodes.push(Node {
                state,
                parent: index,
                action,
                ticks,
            });
            let child = nodes.len() - 1;
            if outcome == Outcome::CollectedCoin {
                return actions_to(&nodes, child);
            }
            let distance = ticks_to_coin(&state);
            if state.grounded && distance < nearest.0 {
                nearest = (distance, child);
            }
            frontier.push((Reverse(priority(&state)), child));
        }
    }
    let mut partial = actions_to(&nodes, nearest.1);
    partial.truncate(PARTIAL_PLAN_TICKS);
    if partial.is_empty() {
        // Nothing standing is nearer the coin than here: walk on and look again.
        partial.push_back(Action::Right);
    }
    partial
}

/// The actions, one per tick, from the root to node `index`.
fn actions_to(nodes: &[Node], mut index: usize) -> VecDeque<Action> {
    let mut actions = VecDeque::new();
    while index != 0 {
        let node = &nodes[index];
        for _ in 0..node.ticks {
            actions.push_front(node.action);
        }
        index = node.parent;
    }
    actions
}

/// One expert episode as recorded: what was seen and done.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatformerDemonstration {
    /// The observation images from the reset to the last step (one more than the actions).
    pub observations: Vec<Frame>,
    /// The actions taken, for learners that may see them (behavioural cloning).
    pub actions: Vec<usize>,
    /// Whether the episode ended on the coin (rather than a death or the step limit).
    pub collected_coin: bool,
}

/// Records the expert's episode on the level `env.reset(seed)` starts: the same seed and
/// options give the same demonstration, whatever was recorded before. An error for invalid
/// options.
pub fn record_demonstration(
    env: &mut Platformer,
    seed: u64,
    options: PlatformerExpertOptions,
) -> Result<PlatformerDemonstration, EnvError> {
    let mut expert = PlatformerExpert::new(options, seed ^ EXPERT_STREAM)?;
    env.reset(seed);
    expert.start_episode();
    let mut observations = vec![env.frame()];
    let mut actions = Vec::new();
    while let Some(action) = expert.act(env) {
        let step = env.step(action);
        actions.push(action);
        observations.push(env.frame());
        if step.done() {
            break;
        }
    }
    Ok(PlatformerDemonstration {
        observations,
        actions,
        collected_coin: env.outcome() == Outcome::CollectedCoin,
    })
}
