//! The dissertation's claims, each checked against a reproduction's summary: the table that
//! opens the report and the `claims` list of `summary.json`.
//!
//! A comparison holds only when its 95% interval over seeds says so
//! ([`statistics`](crate::stats::statistics): Student-t for a mean, Welch for a difference): a
//! claim whose interval straddles the line, or that rests on fewer than
//! [`MIN_SEEDS_TO_DECIDE`](crate::stats::statistics::MIN_SEEDS_TO_DECIDE) seeds, is undecided,
//! however its means compare. Two methods that both
//! sit at the environment's ceiling on every seed are tied there: neither holds nor fails.
//!
//! The claims read the experiments' typed summaries ([`Summaries`]), never paths into JSON: a
//! figure renamed where it is made is renamed here, and a summary without it says so in the table.

use super::Report;
use super::cdpr::{CdprSummary, STANDARD_REWARD};
use super::ilpo::IlpoSummary;
use super::platformer::{PlatformerSummary, SuccessFigures};
use super::prf::face_task::RewardKind;
use super::prf::{PrfSummary, UNTOUCHED_FACE};
use super::pvo::PvoSummary;
use super::summaries::{Read, Summaries};
use crate::cdpr::GoalDomain;
use crate::pvo::PvoRlMethod;
use crate::stats::statistics::{Interval, difference_interval, mean_interval};
use perceptual_goals_envs::{Difficulty, Expression};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// What a reproduction says of one claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The whole interval is on the claim's side of the line.
    Holds,
    /// The whole interval is on the other side.
    DoesNotHold,
    /// The interval straddles the line, there are too few seeds, or a figure is missing.
    Undecided,
    /// Both methods reach the environment's highest return on every seed: no comparison can
    /// tell them apart.
    TiedAtCeiling,
}

impl Verdict {
    /// `Some(true)` holds, `Some(false)` does not, `None` undecided.
    fn of(decided: Option<bool>) -> Self {
        match decided {
            Some(true) => Verdict::Holds,
            Some(false) => Verdict::DoesNotHold,
            None => Verdict::Undecided,
        }
    }

    /// The verdict as the claims table prints it.
    pub fn shown(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "**does not hold**",
            Verdict::Undecided => "undecided",
            Verdict::TiedAtCeiling => "tied at the ceiling",
        }
    }
}

/// One claim of the dissertation and what this reproduction measured for it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Claim {
    /// The experiment (`ilpo`, `pvo`, ...) whose summary holds the figures.
    pub experiment: String,
    pub claim: String,
    /// What the dissertation reports, with its figure.
    pub dissertation: String,
    /// Our figures, as the summary has them, with the interval the verdict rests on.
    pub measured: String,
    pub verdict: Verdict,
}

impl Claim {
    fn new(
        experiment: &str,
        claim: impl Into<String>,
        dissertation: &str,
        measured: String,
        verdict: Verdict,
    ) -> Self {
        Self {
            experiment: experiment.into(),
            claim: claim.into(),
            dissertation: dissertation.into(),
            measured,
            verdict,
        }
    }
}

fn shown(value: Option<f64>, decimals: usize) -> String {
    value.map_or("not reached".into(), |v| format!("{v:.decimals$}"))
}

fn shown_interval(interval: Option<Interval>, decimals: usize) -> String {
    interval.map_or("not reached".into(), |i| i.shown(decimals))
}

/// `a - b` over seeds: its interval and whether it lies above zero.
fn better(a: &[f64], b: &[f64]) -> (Option<Interval>, Verdict) {
    better_below_ceiling(a, b, None)
}

/// [`better`], where both methods at `ceiling` on every seed (e.g. CartPole's 500) are tied
/// there.
fn better_below_ceiling(a: &[f64], b: &[f64], ceiling: Option<f64>) -> (Option<Interval>, Verdict) {
    let at_ceiling = |values: &[f64]| {
        ceiling.is_some_and(|ceiling| !values.is_empty() && values.iter().all(|&v| v >= ceiling))
    };
    let difference = difference_interval(a, b);
    let verdict = if at_ceiling(a) && at_ceiling(b) {
        Verdict::TiedAtCeiling
    } else {
        Verdict::of(difference.and_then(|d| d.above(0.0)))
    };
    (difference, verdict)
}

