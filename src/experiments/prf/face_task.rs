//! The chapter-4 task: a robot face learns an expression with DQN, rewarded by the standard
//! reward (its internal variables against the goal's), the motion PRF (its motion template
//! against a human video's) or the face PRF (its face against the human's last frame).

use crate::dqn::{
    DqnConfig, DqnMonitor, DqnTrainer, EnvReward, EvalPoint, NetworkConfig, RewardSource,
    StandardisedReward, TargetUpdate,
};
use crate::prf::{
    Cropping, DurationUnits, EpisodeLog, EpisodeRecord, MotionTemplate, MotionTemplateConfig,
    MotionTemplateObservation, PerceptualReward, PerceptualRewardEnv, Template, grey_image,
};
use crate::rl::policy::{Greedy, Policy};
use crate::rl::schedule::LinearSchedule;
use crate::{Error, Result};
use burn::prelude::*;
use image::GrayImage;
use perceptual_goals_envs::face::{
    Expression, FaceConfig, FaceState, HumanStyle, RobotFace, human_expression_video,
};
use perceptual_goals_envs::{Downscaled, Env};
use perceptual_goals_models::QNetwork;
use serde::{Deserialize, Serialize};

/// Where the learner's reward comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardKind {
    /// The inverse distance of the internal variables to the goal's (the dissertation's baseline).
    Standard,
    /// The motion PRF: `T_A = Psi(S)`, `T_G = Psi(G)` of the human video; DQN sees `T_A`.
    Motion,
    /// The face PRF: `T_A` = the mirror state, `T_G` = the video's last frame.
    Face,
}

impl RewardKind {
    pub const ALL: [RewardKind; 3] = [Self::Standard, Self::Motion, Self::Face];

    pub fn name(self) -> &'static str {
        match self {
            Self::Standard => "standard",
            Self::Motion => "motion",
            Self::Face => "face",
        }
    }
}

/// Everything a face run needs besides the expression, the seed and the device; the defaults
/// are appendix A.1's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaceTaskConfig {
    pub face: FaceConfig,
    /// Frames of the human video `G`, neutral to full expression.
    pub goal_frames: usize,
    /// Seed of the human's look (skin, hair, framing, jewellery).
    pub goal_person: u64,
    /// HOG cell side as a fraction of the template height. Appendix A.1 uses 0.05 h of a
    /// cropped face; on these whole 64-pixel frames 0.15 h (10-pixel cells) is the finest that
    /// tolerates the human's off-centre framing (`examples/diagnostics/prf_reward_probe.rs`
    /// shows the reward of each action unit for any setting).
    pub cell_fraction: f64,
    /// The motion PRF's cropping of both templates to their motion ("the cropped templates"
    /// of eq. 25), so a face framed elsewhere or larger still matches; off by default, because
    /// the crop also drops where on the face the motion is (raised brows then look like pulled
    /// lip corners).
    pub motion_crop: Option<Cropping>,
    /// The face PRF's cropping of both pictures to what differs from their background.
    pub face_crop: Option<Cropping>,
    /// Neutral faces prepended to the agent's sequence `S` (10).
    pub lead_in: usize,
    /// The side DQN sees its observation at (`None`: the face's own size). Rewards are always
    /// computed on the full picture; the DQN paper likewise shrank Atari's screens before its
    /// Nature CNN.
    #[serde(default)]
    pub dqn_input_side: Option<usize>,
    /// Random steps that measure the training reward's mean and spread, so DQN learns from
    /// the standardised reward ([`StandardisedReward`]); 0 learns from the raw reward. Raw,
    /// the motion PRF's one-smile and two-smile faces (rewards 0.773 and 0.817 a step, measured
    /// with the earlier templates; the current ones pay 0.759 and 0.830) were too close for the
    /// Q-network: it stopped after one lip corner puller.
    #[serde(default)]
    pub reward_standardisation_steps: usize,
    /// The agent's template `T_A = Psi(S)`: tau from 0.1 by 0.1, delta = |S| / 3, blur 2 px,
    /// motion above 10 grey levels (the robot moves in large steps).
    pub agent_template: MotionTemplateConfig,
    /// The goal's template `T_G = Psi(G)`: tau from 0.1 by 0.3, delta = |G| / 4, blur 2 px,
    /// motion above 1 grey level (the human video changes little from frame to frame). With
    /// 1 px of blur and 2 grey levels, the PRF paid more for a lip pressor between the two
    /// lip corner pullers (8.335 an episode) than for the smile itself (8.126), and the full
    /// run's DQN found it; here the smile beats that sequence (8.301 against 7.939), though a
    /// beam search (`--search` in `examples/diagnostics/prf_reward_probe.rs`) finds longer
    /// faces far from the goal that this PRF pays more (8.518).
    pub goal_template: MotionTemplateConfig,
    pub dqn: DqnConfig,
}

