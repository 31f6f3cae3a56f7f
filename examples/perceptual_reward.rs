//! A perceptual reward (PRF, chapter 4) scoring pictures against a goal picture, with no files:
//! the goal is the robot face's smile as `envs::face` renders it, and the pictures scored are
//! the same face on its way there, other expressions, and a person from the second renderer.
//!
//! `F = e^{-D}`, where `D` is the distance between the HOG features of a picture and of the goal
//! (per HOG block, so `F` lies in [e^-2, 1]). It shows that `F` rises as the face approaches the
//! goal, and that a picture of a person smiling is not "close" to the robot smiling: raw
//! pictures differ by domain, which is why the face experiment compares motion templates.
//! Runs in a second or two:
//!
//! ```text
//! cargo run --release --example perceptual_reward
//! ```

use burn::prelude::Device;
use image::GrayImage;
use perceptual_goals::envs::face::{
    ActionUnit, Expression, FaceState, HumanStyle, render_human_face, render_robot_face,
};
use perceptual_goals::prf::{PerceptualReward, Template};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const SIDE: usize = 64;

fn robot(state: &FaceState) -> Template {
    Template::from_gray(&render_robot_face(state, SIDE))
}

fn person(seed: u64, expression: Expression, intensity: f32) -> Template {
    let picture = render_human_face(&HumanStyle::from_seed(seed), expression, intensity, SIDE);
    let grey: GrayImage = image::imageops::grayscale(&picture);
    Template::from_gray(&grey)
}

fn main() -> perceptual_goals::Result<()> {
    let device = Device::flex();
    let goal_state = Expression::Happiness.goal_state();
    // HOG cells of 0.15 of the picture's height, whole frames (no cropping), as the face task.
    let reward = PerceptualReward::new(&robot(&goal_state), 0.15, None, &device)?;

    println!("the robot's face, one lip corner pull at a time:");
    let mut state = FaceState::NEUTRAL;
    for pulls in 0..=ActionUnit::LipCornerPuller.applications_to_bound() {
        println!(
            "  {pulls} pull(s): F = {:.3}  ({:.3} from the goal's variables)",
            reward.reward(&robot(&state))?,
            state.distance(&goal_state)
        );
        state.apply(ActionUnit::LipCornerPuller);
    }

    println!("other pictures:");
    let surprise = Expression::Surprise.goal_state();
    let mut frown = FaceState::NEUTRAL;
    frown.apply(ActionUnit::LipCornerDepressor);
    frown.apply(ActionUnit::BrowLowerer);
    let others = [
        ("robot, surprise", robot(&surprise)),
        ("robot, frown", robot(&frown)),
        ("person 0, neutral", person(0, Expression::Happiness, 0.0)),
        ("person 0, smiling", person(0, Expression::Happiness, 1.0)),
        ("person 1, smiling", person(1, Expression::Happiness, 1.0)),
    ];
    // One batched HOG pass for all of them.
    let templates: Vec<Template> = others.iter().map(|(_, t)| t.clone()).collect();
    for ((name, _), distance) in others.iter().zip(reward.distances(&templates)?) {
        println!("  {name:<18} F = {:.3}", (-distance).exp());
    }
    Ok(())
}