/// The mean over seeds, for the table.
fn over_seeds(values: &[f64]) -> Option<f64> {
    mean_interval(values).map(|i| i.estimate)
}

/// Every claim of the experiments in `summaries`. An experiment whose figures could not be
/// read gets one undecided row saying why, so an old or damaged summary shows as such.
pub fn check_claims(summaries: &Summaries) -> Vec<Claim> {
    let mut claims = Vec::new();
    fn each<T>(name: &str, read: &Read<T>, claims: &mut Vec<Claim>, of: fn(&T, &mut Vec<Claim>)) {
        match read {
            Some(Ok(summary)) => of(summary, claims),
            Some(Err(why)) => claims.push(Claim::new(
                name,
                "every claim of the chapter",
                "-",
                format!(
                    "summary.json's `{name}` is not this version's summary ({why}): rerun \
                     `pgs reproduce {name}`"
                ),
                Verdict::Undecided,
            )),
            None => {}
        }
    }
    each("ilpo", &summaries.ilpo, &mut claims, ilpo_claims);
    each("pvo", &summaries.pvo, &mut claims, pvo_claims);
    each("prf", &summaries.prf, &mut claims, prf_claims);
    each("cdpr", &summaries.cdpr, &mut claims, cdpr_claims);
    each(
        "platformer",
        &summaries.platformer,
        &mut claims,
        platformer_claims,
    );
    claims
}

fn ilpo_claims(summary: &IlpoSummary, claims: &mut Vec<Claim>) {
    for (env, figures) in &summary.envs {
        for (regime, figures) in &figures.regimes {
            let seeds = &figures.seeds;
            let level = mean_interval(&seeds.ilpo_mean_100_1000);
            // The dissertation's ILPO reaches the expert, not only the noisy demonstrations
            // (whose random actions cost return); five below the expert's greedy return counts.
            let line = figures.expert - 5.0;
            claims.push(Claim::new(
                "ilpo",
                format!(
                    "{env}, {regime} demonstrations: ILPO's mean return over t = 100..1000 \
                     reaches the expert's (within 5)"
                ),
                "as good as the expert within about 100 env steps (Fig. 26)",
                format!(
                    "{} against the expert's {:.1} (demonstrations {:.1})",
                    shown_interval(level, 1),
                    figures.expert,
                    figures.demo
                ),
                Verdict::of(level.and_then(|l| l.at_least(line))),
            ));
            // Fig. 26 compares whole learning curves: each run's mean over its evaluation
            // points from t = 0 to 1000 (the area under its curve), not one point.
            let (ilpo, bco) = (&seeds.ilpo_auc_0_1000, &seeds.bco_auc_0_1000);
            let (difference, verdict) = better_below_ceiling(ilpo, bco, ceiling_of(env));
            claims.push(Claim::new(
                "ilpo",
                format!(
                    "{env}, {regime} demonstrations: ILPO's learning curve above BCO's (mean \
                     over t = 0..1000)"
                ),
                "ILPO performs better than BCO (Fig. 26)",
                format!(
                    "{} against {}; difference {}",
                    shown(over_seeds(ilpo), 1),
                    shown(over_seeds(bco), 1),
                    shown_interval(difference, 1)
                ),
                verdict,
            ));
        }
    }
}

/// The highest return an episode of `env` can have, where one exists and is reached.
fn ceiling_of(env: &str) -> Option<f64> {
    (env == "cartpole").then_some(500.0)
}

