//! The dissertation's claims, each checked against a reproduction's summary: the table that
//! opens the report and the `claims` list of `summary.json`.
//!
//! A comparison holds only when its 95% interval over seeds says so
//! ([`statistics`](crate::stats::statistics)): a claim whose interval straddles the line, or that rests
//! on one seed, is undecided, however its means compare.

use super::Report;
use crate::stats::statistics::{Interval, difference_interval, mean_interval};
use serde::Serialize;
use serde_json::Value;

/// One claim of the dissertation and what this reproduction measured for it.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// The experiment (`ilpo`, `pvo`, ...) whose summary holds the figures.
    pub experiment: &'static str,
    pub claim: String,
    /// What the dissertation reports, with its figure.
    pub dissertation: &'static str,
    /// Our figures, as the summary has them, with the interval the verdict rests on.
    pub measured: String,
    /// `None` when undecided: the interval straddles the line, there are too few seeds, or a
    /// figure it needs was not reached or not run.
    pub holds: Option<bool>,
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
fn better(a: Option<Vec<f64>>, b: Option<Vec<f64>>) -> (Option<Interval>, Option<bool>) {
    let difference = a.zip(b).and_then(|(a, b)| difference_interval(&a, &b));
    (difference, difference.and_then(|d| d.above(0.0)))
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
            claims.push(Claim {
                experiment: "ilpo",
                claim: format!(
                    "{env}, {regime} demonstrations: ILPO's mean return over t = 100..1000 \
                     reaches the expert's (within 5)"
                ),
                dissertation: "as good as the expert within about 100 env steps (Fig. 26)",
                measured: format!(
                    "{} against the expert's {} (demonstrations {})",
                    shown_interval(level, 1),
                    shown(expert, 1),
                    shown(demo, 1)
                ),
                holds: level.zip(line).and_then(|(l, line)| l.at_least(line)),
            });
            let (difference, holds) = better(
                seeds(summary, &key("ilpo_per_seed")),
                seeds(summary, &key("bco_per_seed")),
            );
            claims.push(Claim {
                experiment: "ilpo",
                claim: format!("{env}, {regime} demonstrations: ILPO above BCO at 1000 env steps"),
                dissertation: "ILPO performs better than BCO (Fig. 26)",
                measured: format!(
                    "{} against {}; difference {}",
                    shown(figure(summary, &key("ilpo")), 1),
                    shown(figure(summary, &key("bco")), 1),
                    shown_interval(difference, 1)
                ),
                holds,
            });
        }
    }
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
        claims.push(Claim {
            experiment: "pvo",
            claim: format!("values follow progress on {what} (Spearman >= {threshold})"),
            dissertation,
            measured: format!("value_spearman {}", shown_interval(interval, 3)),
            holds: interval.and_then(|i| i.at_least(threshold)),
        });
    }
    let steps = |method: &str| figure(summary, &format!("pvo.rl.{method}.steps_to_90"));
    let sparse_steps = steps("sparse");
    for method in ["value", "shaping"] {
        let (difference, holds) = better(
            seeds(summary, &format!("pvo.rl.{method}.final_return_per_seed")),
            seeds(summary, "pvo.rl.sparse.final_return_per_seed"),
        );
        claims.push(Claim {
            experiment: "pvo",
            claim: format!("DQN with PVO {method} ends above sparse DQN on unseen mazes"),
            dissertation: "both PVO methods learn much faster than standard RL (Fig. 23)",
            measured: format!(
                "return difference {}; 90% success at {} env steps, sparse {}",
                shown_interval(difference, 1),
                shown(steps(method), 0),
                shown(sparse_steps, 0)
            ),
            holds,
        });
    }
    let (difference, holds) = better(
        seeds(summary, "pvo.rl_suboptimal.shaping.final_return_per_seed"),
        seeds(summary, "pvo.rl_suboptimal.sparse.final_return_per_seed"),
    );
    claims.push(Claim {
        experiment: "pvo",
        claim: "shaping from a sub-optimal expert's values ends above sparse DQN".into(),
        dissertation: "PVO still helps when the demonstrations are sub-optimal (ch. 6.4)",
        measured: format!("return difference {}", shown_interval(difference, 1)),
        holds,
    });
}

