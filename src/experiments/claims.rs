//! The dissertation's claims, each checked against a reproduction's summary: the table that
//! opens the report and the `claims` list of `summary.json`.
//!
//! A comparison holds only when its 95% interval over seeds says so
//! ([`statistics`](crate::stats::statistics): Student-t for a mean, Welch for a difference): a
//! claim whose interval straddles the line, or that rests on fewer than
//! [`MIN_SEEDS_TO_DECIDE`](crate::stats::statistics::MIN_SEEDS_TO_DECIDE) seeds, is undecided,
//! however its means compare. Two methods that both
//! sit at the environment's ceiling on every seed are tied there: neither holds nor fails.

use super::Report;
use crate::stats::statistics::{Interval, difference_interval, mean_interval};
use serde::{Deserialize, Serialize};
use serde_json::Value;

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

/// The figure at `path` (keys separated by `.`) of `summary`.
fn at<'a>(summary: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.')
        .try_fold(summary, |value, key| value.get(key))
}

fn figure(summary: &Value, path: &str) -> Option<f64> {
    at(summary, path).and_then(Value::as_f64)
}

/// The per-seed values at `path`, if it is an array of numbers.
fn seeds(summary: &Value, path: &str) -> Option<Vec<f64>> {
    at(summary, path)?
        .as_array()?
        .iter()
        .map(Value::as_f64)
        .collect()
}

fn shown(value: Option<f64>, decimals: usize) -> String {
    value.map_or("not reached".into(), |v| format!("{v:.decimals$}"))
}

fn shown_interval(interval: Option<Interval>, decimals: usize) -> String {
    interval.map_or("not reached".into(), |i| i.shown(decimals))
}

/// `a - b` over seeds: its interval and whether it lies above zero.
fn better(a: Option<Vec<f64>>, b: Option<Vec<f64>>) -> (Option<Interval>, Verdict) {
    better_below_ceiling(a, b, None)
}

/// [`better`], where both methods at `ceiling` on every seed (e.g. CartPole's 500) are tied
/// there.
fn better_below_ceiling(
    a: Option<Vec<f64>>,
    b: Option<Vec<f64>>,
    ceiling: Option<f64>,
) -> (Option<Interval>, Verdict) {
    let at_ceiling = |values: &Option<Vec<f64>>| {
        ceiling
            .zip(values.as_ref())
            .is_some_and(|(ceiling, values)| {
                !values.is_empty() && values.iter().all(|&v| v >= ceiling)
            })
    };
    let tied = at_ceiling(&a) && at_ceiling(&b);
    let difference = a.zip(b).and_then(|(a, b)| difference_interval(&a, &b));
    let verdict = if tied {
        Verdict::TiedAtCeiling
    } else {
        Verdict::of(difference.and_then(|d| d.above(0.0)))
    };
    (difference, verdict)
}

/// Every claim whose experiment is in `summary` (the object `pgs reproduce` writes, one key
/// per experiment).
pub fn check_claims(summary: &Value) -> Vec<Claim> {
    let mut claims = Vec::new();
    let runs = |experiment: &str| summary.get(experiment).is_some_and(Value::is_object);
    if runs("ilpo") {
        ilpo_claims(summary, &mut claims);
    }
    if runs("pvo") {
        pvo_claims(summary, &mut claims);
    }
    if runs("prf") {
        prf_claims(summary, &mut claims);
    }
    if runs("cdpr") {
        cdpr_claims(summary, &mut claims);
    }
    if runs("platformer") {
        platformer_claims(summary, &mut claims);
    }
    claims
}