fn pvo_claims(summary: &PvoSummary, claims: &mut Vec<Claim>) {
    for (setting, what, threshold, dissertation) in [
        (
            "empty",
            "unseen 25x25 empty mazes",
            0.9,
            "values rise towards the goal in unseen mazes (Fig. 20)",
        ),
        (
            "obstacles",
            "unseen 25x25 obstacle mazes",
            0.8,
            "values rise towards the goal in unseen mazes (Fig. 20)",
        ),
        (
            "pouring",
            "unseen pouring videos",
            0.9,
            "values rise as the glass fills (Fig. 21)",
        ),
    ] {
        let interval = summary
            .value_spearman_seeds
            .get(setting)
            .and_then(|seeds| mean_interval(&seeds.value_spearman));
        claims.push(Claim::new(
            "pvo",
            format!("values follow progress on {what} (Spearman >= {threshold})"),
            dissertation,
            format!("value_spearman {}", shown_interval(interval, 3)),
            Verdict::of(interval.and_then(|i| i.at_least(threshold))),
        ));
    }
    let final_returns = |method: PvoRlMethod| {
        summary
            .rl
            .get(method.name())
            .map_or(&[][..], |figures| &figures.seeds.final_return)
    };
    let steps_to_90 = |method: PvoRlMethod| {
        summary
            .rl
            .get(method.name())
            .and_then(|figures| figures.steps_to_90)
            .map_or("not reached".into(), |steps| {
                format!("at {steps:.0} env steps")
            })
    };
    for method in [PvoRlMethod::Value, PvoRlMethod::Shaping] {
        let (difference, verdict) =
            better(final_returns(method), final_returns(PvoRlMethod::Sparse));
        claims.push(Claim::new(
            "pvo",
            format!(
                "DQN with PVO {} ends above sparse DQN on unseen mazes",
                method.name()
            ),
            "both PVO methods learn much faster than standard RL (Fig. 23)",
            format!(
                "return difference {}; 90% success {}, sparse {}",
                shown_interval(difference, 1),
                steps_to_90(method),
                steps_to_90(PvoRlMethod::Sparse)
            ),
            verdict,
        ));
    }
    if let Some(robustness) = &summary.rl_suboptimal {
        let (difference, verdict) = better(
            &robustness.shaping.seeds.final_return,
            &robustness.sparse.seeds.final_return,
        );
        claims.push(Claim::new(
            "pvo",
            "shaping from a sub-optimal expert's values ends above sparse DQN",
            "PVO still helps when the demonstrations are sub-optimal (ch. 6.4)",
            format!("return difference {}", shown_interval(difference, 1)),
            verdict,
        ));
    }
}

/// The share of the untouched face's distance to the happiness goal that the motion PRF's
/// final face must close: 1.844 -> 0.461 or nearer.
const PRF_HAPPINESS_CLOSED_SHARE: f64 = 0.75;

fn prf_claims(summary: &PrfSummary, claims: &mut Vec<Claim>) {
    let per_seed = |expression: Expression, reward: RewardKind| {
        summary
            .goal_state_distance_seeds
            .get(expression.name())
            .and_then(|seeds| seeds.per_seed(reward.name()))
            .unwrap_or(&[])
    };
    let mean_distance = |expression: Expression, reward: &str| {
        summary
            .goal_state_distance
            .get(expression.name())
            .and_then(|distances| distances.get(reward))
            .copied()
    };
    let happiness = Expression::Happiness;
    // Judged against the untouched face, not against the standard reward's distance (0 when
    // it learns the smile exactly, a line only exactly 0 could reach).
    let neutral = mean_distance(happiness, UNTOUCHED_FACE).filter(|&d| d > 0.0);
    let closed = neutral.and_then(|neutral| {
        let shares: Vec<f64> = per_seed(happiness, RewardKind::Motion)
            .iter()
            .map(|d| 1.0 - d / neutral)
            .collect();
        mean_interval(&shares)
    });
    claims.push(Claim::new(
        "prf",
        format!(
            "happiness: the motion PRF's face closes at least {:.0}% of the untouched face's \
             distance to the goal",
            100.0 * PRF_HAPPINESS_CLOSED_SHARE
        ),
        "the motion PRF learns the smile (Fig. 10)",
        format!(
            "share closed {} (distance {} from the untouched face's {}; the standard reward's {})",
            shown_interval(closed, 3),
            shown(mean_distance(happiness, RewardKind::Motion.name()), 3),
            shown(neutral, 3),
            shown(mean_distance(happiness, RewardKind::Standard.name()), 3)
        ),
        Verdict::of(closed.and_then(|c| c.at_least(PRF_HAPPINESS_CLOSED_SHARE))),
    ));
    let (difference, verdict) = better(
        per_seed(happiness, RewardKind::Face),
        per_seed(happiness, RewardKind::Motion),
    );
    claims.push(Claim::new(
        "prf",
        "happiness: the face PRF ends farther from the goal than the motion PRF",
        "the face PRF does not learn the smile (Fig. 10)",
        format!("distance difference {}", shown_interval(difference, 3)),
        verdict,
    ));
    let surprise = Expression::Surprise;
    let standard_scaled: Vec<f64> = per_seed(surprise, RewardKind::Standard)
        .iter()
        .map(|d| d * 1.5)
        .collect();
    let (difference, verdict) = better(per_seed(surprise, RewardKind::Motion), &standard_scaled);
    claims.push(Claim::new(
        "prf",
        "surprise: the motion PRF ends beyond 1.5x the standard reward's distance",
        "both PRFs learn the wrong surprise face (Fig. 11)",
        format!(
            "motion minus 1.5 x standard {}",
            shown_interval(difference, 3)
        ),
        verdict,
    ));
}