fn prf_claims(summary: &Value, claims: &mut Vec<Claim>) {
    let per_seed = |expression: &str, reward: &str| {
        seeds(
            summary,
            &format!("prf.goal_state_distance_seeds.{expression}.{reward}_per_seed"),
        )
    };
    let scaled = |values: Option<Vec<f64>>, by: f64| {
        values.map(|v| v.into_iter().map(|x| x * by).collect::<Vec<_>>())
    };
    // Distances: smaller is better, so "a within 1.5 b" is `1.5 b - a >= 0`.
    let within = |a: Option<Vec<f64>>, b: Option<Vec<f64>>| {
        let slack = scaled(b, 1.5)
            .zip(a)
            .and_then(|(b, a)| difference_interval(&b, &a));
        (slack, slack.and_then(|s| s.at_least(0.0)))
    };
    let (slack, holds) = within(
        per_seed("happiness", "motion"),
        per_seed("happiness", "standard"),
    );
    claims.push(Claim {
        experiment: "prf",
        claim: "happiness: the motion PRF's face within 1.5x the standard reward's distance".into(),
        dissertation: "the motion PRF learns the smile (Fig. 10)",
        measured: format!(
            "{} against {}; 1.5 x standard minus motion {}",
            shown(
                figure(summary, "prf.goal_state_distance.happiness.motion"),
                3
            ),
            shown(
                figure(summary, "prf.goal_state_distance.happiness.standard"),
                3
            ),
            shown_interval(slack, 3)
        ),
        holds,
    });
    let (difference, holds) = better(
        per_seed("happiness", "face"),
        per_seed("happiness", "motion"),
    );
    claims.push(Claim {
        experiment: "prf",
        claim: "happiness: the face PRF ends farther from the goal than the motion PRF".into(),
        dissertation: "the face PRF does not learn the smile (Fig. 10)",
        measured: format!("distance difference {}", shown_interval(difference, 3)),
        holds,
    });
    let (difference, holds) = better(
        per_seed("surprise", "motion"),
        scaled(per_seed("surprise", "standard"), 1.5),
    );
    claims.push(Claim {
        experiment: "prf",
        claim: "surprise: the motion PRF ends beyond 1.5x the standard reward's distance".into(),
        dissertation: "both PRFs learn the wrong surprise face (Fig. 11)",
        measured: format!(
            "motion minus 1.5 x standard {}",
            shown_interval(difference, 3)
        ),
        holds,
    });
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
        let (difference, holds) = better(cdpr.clone(), ifo.clone());
        let over_seeds = |values: Option<Vec<f64>>| values.and_then(|v| mean_interval(&v));
        claims.push(Claim {
            experiment: "cdpr",
            claim: format!(
                "{domain} goals: the CDPR rewards the goal's room on unseen mazes better than IFO"
            ),
            dissertation: "CDPRs are highest in the goal room; IFO's are not (Fig. 16)",
            measured: format!(
                "room_accuracy {} against {}; difference {}",
                shown_interval(over_seeds(cdpr), 3),
                shown_interval(over_seeds(ifo), 3),
                shown_interval(difference, 3)
            ),
            holds,
        });
        let success = |reward: &str| figure(summary, &format!("cdpr.rl.{reward}.success"));
        let per_seed = |reward: &str| seeds(summary, &format!("cdpr.rl.{reward}.success_per_seed"));
        let difference = per_seed(domain)
            .zip(per_seed("standard"))
            .and_then(|(cdpr, standard)| difference_interval(&cdpr, &standard));
        claims.push(Claim {
            experiment: "cdpr",
            claim: format!(
                "DQN with the {domain} CDPR solves the goals the standard reward does (success \
                 within {CDPR_SUCCESS_MARGIN} of it)"
            ),
            dissertation: "CDPRs learn as well as the standard reward (Fig. 17)",
            measured: format!(
                "success {} against {}; difference {}",
                shown(success(domain), 2),
                shown(success("standard"), 2),
                shown_interval(difference, 2)
            ),
            holds: difference.and_then(|d| d.at_least(-CDPR_SUCCESS_MARGIN)),
        });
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
        let (difference, holds) = better(per_seed("ilpo"), per_seed("bco"));
        claims.push(Claim {
            experiment: "platformer",
            claim: format!("{level} level: image ILPO collects the coin more often than BCO"),
            dissertation: "ILPO below the expert but well above BCO (Fig. 29)",
            measured: format!(
                "success {} against {}; difference {}",
                shown(
                    figure(summary, &format!("platformer.ilpo.{level}.success")),
                    2
                ),
                shown(
                    figure(summary, &format!("platformer.bco.{level}.success")),
                    2
                ),
                shown_interval(difference, 2)
            ),
            holds,
        });
    }
    let (difference, holds) = better(
        seeds(summary, "platformer.pvo.shaping.final_return_per_seed"),
        seeds(summary, "platformer.pvo.sparse.final_return_per_seed"),
    );
    claims.push(Claim {
        experiment: "platformer",
        claim: "DQN with PVO shaping ends above sparse DQN on unseen levels".into(),
        dissertation: "PVO learns faster than standard RL on CoinRun (Fig. 23)",
        measured: format!("return difference {}", shown_interval(difference, 1)),
        holds,
    });
}