fn ilpo_claims(summary: &Value, claims: &mut Vec<Claim>) {
    for env in ["cartpole", "acrobot"] {
        for regime in ["noisy", "optimal"] {
            let key = |name: &str| format!("ilpo.{env}.{regime}.{name}");
            let demo = figure(summary, &key("demo"));
            let expert = figure(summary, &key("expert"));
            let level =
                seeds(summary, &key("ilpo_mean_100_1000_per_seed")).and_then(|s| mean_interval(&s));
            // The dissertation's ILPO reaches the expert, not only the noisy demonstrations
            // (whose random actions cost return); five below the expert's greedy return counts.
            let line = expert.map(|e| e - 5.0);
            claims.push(Claim::new(
                "ilpo",
                format!(
                    "{env}, {regime} demonstrations: ILPO's mean return over t = 100..1000 \
                     reaches the expert's (within 5)"
                ),
                "as good as the expert within about 100 env steps (Fig. 26)",
                format!(
                    "{} against the expert's {} (demonstrations {})",
                    shown_interval(level, 1),
                    shown(expert, 1),
                    shown(demo, 1)
                ),
                Verdict::of(level.zip(line).and_then(|(l, line)| l.at_least(line))),
            ));
            // Fig. 26 compares whole learning curves: each run's mean over its evaluation
            // points from t = 0 to 1000 (the area under its curve), not one point.
            let auc = |method: &str| seeds(summary, &key(&format!("{method}_auc_0_1000_per_seed")));
            let (ilpo_auc, bco_auc) = (auc("ilpo"), auc("bco"));
            let over_seeds = |values: &Option<Vec<f64>>| {
                values
                    .as_ref()
                    .and_then(|v| mean_interval(v))
                    .map(|i| i.estimate)
            };
            let (ilpo_mean, bco_mean) = (over_seeds(&ilpo_auc), over_seeds(&bco_auc));
            let (difference, verdict) = better_below_ceiling(ilpo_auc, bco_auc, ceiling_of(env));
            claims.push(Claim::new(
                "ilpo",
                format!(
                    "{env}, {regime} demonstrations: ILPO's learning curve above BCO's (mean \
                     over t = 0..1000)"
                ),
                "ILPO performs better than BCO (Fig. 26)",
                format!(
                    "{} against {}; difference {}",
                    shown(ilpo_mean, 1),
                    shown(bco_mean, 1),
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

fn pvo_claims(summary: &Value, claims: &mut Vec<Claim>) {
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
        let interval = seeds(
            summary,
            &format!("pvo.value_spearman_seeds.{setting}.value_spearman_per_seed"),
        )
        .and_then(|rhos| mean_interval(&rhos));
        claims.push(Claim::new(
            "pvo",
            format!("values follow progress on {what} (Spearman >= {threshold})"),
            dissertation,
            format!("value_spearman {}", shown_interval(interval, 3)),
            Verdict::of(interval.and_then(|i| i.at_least(threshold))),
        ));
    }
    let steps_to_90 = |method: &str| {
        figure(summary, &format!("pvo.rl.{method}.steps_to_90"))
            .map_or("not reached".into(), |steps| {
                format!("at {steps:.0} env steps")
            })
    };
    for method in ["value", "shaping"] {
        let (difference, verdict) = better(
            seeds(summary, &format!("pvo.rl.{method}.final_return_per_seed")),
            seeds(summary, "pvo.rl.sparse.final_return_per_seed"),
        );
        claims.push(Claim::new(
            "pvo",
            format!("DQN with PVO {method} ends above sparse DQN on unseen mazes"),
            "both PVO methods learn much faster than standard RL (Fig. 23)",
            format!(
                "return difference {}; 90% success {}, sparse {}",
                shown_interval(difference, 1),
                steps_to_90(method),
                steps_to_90("sparse")
            ),
            verdict,
        ));
    }
    let (difference, verdict) = better(
        seeds(summary, "pvo.rl_suboptimal.shaping.final_return_per_seed"),
        seeds(summary, "pvo.rl_suboptimal.sparse.final_return_per_seed"),
    );
    claims.push(Claim::new(
        "pvo",
        "shaping from a sub-optimal expert's values ends above sparse DQN",
        "PVO still helps when the demonstrations are sub-optimal (ch. 6.4)",
        format!("return difference {}", shown_interval(difference, 1)),
        verdict,
    ));
}

/// The share of the untouched face's distance to the happiness goal that the motion PRF's
/// final face must close: 1.844 -> 0.461 or nearer.
const PRF_HAPPINESS_CLOSED_SHARE: f64 = 0.75;

fn prf_claims(summary: &Value, claims: &mut Vec<Claim>) {
    let per_seed = |expression: &str, reward: &str| {
        seeds(
            summary,
            &format!("prf.goal_state_distance_seeds.{expression}.{reward}_per_seed"),
        )
    };
    let mean_distance = |expression: &str, reward: &str| {
        figure(
            summary,
            &format!("prf.goal_state_distance.{expression}.{reward}"),
        )
    };
    // Judged against the untouched face, not against the standard reward's distance (0 when
    // it learns the smile exactly, a line only exactly 0 could reach).
    let neutral = mean_distance("happiness", "neutral").filter(|&d| d > 0.0);
    let closed = neutral
        .zip(per_seed("happiness", "motion"))
        .and_then(|(neutral, motion)| {
            mean_interval(&motion.iter().map(|d| 1.0 - d / neutral).collect::<Vec<_>>())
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
            shown(mean_distance("happiness", "motion"), 3),
            shown(neutral, 3),
            shown(mean_distance("happiness", "standard"), 3)
        ),
        Verdict::of(closed.and_then(|c| c.at_least(PRF_HAPPINESS_CLOSED_SHARE))),
    ));
    let (difference, verdict) = better(
        per_seed("happiness", "face"),
        per_seed("happiness", "motion"),
    );
    claims.push(Claim::new(
        "prf",
        "happiness: the face PRF ends farther from the goal than the motion PRF",
        "the face PRF does not learn the smile (Fig. 10)",
        format!("distance difference {}", shown_interval(difference, 3)),
        verdict,
    ));
    let scaled = |values: Option<Vec<f64>>, by: f64| {
        values.map(|v| v.into_iter().map(|x| x * by).collect::<Vec<_>>())
    };
    let (difference, verdict) = better(
        per_seed("surprise", "motion"),
        scaled(per_seed("surprise", "standard"), 1.5),
    );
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

fn cdpr_claims(summary: &Value, claims: &mut Vec<Claim>) {
    for domain in ["handshape", "speech"] {
        let accuracy = |reward: &str| {
            seeds(
                summary,
                &format!("cdpr.room_accuracy_seeds.{domain}.{reward}_per_seed"),
            )
        };
        let (cdpr, ifo) = (accuracy("cdpr"), accuracy("ifo"));
        let (difference, verdict) = better(cdpr.clone(), ifo.clone());
        let over_seeds = |values: Option<Vec<f64>>| values.and_then(|v| mean_interval(&v));
        claims.push(Claim::new(
            "cdpr",
            format!(
                "{domain} goals: the CDPR rewards the goal's room on unseen mazes better than IFO"
            ),
            "CDPRs are highest in the goal room; IFO's are not (Fig. 16)",
            format!(
                "room_accuracy {} against {}; difference {}",
                shown_interval(over_seeds(cdpr), 3),
                shown_interval(over_seeds(ifo), 3),
                shown_interval(difference, 3)
            ),
            verdict,
        ));
        let success = |reward: &str| figure(summary, &format!("cdpr.rl.{reward}.success"));
        let per_seed = |reward: &str| seeds(summary, &format!("cdpr.rl.{reward}.success_per_seed"));
        let difference = per_seed(domain)
            .zip(per_seed("standard"))
            .and_then(|(cdpr, standard)| difference_interval(&cdpr, &standard));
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
                shown(success("standard"), 2),
                shown_interval(difference, 2)
            ),
            Verdict::of(difference.and_then(|d| d.at_least(-CDPR_SUCCESS_MARGIN))),
        ));
    }
}

/// How far below the standard reward's success rate (over both goals) a CDPR's may end and
/// still count as learning "as well": one goal missed in five seeds' ten runs is 0.1.
const CDPR_SUCCESS_MARGIN: f64 = 0.2;

fn platformer_claims(summary: &Value, claims: &mut Vec<Claim>) {
    for level in ["easy", "hard"] {
        let per_seed = |method: &str| {
            seeds(
                summary,
                &format!("platformer.{method}.{level}.success_per_seed"),
            )
        };
        let success =
            |method: &str| figure(summary, &format!("platformer.{method}.{level}.success"));
        let (difference, verdict) = better(per_seed("ilpo"), per_seed("bco"));
        claims.push(Claim::new(
            "platformer",
            format!("{level} level: image ILPO collects the coin more often than BCO"),
            "ILPO below the expert but well above BCO (Fig. 29)",
            format!(
                "success {} against {}; difference {}",
                shown(success("ilpo"), 2),
                shown(success("bco"), 2),
                shown_interval(difference, 2)
            ),
            verdict,
        ));
    }
    let (difference, verdict) = better(
        seeds(summary, "platformer.pvo.shaping.final_return_per_seed"),
        seeds(summary, "platformer.pvo.sparse.final_return_per_seed"),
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
    use super::*;
    use Verdict::*;
    use serde_json::json;

    fn verdict_of(summary: &Value, claim_starts: &str) -> Verdict {
        check_claims(summary)
            .iter()
            .find(|c| c.claim.starts_with(claim_starts))
            .unwrap_or_else(|| panic!("no claim starting {claim_starts:?}"))
            .verdict
    }

    #[test]
    fn a_comparison_holds_only_when_its_interval_clears_zero() {
        let summary = json!({
            "platformer": {
                "ilpo": {
                    "easy": { "success": 0.8, "success_per_seed": [0.8, 0.9, 0.7, 0.8, 0.8] },
                    "hard": { "success": 0.45, "success_per_seed": [0.0, 0.9, 0.1, 0.8, 0.5] },
                },
                "bco": {
                    "easy": { "success": 0.1, "success_per_seed": [0.1, 0.0, 0.2, 0.1, 0.1] },
                    "hard": { "success": 0.1, "success_per_seed": [0.2, 0.0, 0.1, 0.3, 0.2] },
                },
                "pvo": {
                    "shaping": { "final_return_per_seed": [0.0, 0.0, 0.0, 1.0, 0.0] },
                    "sparse": { "final_return_per_seed": [10.0, 9.0, 10.0, 9.5, 10.0] },
                },
            }
        });
        let claims = check_claims(&summary);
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
        let summary = json!({ "platformer": {
            "ilpo": { "easy": { "success_per_seed": [0.8, 0.9, 0.7, 0.8] } },
            "bco": { "easy": { "success_per_seed": [0.1, 0.0, 0.2, 0.1] } },
        } });
        assert_eq!(verdict_of(&summary, "easy level"), Undecided);
    }

    #[test]
    fn missing_figures_and_single_trainings_leave_a_claim_undecided() {
        let summary = json!({
            "platformer": { "ilpo": { "easy": { "success": null } } },
            "cdpr": { "room_accuracy_seeds": { "handshape": {
                "cdpr_per_seed": [1.0], "ifo_per_seed": [0.2] } } },
        });
        let claims = check_claims(&summary);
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

    #[test]
    fn ilpo_against_bco_compares_whole_curves_and_ties_at_cartpoles_ceiling() {
        let regime = |ilpo: Value, bco: Value| json!({ "ilpo_auc_0_1000_per_seed": ilpo, "bco_auc_0_1000_per_seed": bco });
        let summary = json!({ "ilpo": {
            "cartpole": { "noisy": regime(json!([500.0, 500.0, 500.0, 500.0, 500.0]), json!([500.0, 500.0, 500.0, 500.0, 500.0])),
                          "optimal": regime(json!([480.0, 470.0, 490.0, 485.0, 475.0]),
                                            json!([500.0, 500.0, 500.0, 500.0, 500.0])) },
            "acrobot": { "noisy": regime(json!([-90.0, -95.0, -92.0, -91.0, -93.0]),
                                         json!([-150.0, -140.0, -160.0, -155.0, -145.0])),
                         "optimal": regime(json!([-90.0, -95.0, -92.0, -91.0, -93.0]),
                                           json!([-90.0, -200.0, -92.0, -150.0, -93.0])) },
        } });
        let curves = "demonstrations: ILPO's learning curve";
        assert_eq!(
            verdict_of(&summary, &format!("cartpole, noisy {curves}")),
            TiedAtCeiling
        );
        // Below the ceiling on one side, the comparison is an ordinary one.
        assert_eq!(
            verdict_of(&summary, &format!("cartpole, optimal {curves}")),
            DoesNotHold
        );
        assert_eq!(
            verdict_of(&summary, &format!("acrobot, noisy {curves}")),
            Holds
        );
        assert_eq!(
            verdict_of(&summary, &format!("acrobot, optimal {curves}")),
            Undecided
        );
        let shown = claims_table(&check_claims(&summary));
        assert!(shown.contains("tied at the ceiling"), "{shown}");
    }

    #[test]
    fn a_value_claim_holds_only_when_its_seeds_clear_the_threshold() {
        let pvo = |rhos: Value| {
            let summary = json!({ "pvo": { "value_spearman_seeds": {
                "empty": { "value_spearman_per_seed": rhos } } } });
            verdict_of(&summary, "values follow progress on unseen 25x25 empty")
        };
        assert_eq!(pvo(json!([0.95, 0.96, 0.97, 0.95, 0.96])), Holds);
        assert_eq!(pvo(json!([0.5, 0.6, 0.55, 0.5, 0.6])), DoesNotHold);
        assert_eq!(pvo(json!([0.99, 0.6, 0.99, 0.7, 0.99])), Undecided);
        assert_eq!(pvo(json!([0.99])), Undecided);
    }

    #[test]
    fn a_cdpr_rewards_the_goal_room_better_than_ifo_only_when_its_trainings_say_so() {
        let cdpr = |cdpr: Value, ifo: Value| {
            let summary = json!({ "cdpr": { "room_accuracy_seeds": {
                "speech": { "cdpr_per_seed": cdpr, "ifo_per_seed": ifo } } } });
            verdict_of(&summary, "speech goals")
        };
        let five = |x: f64| json!([x, x + 0.01, x - 0.01, x, x + 0.02]);
        assert_eq!(cdpr(five(0.95), five(0.25)), Holds);
        assert_eq!(cdpr(five(0.2), five(0.9)), DoesNotHold);
        assert_eq!(cdpr(json!([1.0, 0.1, 1.0, 0.1, 0.9]), five(0.5)), Undecided);
        assert_eq!(cdpr(json!([1.0]), json!([0.2])), Undecided);
    }

    #[test]
    fn the_motion_prf_is_judged_by_the_share_of_the_untouched_faces_distance_it_closes() {
        let prf = |motion: Value| {
            let summary = json!({ "prf": {
                "goal_state_distance": { "happiness": {
                    "neutral": 2.0, "motion": 0.0, "standard": 0.0 } },
                "goal_state_distance_seeds": { "happiness": { "motion_per_seed": motion } } } });
            verdict_of(&summary, "happiness: the motion PRF")
        };
        // Closing 90% of 2.0 leaves 0.2; 50% leaves 1.0; 0.75 is the line.
        assert_eq!(prf(json!([0.2, 0.21, 0.19, 0.2, 0.2])), Holds);
        assert_eq!(prf(json!([1.0, 1.1, 0.9, 1.0, 1.0])), DoesNotHold);
        assert_eq!(prf(json!([0.0, 1.0, 0.0, 1.0, 0.5])), Undecided);
        // A standard distance of 0 no longer makes the claim unreachable.
        assert_eq!(prf(json!([0.0, 0.0, 0.0, 0.0, 0.0])), Holds);
    }

    #[test]
    fn a_cdpr_learns_as_well_only_when_its_seeds_end_near_the_standard_rewards() {
        let cdpr = |handshape: Value| {
            let summary = json!({ "cdpr": { "rl": {
                "handshape": { "success_per_seed": handshape },
                "standard": { "success_per_seed": [1.0, 1.0, 1.0, 1.0, 1.0] } } } });
            verdict_of(&summary, "DQN with the handshape")
        };
        assert_eq!(cdpr(json!([1.0, 1.0, 1.0, 1.0, 1.0])), Holds);
        assert_eq!(cdpr(json!([0.5, 0.0, 0.5, 0.5, 0.0])), DoesNotHold);
        assert_eq!(cdpr(json!([1.0, 0.5, 1.0, 0.0, 1.0])), Undecided);
        // One seed a goal decides nothing.
        assert_eq!(cdpr(json!([1.0])), Undecided);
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