fn cdpr_claims(summary: &CdprSummary, claims: &mut Vec<Claim>) {
    for domain in GoalDomain::ALL {
        let domain = domain.name();
        let (cdpr, ifo) = summary
            .room_accuracy_seeds
            .get(domain)
            .map_or((&[][..], &[][..]), |seeds| {
                (&seeds.cdpr[..], &seeds.ifo[..])
            });
        let (difference, verdict) = better(cdpr, ifo);
        claims.push(Claim::new(
            "cdpr",
            format!(
                "{domain} goals: the CDPR rewards the goal's room on unseen mazes better than IFO"
            ),
            "CDPRs are highest in the goal room; IFO's are not (Fig. 16)",
            format!(
                "room_accuracy {} against {}; difference {}",
                shown_interval(mean_interval(cdpr), 3),
                shown_interval(mean_interval(ifo), 3),
                shown_interval(difference, 3)
            ),
            verdict,
        ));
        let rl = |reward: &str| summary.rl.get(reward);
        let per_seed = |reward: &str| rl(reward).map_or(&[][..], |figures| &figures.seeds.success);
        let success = |reward: &str| rl(reward).map(|figures| figures.success);
        let difference = difference_interval(per_seed(domain), per_seed(STANDARD_REWARD));
        claims.push(Claim::new(
            "cdpr",
            format!(
                "DQN with the {domain} CDPR solves the goals the standard reward does (success \
                 within {CDPR_SUCCESS_MARGIN} of it)"
            ),
            "CDPRs learn as well as the standard reward (Fig. 17)",
            format!(
                "success {} against {}; difference {}",
                shown(success(domain), 2),
                shown(success(STANDARD_REWARD), 2),
                shown_interval(difference, 2)
            ),
            Verdict::of(difference.and_then(|d| d.at_least(-CDPR_SUCCESS_MARGIN))),
        ));
    }
}

/// How far below the standard reward's success rate (over both goals) a CDPR's may end and
/// still count as learning "as well": one goal missed in five seeds' ten runs is 0.1.
const CDPR_SUCCESS_MARGIN: f64 = 0.2;

fn platformer_claims(summary: &PlatformerSummary, claims: &mut Vec<Claim>) {
    for level in [Difficulty::Easy, Difficulty::Hard] {
        let level = level.name();
        fn of<'a>(
            method: &'a BTreeMap<String, SuccessFigures>,
            level: &str,
        ) -> (Option<f64>, &'a [f64]) {
            method
                .get(level)
                .map_or((None, &[][..]), |f| (f.success, &f.seeds.success[..]))
        }
        let ((ilpo, ilpo_seeds), (bco, bco_seeds)) =
            (of(&summary.ilpo, level), of(&summary.bco, level));
        let (difference, verdict) = better(ilpo_seeds, bco_seeds);
        claims.push(Claim::new(
            "platformer",
            format!("{level} level: image ILPO collects the coin more often than BCO"),
            "ILPO below the expert but well above BCO (Fig. 29)",
            format!(
                "success {} against {}; difference {}",
                shown(ilpo, 2),
                shown(bco, 2),
                shown_interval(difference, 2)
            ),
            verdict,
        ));
    }
    let final_returns = |method: PvoRlMethod| {
        summary
            .pvo
            .methods
            .get(method.name())
            .map_or(&[][..], |figures| &figures.seeds.final_return)
    };
    let (difference, verdict) = better(
        final_returns(PvoRlMethod::Shaping),
        final_returns(PvoRlMethod::Sparse),
    );
    claims.push(Claim::new(
        "platformer",
        "DQN with PVO shaping ends above sparse DQN on unseen levels",
        "PVO learns faster than standard RL on CoinRun (Fig. 23)",
        format!("return difference {}", shown_interval(difference, 1)),
        verdict,
    ));
}