/// The report's opening table: each claim, the dissertation's figure, ours, and whether it
/// holds here.
pub fn write_claims(claims: &[Claim], report: &mut Report) {
    let rows: Vec<Vec<String>> = claims
        .iter()
        .map(|c| {
            vec![
                c.experiment.to_string(),
                c.claim.clone(),
                c.dissertation.to_string(),
                c.measured.clone(),
                match c.holds {
                    Some(true) => "holds".into(),
                    Some(false) => "**does not hold**".into(),
                    None => "undecided".into(),
                },
            ]
        })
        .collect();
    report.paragraph(
        "Figures in brackets are 95% bootstrap intervals over seeds; a claim holds or fails only \
         when its interval is on one side of the line, and is undecided otherwise (or when it \
         rests on a single seed or training).",
    );
    report.table(
        &["experiment", "claim", "dissertation", "here", "verdict"],
        &rows,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_comparison_holds_only_when_its_interval_clears_zero() {
        let summary = json!({
            "platformer": {
                "ilpo": {
                    "easy": { "success": 0.8, "success_per_seed": [0.8, 0.9, 0.7, 0.8] },
                    "hard": { "success": 0.45, "success_per_seed": [0.0, 0.9] },
                },
                "bco": {
                    "easy": { "success": 0.1, "success_per_seed": [0.1, 0.0, 0.2, 0.1] },
                    "hard": { "success": 0.1, "success_per_seed": [0.2, 0.0] },
                },
                "pvo": {
                    "shaping": { "final_return_per_seed": [0.0, 0.0, 0.0] },
                    "sparse": { "final_return_per_seed": [10.0, 9.0, 10.0] },
                },
            }
        });
        let claims = check_claims(&summary);
        let holds: Vec<Option<bool>> = claims.iter().map(|c| c.holds).collect();
        // Easy: clearly above; hard: two seeds that straddle; PVO: clearly below.
        assert_eq!(holds, vec![Some(true), None, Some(false)]);
        assert!(claims[0].measured.contains("4 seeds"), "{:?}", claims[0]);

        let mut report = Report::default();
        write_claims(&claims, &mut report);
        let text = report.text();
        assert!(
            text.contains("**does not hold**") && text.contains("undecided"),
            "{text}"
        );
    }

    #[test]
    fn missing_figures_and_single_trainings_leave_a_claim_undecided() {
        let summary = json!({
            "platformer": { "ilpo": { "easy": { "success": null } } },
            "cdpr": { "room_accuracy_seeds": { "handshape": {
                "cdpr_per_seed": [1.0], "ifo_per_seed": [0.2] } } },
        });
        let claims = check_claims(&summary);
        assert!(claims.iter().all(|c| c.holds.is_none()), "{claims:?}");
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
    fn a_value_claim_holds_only_when_its_seeds_clear_the_threshold() {
        let pvo = |rhos: Value| {
            let summary = json!({ "pvo": { "value_spearman_seeds": {
                "empty": { "value_spearman_per_seed": rhos } } } });
            check_claims(&summary)
                .iter()
                .find(|c| c.claim.contains("empty mazes"))
                .unwrap()
                .holds
        };
        assert_eq!(pvo(json!([0.95, 0.96, 0.97, 0.95, 0.96])), Some(true));
        assert_eq!(pvo(json!([0.5, 0.6, 0.55, 0.5, 0.6])), Some(false));
        assert_eq!(pvo(json!([0.99, 0.6, 0.99, 0.7, 0.99])), None);
        assert_eq!(pvo(json!([0.99])), None);
    }

    #[test]
    fn a_cdpr_rewards_the_goal_room_better_than_ifo_only_when_its_trainings_say_so() {
        let cdpr = |cdpr: Value, ifo: Value| {
            let summary = json!({ "cdpr": { "room_accuracy_seeds": {
                "speech": { "cdpr_per_seed": cdpr, "ifo_per_seed": ifo } } } });
            check_claims(&summary)
                .iter()
                .find(|c| c.claim.starts_with("speech goals"))
                .unwrap()
                .holds
        };
        let five = |x: f64| json!([x, x + 0.01, x - 0.01, x, x + 0.02]);
        assert_eq!(cdpr(five(0.95), five(0.25)), Some(true));
        assert_eq!(cdpr(five(0.2), five(0.9)), Some(false));
        assert_eq!(cdpr(json!([1.0, 0.1, 1.0, 0.1, 0.9]), five(0.5)), None);
        assert_eq!(cdpr(json!([1.0]), json!([0.2])), None);
    }

    #[test]
    fn the_motion_prf_is_within_1_5_times_the_standard_even_when_both_are_zero() {
        let prf = |motion: Value, standard: Value| {
            let summary = json!({ "prf": { "goal_state_distance_seeds": {
                "happiness": { "motion_per_seed": motion, "standard_per_seed": standard } } } });
            check_claims(&summary)[0].holds
        };
        assert_eq!(prf(json!([0.0, 0.0]), json!([0.0, 0.0])), Some(true));
        assert_eq!(prf(json!([1.0, 1.1]), json!([0.0, 0.0])), Some(false));
        assert_eq!(prf(json!([0.0, 1.0]), json!([0.0, 0.0])), None);
    }

    #[test]
    fn a_cdpr_learns_as_well_only_when_its_seeds_end_near_the_standard_rewards() {
        let cdpr = |handshape: Value| {
            let summary = json!({ "cdpr": { "rl": {
                "handshape": { "success_per_seed": handshape },
                "standard": { "success_per_seed": [1.0, 1.0, 1.0, 1.0, 1.0] } } } });
            check_claims(&summary)
                .iter()
                .find(|c| c.claim.contains("DQN with the handshape"))
                .unwrap()
                .holds
        };
        assert_eq!(cdpr(json!([1.0, 1.0, 1.0, 1.0, 1.0])), Some(true));
        assert_eq!(cdpr(json!([0.5, 0.0, 0.5, 0.5, 0.0])), Some(false));
        assert_eq!(cdpr(json!([1.0, 0.5, 1.0, 0.0, 1.0])), None);
        // One seed a goal decides nothing.
        assert_eq!(cdpr(json!([1.0])), None);
    }
}