impl FaceTaskConfig {
    /// Appendix A.1 for `episodes` training episodes of 10 steps: DQN with the Nature CNN,
    /// gamma 0.99, epsilon from 1 decayed over the first half, a greedy evaluation every 100
    /// episodes. Adam's step is 5e-4, not the appendix's 1e-4: at 1e-4 the motion PRF's greedy
    /// face was still wrong after 1000 episodes, at 5e-4 it was right after 300. DQN sees its
    /// observation shrunk to 42x42 (a quarter of the convolutions' cost; rewards still come
    /// from the 64x64 pictures) and learns from the standardised reward.
    pub fn appendix(episodes: usize) -> Self {
        let face = FaceConfig::default();
        let goal_frames = 12;
        let lead_in = 10;
        let steps = face.episode_steps;
        let template = |threshold: f32, tau_step: f32, duration: f32| MotionTemplateConfig {
            threshold,
            tau_start: 0.1,
            tau_step,
            duration,
            duration_units: DurationUnits::Frames,
            blur_sigma: 2.0,
        };
        Self {
            agent_template: template(10.0, 0.1, (lead_in + steps) as f32 / 3.0),
            goal_template: template(1.0, 0.3, goal_frames as f32 / 4.0),
            face,
            goal_frames,
            goal_person: 0,
            cell_fraction: 0.15,
            motion_crop: None,
            face_crop: None,
            lead_in,
            dqn_input_side: Some(42),
            reward_standardisation_steps: 1000,
            dqn: DqnConfig {
                total_env_steps: episodes * steps,
                network: NetworkConfig::NatureCnn,
                learning_rate: 5e-4,
                max_grad_norm: Some(10.0),
                batch_size: 32,
                buffer_capacity: 50_000,
                learning_starts: 500,
                gamma: 0.99,
                n_step: 1,
                train_freq: 1,
                gradient_steps: 1,
                target_update: TargetUpdate::Hard { every: 500 },
                double_dqn: false,
                huber_delta: 1.0,
                exploration: LinearSchedule {
                    start: 1.0,
                    end: 0.05,
                    fraction: 0.5,
                },
                eval_every: 100 * steps,
                eval_episodes: 1,
                eval_exploration: 0.0,
                stop_at_return: None,
            },
        }
    }

    pub fn validate(&self) -> Result<()> {
        self.face.validate()?;
        self.agent_template.validate()?;
        self.goal_template.validate()?;
        self.dqn.validate().map_err(Error::Config)?;
        if self.goal_frames < 2 {
            return Err(Error::Config(format!(
                "the human video needs at least 2 frames, got {}",
                self.goal_frames
            )));
        }
        if !(self.cell_fraction > 0.0 && self.cell_fraction <= 1.0) {
            return Err(Error::Config(format!(
                "cell_fraction must be in (0, 1], got {}",
                self.cell_fraction
            )));
        }
        Ok(())
    }
}

/// The goal of one expression in each representation (Fig. 8).
pub struct FaceGoals {
    pub expression: Expression,
    /// The human video `G`, grey.
    pub video: Vec<GrayImage>,
    /// `T_G` of the motion PRF.
    pub motion: MotionTemplate,
    /// `T_G` of the face PRF: the video's last frame.
    pub face: GrayImage,
    /// The standard reward's goal.
    pub standard: FaceState,
}