/// The claims as a Markdown table: each claim, the dissertation's figure, ours, and the
/// verdict.
pub fn claims_table(claims: &[Claim]) -> String {
    let mut table = Report::default();
    let rows: Vec<Vec<String>> = claims
        .iter()
        .map(|c| {
            vec![
                c.experiment.clone(),
                c.claim.clone(),
                c.dissertation.clone(),
                c.measured.clone(),
                c.verdict.shown().to_string(),
            ]
        })
        .collect();
    table.table(
        &["experiment", "claim", "dissertation", "here", "verdict"],
        &rows,
    );
    table.text().to_string()
}

/// What the intervals of the claims table are and when a claim is decided.
pub const CLAIMS_RULE: &str = "Figures in brackets are 95% intervals over seeds or trainings \
     (Student-t for a mean, Welch for a difference); a claim holds or fails only when it rests on \
     at least 5 seeds and its interval is on one side of the line, and is undecided otherwise. \
     Two methods at the environment's highest return on every seed are tied at the ceiling.";

/// The report's opening table, after the rule it is read by.
pub fn write_claims(claims: &[Claim], report: &mut Report) {
    report.paragraph(CLAIMS_RULE);
    report.append(Report::from_text(claims_table(claims)));
}

#[cfg(test)]
mod tests {
    use super::super::cdpr::{RlSuccess, RoomAccuracySeeds};
    use super::super::ilpo::{EnvFigures, RegimeFigures, RegimeSeeds};
    use super::super::platformer::pvo_runs::PlatformerPvoFigures;
    use super::super::prf::PrfExperiment;
    use super::super::pvo::rl::MethodFigures;
    use super::super::pvo::{PvoExperiment, ValueSpearmanSeeds};
    use super::super::split::EvalSplit;
    use super::super::{FinalReturnSeeds, ReturnFigures, SuccessSeeds};
    use super::*;
    use crate::stats::statistics::{SeedFigures, mean};
    use Verdict::*;
    use serde_json::json;

    fn verdict_of(summaries: &Summaries, claim_starts: &str) -> Verdict {
        check_claims(summaries)
            .iter()
            .find(|c| c.claim.starts_with(claim_starts))
            .unwrap_or_else(|| panic!("no claim starting {claim_starts:?}"))
            .verdict
    }

    fn returns(per_seed: &[f64]) -> ReturnFigures {
        ReturnFigures {
            seeds: FinalReturnSeeds {
                final_return: per_seed.to_vec(),
            },
            ..ReturnFigures::default()
        }
    }

    /// The platformer's figures: ILPO's and BCO's successes on the easy and the hard level, and
    /// PVO shaping's and sparse DQN's final returns.
    fn platformer(
        ilpo: [&[f64]; 2],
        bco: [&[f64]; 2],
        shaping: &[f64],
        sparse: &[f64],
    ) -> Summaries {
        let levels = |per_level: [&[f64]; 2]| -> BTreeMap<String, SuccessFigures> {
            ["easy", "hard"]
                .into_iter()
                .zip(per_level)
                .filter(|(_, per_seed)| !per_seed.is_empty())
                .map(|(level, per_seed)| {
                    let figures = SuccessFigures {
                        success: Some(mean(per_seed)),
                        seeds: SuccessSeeds {
                            success: per_seed.to_vec(),
                        },
                    };
                    (level.to_string(), figures)
                })
                .collect()
        };
        Summaries {
            platformer: Some(Ok(PlatformerSummary {
                split: EvalSplit::Test,
                env_steps_per_second: 1.0,
                expert_success_easy: 1.0,
                ilpo: levels(ilpo),
                bco: levels(bco),
                pvo: PlatformerPvoFigures {
                    methods: BTreeMap::from([
                        ("shaping".to_string(), returns(shaping)),
                        ("sparse".to_string(), returns(sparse)),
                    ]),
                    ..PlatformerPvoFigures::default()
                },
            })),
            ..Summaries::default()
        }
    }

    fn cdpr(room_accuracy: &[(&str, &[f64], &[f64])], rl: &[(&str, &[f64])]) -> Summaries {
        let room_accuracy_seeds = room_accuracy
            .iter()
            .map(|&(domain, cdpr, ifo)| {
                let seeds = RoomAccuracySeeds {
                    cdpr: cdpr.to_vec(),
                    ifo: ifo.to_vec(),
                };
                (domain.to_string(), seeds)
            })
            .collect();
        let rl = rl
            .iter()
            .map(|&(reward, per_seed)| {
                let figures = RlSuccess {
                    success: mean(per_seed),
                    success_per_goal: vec![],
                    seeds: SuccessSeeds {
                        success: per_seed.to_vec(),
                    },
                };
                (reward.to_string(), figures)
            })
            .collect();
        Summaries {
            cdpr: Some(Ok(CdprSummary {
                split: EvalSplit::Test,
                room_accuracy: BTreeMap::new(),
                ifo_room_accuracy: BTreeMap::new(),
                room_accuracy_seeds,
                rl,
            })),
            ..Summaries::default()
        }
    }

    #[test]
    fn a_comparison_holds_only_when_its_interval_clears_zero() {
        let summaries = platformer(
            [&[0.8, 0.9, 0.7, 0.8, 0.8], &[0.0, 0.9, 0.1, 0.8, 0.5]],
            [&[0.1, 0.0, 0.2, 0.1, 0.1], &[0.2, 0.0, 0.1, 0.3, 0.2]],
            &[0.0, 0.0, 0.0, 1.0, 0.0],
            &[10.0, 9.0, 10.0, 9.5, 10.0],
        );
        let claims = check_claims(&summaries);
        let verdicts: Vec<Verdict> = claims.iter().map(|c| c.verdict).collect();
        // Easy: clearly above; hard: seeds that straddle; PVO: clearly below.
        assert_eq!(verdicts, vec![Holds, Undecided, DoesNotHold]);
        assert!(claims[0].measured.contains("5 seeds"), "{:?}", claims[0]);

        let mut report = Report::default();
        write_claims(&claims, &mut report);
        let text = report.text();
        assert!(
            text.contains("**does not hold**") && text.contains("undecided"),
            "{text}"
        );
    }

    #[test]
    fn four_seeds_decide_nothing_however_far_apart() {
        let summaries = platformer(
            [&[0.8, 0.9, 0.7, 0.8], &[]],
            [&[0.1, 0.0, 0.2, 0.1], &[]],
            &[],
            &[],
        );
        assert_eq!(verdict_of(&summaries, "easy level"), Undecided);
    }

    #[test]
    fn missing_figures_and_single_trainings_leave_a_claim_undecided() {
        let mut summaries = platformer([&[], &[]], [&[], &[]], &[], &[]);
        summaries.cdpr = cdpr(&[("handshape", &[1.0], &[0.2])], &[]).cdpr;
        let claims = check_claims(&summaries);
        assert!(claims.iter().all(|c| c.verdict == Undecided), "{claims:?}");
        let platformer = claims
            .iter()
            .find(|c| c.experiment == "platformer")
            .unwrap();
        assert!(
            platformer.measured.contains("not reached"),
            "{platformer:?}"
        );
    }

    fn ilpo_regime(ilpo_auc: &[f64], bco_auc: &[f64]) -> RegimeFigures {
        RegimeFigures {
            expert: 500.0,
            seeds: RegimeSeeds {
                ilpo_auc_0_1000: ilpo_auc.to_vec(),
                bco_auc_0_1000: bco_auc.to_vec(),
                ..RegimeSeeds::default()
            },
            ..RegimeFigures::default()
        }
    }

    fn ilpo(envs: [(&str, [RegimeFigures; 2]); 2]) -> Summaries {
        let envs = envs
            .into_iter()
            .map(|(env, [noisy, optimal])| {
                let regimes = BTreeMap::from([
                    ("noisy".to_string(), noisy),
                    ("optimal".to_string(), optimal),
                ]);
                let figures = EnvFigures {
                    regimes,
                    latent_sweep: None,
                };
                (env.to_string(), figures)
            })
            .collect();
        Summaries {
            ilpo: Some(Ok(IlpoSummary {
                split: EvalSplit::Test,
                envs,
            })),
            ..Summaries::default()
        }
    }