impl FaceGoals {
    /// The goals drawn from the rendered human video of `expression`.
    pub fn rendered(expression: Expression, config: &FaceTaskConfig) -> Result<Self> {
        config.validate()?;
        let person = HumanStyle::from_seed(config.goal_person);
        let video =
            human_expression_video(&person, expression, config.goal_frames, config.face.size)?;
        Self::from_video(
            expression,
            video.iter().map(image::imageops::grayscale).collect(),
            config,
        )
    }

    /// The goals drawn from any video of the expression (e.g. a real person's frames), resized
    /// to the face's picture size.
    pub fn from_video(
        expression: Expression,
        video: Vec<GrayImage>,
        config: &FaceTaskConfig,
    ) -> Result<Self> {
        config.validate()?;
        let side = config.face.size as u32;
        let video: Vec<GrayImage> = video
            .iter()
            .map(|frame| {
                if frame.dimensions() == (side, side) {
                    frame.clone()
                } else {
                    image::imageops::resize(
                        frame,
                        side,
                        side,
                        image::imageops::FilterType::Triangle,
                    )
                }
            })
            .collect();
        let motion = MotionTemplate::of_sequence(config.goal_template.clone(), &video)?;
        let face = video
            .last()
            .expect("the template checked there are frames")
            .clone();
        Ok(Self {
            expression,
            video,
            motion,
            face,
            standard: expression.goal_state(),
        })
    }

    /// `T_G` of `kind` as a template (`None` for the standard reward).
    fn template(&self, kind: RewardKind) -> Option<Template> {
        match kind {
            RewardKind::Standard => None,
            RewardKind::Motion => Some(motion_values(&self.motion)),
            RewardKind::Face => Some(Template::from_gray(&self.face)),
        }
    }
}

/// A motion template's raw `mu` values (not its 0-255 picture) as a template to compare.
fn motion_values(template: &MotionTemplate) -> Template {
    Template {
        height: template.height() as usize,
        width: template.width() as usize,
        values: template.values().to_vec(),
    }
}

/// The env a `kind` learner acts in: its observation (mirror state, or motion template for the
/// motion PRF) and, when `training`, its reward; evaluation envs keep the standard reward, so
/// every learner's greedy curve is scored alike.
pub fn face_env(
    kind: RewardKind,
    goals: &FaceGoals,
    config: &FaceTaskConfig,
    training: bool,
    device: &Device,
) -> Result<Box<dyn Env>> {
    let robot = RobotFace::new(config.face.clone(), goals.expression)?;
    let observed: Box<dyn Env> = match kind {
        RewardKind::Motion => Box::new(MotionTemplateObservation::new(
            robot,
            config.agent_template.clone(),
            config.lead_in,
        )?),
        RewardKind::Standard | RewardKind::Face => Box::new(robot),
    };
    let crop = match kind {
        RewardKind::Motion => config.motion_crop,
        RewardKind::Standard | RewardKind::Face => config.face_crop,
    };
    // Evaluation keeps the standard reward, so its envs need no goal template.
    let goal = if training { goals.template(kind) } else { None };
    let rewarded: Box<dyn Env> = match goal {
        Some(goal) => {
            let reward = PerceptualReward::new(&goal, config.cell_fraction, crop, device)?;
            Box::new(PerceptualRewardEnv::new(observed, reward)?)
        }
        None => observed,
    };
    match config.dqn_input_side {
        Some(side) => Ok(Box::new(Downscaled::new(rewarded, side)?)),
        None => Ok(rewarded),
    }
}

/// What one training run produced, its network aside: enough to draw every figure again, so a
/// reproduction keeps it as a finished unit.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FaceRun {
    pub kind: RewardKind,
    pub expression: Expression,
    pub seed: u64,
    /// Every training episode, with the rewards the learner was given.
    pub episodes: Vec<EpisodeRecord>,
    /// Greedy evaluations, scored by the standard reward.
    pub evaluations: Vec<EvalPoint>,
    /// The learned greedy policy's actions from the neutral face.
    pub greedy_actions: Vec<usize>,
    /// The face those actions end on, and its distance to the standard goal.
    pub final_state: FaceState,
    pub goal_state_distance: f64,
    pub env_steps: usize,
}