    #[test]
    fn ilpo_against_bco_compares_whole_curves_and_ties_at_cartpoles_ceiling() {
        let five = |x: f64| [x, x, x, x, x];
        let summaries = ilpo([
            (
                "cartpole",
                [
                    ilpo_regime(&five(500.0), &five(500.0)),
                    ilpo_regime(&[480.0, 470.0, 490.0, 485.0, 475.0], &five(500.0)),
                ],
            ),
            (
                "acrobot",
                [
                    ilpo_regime(
                        &[-90.0, -95.0, -92.0, -91.0, -93.0],
                        &[-150.0, -140.0, -160.0, -155.0, -145.0],
                    ),
                    ilpo_regime(
                        &[-90.0, -95.0, -92.0, -91.0, -93.0],
                        &[-90.0, -200.0, -92.0, -150.0, -93.0],
                    ),
                ],
            ),
        ]);
        let curves = "demonstrations: ILPO's learning curve";
        assert_eq!(
            verdict_of(&summaries, &format!("cartpole, noisy {curves}")),
            TiedAtCeiling
        );
        // Below the ceiling on one side, the comparison is an ordinary one.
        assert_eq!(
            verdict_of(&summaries, &format!("cartpole, optimal {curves}")),
            DoesNotHold
        );
        assert_eq!(
            verdict_of(&summaries, &format!("acrobot, noisy {curves}")),
            Holds
        );
        assert_eq!(
            verdict_of(&summaries, &format!("acrobot, optimal {curves}")),
            Undecided
        );
        let shown = claims_table(&check_claims(&summaries));
        assert!(shown.contains("tied at the ceiling"), "{shown}");
    }

    #[test]
    fn a_value_claim_holds_only_when_its_seeds_clear_the_threshold() {
        let pvo = |rhos: &[f64]| {
            let summary = PvoSummary {
                split: EvalSplit::Test,
                value_spearman: BTreeMap::new(),
                value_spearman_seeds: BTreeMap::from([(
                    "empty".to_string(),
                    ValueSpearmanSeeds {
                        value_spearman: rhos.to_vec(),
                    },
                )]),
                value_spearman_convolutional: BTreeMap::new(),
                rl: BTreeMap::from([("sparse".to_string(), MethodFigures::default())]),
                rl_suboptimal: None,
                mazes: Default::default(),
                pouring: Default::default(),
                config: PvoExperiment::quick(),
            };
            let summaries = Summaries {
                pvo: Some(Ok(summary)),
                ..Summaries::default()
            };
            verdict_of(&summaries, "values follow progress on unseen 25x25 empty")
        };
        assert_eq!(pvo(&[0.95, 0.96, 0.97, 0.95, 0.96]), Holds);
        assert_eq!(pvo(&[0.5, 0.6, 0.55, 0.5, 0.6]), DoesNotHold);
        assert_eq!(pvo(&[0.99, 0.6, 0.99, 0.7, 0.99]), Undecided);
        assert_eq!(pvo(&[0.99]), Undecided);
    }

    #[test]
    fn a_cdpr_rewards_the_goal_room_better_than_ifo_only_when_its_trainings_say_so() {
        let verdict = |cdpr_seeds: &[f64], ifo: &[f64]| {
            verdict_of(&cdpr(&[("speech", cdpr_seeds, ifo)], &[]), "speech goals")
        };
        let five = |x: f64| [x, x + 0.01, x - 0.01, x, x + 0.02];
        assert_eq!(verdict(&five(0.95), &five(0.25)), Holds);
        assert_eq!(verdict(&five(0.2), &five(0.9)), DoesNotHold);
        assert_eq!(verdict(&[1.0, 0.1, 1.0, 0.1, 0.9], &five(0.5)), Undecided);
        assert_eq!(verdict(&[1.0], &[0.2]), Undecided);
    }