/// A training run and its online network at the end of training (the greedy policy whose
/// actions the run records).
#[derive(Debug, Clone)]
pub struct TrainedFace {
    pub run: FaceRun,
    pub network: QNetwork,
}

/// Trains DQN on `kind`'s reward for `goals` and plays the final greedy policy once.
pub fn train_face(
    kind: RewardKind,
    goals: &FaceGoals,
    config: &FaceTaskConfig,
    seed: u64,
    device: &Device,
    monitor: &mut dyn DqnMonitor,
) -> Result<TrainedFace> {
    let mut env = EpisodeLog::new(face_env(kind, goals, config, true, device)?);
    let spec = env.spec();
    // Built once here so that errors surface before training; the trainer's callback cannot fail.
    face_env(kind, goals, config, false, device)?;
    let make_eval_env = || {
        face_env(kind, goals, config, false, device).expect("the evaluation env was built above")
    };
    let mut rewards: Box<dyn RewardSource> = match config.reward_standardisation_steps {
        0 => Box::new(EnvReward),
        steps => {
            let mut calibration = face_env(kind, goals, config, true, device)?;
            Box::new(StandardisedReward::of_random_walk(
                calibration.as_mut(),
                steps,
                seed,
            )?)
        }
    };
    let mut trainer = DqnTrainer::new(config.dqn.clone(), spec.clone(), seed, device)?;
    let outcome = trainer.run(
        &mut env,
        &make_eval_env,
        rewards.as_mut(),
        config.dqn.bootstrap_target(),
        monitor,
    )?;

    let mut policy = Greedy::new(&outcome.last, spec.observation, device);
    let mut play = make_eval_env();
    let mut observation = play.reset(seed);
    let mut greedy_actions = Vec::new();
    loop {
        let action = policy.act(&[&observation])[0];
        let step = play.step(action);
        greedy_actions.push(action);
        let done = step.done();
        observation = step.observation;
        if done {
            break;
        }
    }
    let final_state = replay(goals.expression, config, &greedy_actions)?.1;
    let run = FaceRun {
        kind,
        expression: goals.expression,
        seed,
        episodes: env.episodes().to_vec(),
        evaluations: outcome.evaluations,
        goal_state_distance: final_state.distance(&goals.standard),
        greedy_actions,
        final_state,
        env_steps: outcome.env_steps,
    };
    Ok(TrainedFace {
        run,
        network: outcome.last,
    })
}

/// The mirror states (neutral first) and the last internal state of `actions` played from the
/// neutral face; the face is deterministic, so this rebuilds any logged episode.
pub fn replay(
    expression: Expression,
    config: &FaceTaskConfig,
    actions: &[usize],
) -> Result<(Vec<GrayImage>, FaceState)> {
    let mut robot = RobotFace::new(config.face.clone(), expression)?;
    let mut frames = vec![grey_image(&robot.reset(0))];
    for &action in actions {
        frames.push(grey_image(&robot.step(action).observation));
    }
    Ok((frames, *robot.state()))
}

/// `D(Psi(S), T_G)` of each episode's motion template against the human video's (Fig. 12),
/// whatever reward the episode was trained on; batched through HOG.
pub fn template_distances(
    episodes: &[EpisodeRecord],
    goals: &FaceGoals,
    config: &FaceTaskConfig,
    device: &Device,
) -> Result<Vec<f64>> {
    let reward = PerceptualReward::new(
        &motion_values(&goals.motion),
        config.cell_fraction,
        config.motion_crop,
        device,
    )?;
    let mut distances = Vec::with_capacity(episodes.len());
    for chunk in episodes.chunks(256) {
        let templates = chunk
            .iter()
            .map(|episode| {
                let (frames, _) = replay(goals.expression, config, &episode.actions)?;
                let first = frames[0].clone();
                let lead_in = std::iter::repeat_n(first, config.lead_in.saturating_sub(1));
                let sequence: Vec<GrayImage> = lead_in.chain(frames).collect();
                let template =
                    MotionTemplate::of_sequence(config.agent_template.clone(), &sequence)?;
                Ok(motion_values(&template))
            })
            .collect::<Result<Vec<_>>>()?;
        distances.extend(reward.distances(&templates)?);
    }
    Ok(distances)
}