    #[test]
    fn the_motion_prf_is_judged_by_the_share_of_the_untouched_faces_distance_it_closes() {
        let prf = |motion: &[f64]| {
            let distances = BTreeMap::from([
                (UNTOUCHED_FACE.to_string(), 2.0),
                ("motion".to_string(), 0.0),
                ("standard".to_string(), 0.0),
            ]);
            let summary = PrfSummary {
                split: EvalSplit::Test,
                goal_state_distance: BTreeMap::from([("happiness".to_string(), distances)]),
                goal_state_distance_seeds: BTreeMap::from([(
                    "happiness".to_string(),
                    SeedFigures::default().with("motion", motion.to_vec()),
                )]),
                motion_template_delta_units: "frames".into(),
                runs: vec![],
                config: PrfExperiment::quick(),
            };
            let summaries = Summaries {
                prf: Some(Ok(summary)),
                ..Summaries::default()
            };
            verdict_of(&summaries, "happiness: the motion PRF")
        };
        // Closing 90% of 2.0 leaves 0.2; 50% leaves 1.0; 0.75 is the line.
        assert_eq!(prf(&[0.2, 0.21, 0.19, 0.2, 0.2]), Holds);
        assert_eq!(prf(&[1.0, 1.1, 0.9, 1.0, 1.0]), DoesNotHold);
        assert_eq!(prf(&[0.0, 1.0, 0.0, 1.0, 0.5]), Undecided);
        // A standard distance of 0 no longer makes the claim unreachable.
        assert_eq!(prf(&[0.0, 0.0, 0.0, 0.0, 0.0]), Holds);
    }

    #[test]
    fn a_cdpr_learns_as_well_only_when_its_seeds_end_near_the_standard_rewards() {
        let verdict = |handshape: &[f64]| {
            let summaries = cdpr(
                &[],
                &[
                    ("handshape", handshape),
                    (STANDARD_REWARD, &[1.0, 1.0, 1.0, 1.0, 1.0]),
                ],
            );
            verdict_of(&summaries, "DQN with the handshape")
        };
        assert_eq!(verdict(&[1.0, 1.0, 1.0, 1.0, 1.0]), Holds);
        assert_eq!(verdict(&[0.5, 0.0, 0.5, 0.5, 0.0]), DoesNotHold);
        assert_eq!(verdict(&[1.0, 0.5, 1.0, 0.0, 1.0]), Undecided);
        // One seed a goal decides nothing.
        assert_eq!(verdict(&[1.0]), Undecided);
    }

    #[test]
    fn claims_read_the_summaries_pgs_reproduce_writes() {
        let Some(Ok(written)) = ilpo([
            (
                "cartpole",
                [ilpo_regime(&[1.0; 5], &[0.0; 5]), RegimeFigures::default()],
            ),
            (
                "acrobot",
                [RegimeFigures::default(), RegimeFigures::default()],
            ),
        ])
        .ilpo
        else {
            unreachable!()
        };
        // As `pgs reproduce` writes it: the figures and the run's record beside them.
        let mut object = serde_json::to_value(&written).unwrap();
        object["wall_seconds"] = json!(12.0);
        object["provenance"] = json!({ "commit": "abc" });
        object["settings"] = json!({ "seeds": 5 });
        let summaries = Summaries::from_json(&json!({ "ilpo": object }));
        assert_eq!(summaries.ilpo, Some(Ok(written)));
        assert_eq!(
            verdict_of(
                &summaries,
                "cartpole, noisy demonstrations: ILPO's learning curve"
            ),
            Holds
        );
    }

    #[test]
    fn a_summary_that_lacks_a_figure_says_so_in_the_table() {
        let mut object = serde_json::to_value(
            ilpo([
                (
                    "cartpole",
                    [RegimeFigures::default(), RegimeFigures::default()],
                ),
                (
                    "acrobot",
                    [RegimeFigures::default(), RegimeFigures::default()],
                ),
            ])
            .ilpo
            .unwrap()
            .unwrap(),
        )
        .unwrap();
        object["acrobot"]["noisy"]
            .as_object_mut()
            .unwrap()
            .remove("bco_auc_0_1000_per_seed");
        let claims = check_claims(&Summaries::from_json(&json!({ "ilpo": object })));
        assert_eq!(claims.len(), 1, "{claims:?}");
        assert_eq!(claims[0].verdict, Undecided);
        assert!(
            claims[0].measured.contains("bco_auc_0_1000_per_seed"),
            "{:?}",
            claims[0]
        );
    }

    #[test]
    fn claims_survive_a_round_trip_through_json() {
        let claim = Claim::new("prf", "c", "d", "m".into(), TiedAtCeiling);
        let json = serde_json::to_value(&claim).unwrap();
        assert_eq!(json["verdict"], "tied_at_ceiling");
        let back: Claim = serde_json::from_value(json).unwrap();
        assert_eq!(back.verdict, TiedAtCeiling);
    }
}
