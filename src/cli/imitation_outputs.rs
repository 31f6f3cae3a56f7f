//! The outputs `pgs ilpo` and `pgs bco` share: a learning curve against the demonstrations'
//! return, as `metrics.csv`, `summary.json` and `learning_curve.png`.

use perceptual_goals::Result;
use perceptual_goals::data::Demonstrations;
use perceptual_goals::figures::plot::{Curve, Reference, learning_curves};
use perceptual_goals::io::run_output::{RunDir, Summary};
use perceptual_goals::rl::evaluation::CurvePoint;
use serde_json::json;
use std::time::Instant;

/// One observation-only imitation run, finished.
pub struct ImitationRun<'a> {
    pub method: &'a str,
    /// Name in figures ("ILPO", "BCO").
    pub label: &'a str,
    pub env: &'a str,
    pub seed: u64,
    pub curve: &'a [CurvePoint],
    pub demos: &'a Demonstrations,
    pub eval_episodes: usize,
    pub started: Instant,
    /// The method's own summary figures.
    pub extra: serde_json::Map<String, serde_json::Value>,
}

impl ImitationRun<'_> {
    /// The first evaluation at which the curve reaches the demonstrations' return.
    pub fn steps_to_demo(&self) -> Option<usize> {
        let demo = self.demos.mean_return()?;
        self.curve
            .iter()
            .find(|p| p.eval_return_mean >= demo)
            .map(|p| p.env_steps)
    }

    /// Writes `metrics.csv`, `summary.json` and `learning_curve.png` into `out`, and prints the
    /// final return.
    pub fn write(mut self, out: &RunDir) -> Result<()> {
        let rows: Vec<Vec<Option<f64>>> = self
            .curve
            .iter()
            .map(|p| {
                vec![
                    Some(p.env_steps as f64),
                    Some(p.eval_return_mean),
                    Some(p.eval_return_std),
                ]
            })
            .collect();
        out.write_metrics(&["env_steps", "eval_return_mean", "eval_return_std"], &rows)?;
        let last = self.curve.last().expect("a run evaluates at least once");
        let demo_return = self.demos.mean_return();
        self.extra
            .insert("demo_return_mean".into(), json!(demo_return));
        self.extra
            .insert("steps_to_demo".into(), json!(self.steps_to_demo()));
        out.write_summary(&Summary {
            method: self.method.into(),
            env: self.env.into(),
            seed: self.seed,
            env_steps: last.env_steps,
            demo_transitions: self.demos.transitions(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            eval_return_mean: Some(last.eval_return_mean),
            eval_return_std: Some(last.eval_return_std),
            eval_episodes: self.eval_episodes,
            extra: self.extra.clone(),
        })?;
        let curve = Curve {
            label: self.label.into(),
            points: self
                .curve
                .iter()
                .map(|p| (p.env_steps as f64, p.eval_return_mean, p.eval_return_std))
                .collect(),
        };
        let references: Vec<Reference> = demo_return
            .map(|value| Reference {
                label: "demonstrations".into(),
                value,
            })
            .into_iter()
            .collect();
        learning_curves(
            &out.path("learning_curve.png"),
            &format!("{} on {}", self.label, self.env),
            "environment steps",
            "greedy return (mean ± std)",
            &[curve],
            &references,
        )?;
        println!("{}", self.final_line(last));
        Ok(())
    }

    /// The run's last return, beside the demonstrations' and when it first reached theirs.
    fn final_line(&self, last: &CurvePoint) -> String {
        let demonstrations = match (self.demos.mean_return(), self.steps_to_demo()) {
            (None, _) => "the demonstrations' return is unknown".to_string(),
            (Some(demo), None) => format!("demonstrations: {demo:.2}, not reached"),
            (Some(demo), Some(steps)) => {
                format!("demonstrations: {demo:.2}, first reached after {steps} env steps")
            }
        };
        format!(
            "{} greedy return {:.2} ± {:.2} after {} env steps ({demonstrations})",
            self.label, last.eval_return_mean, last.eval_return_std, last.env_steps,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals::data::Episode;
    use perceptual_goals::envs::Observation;

    fn demos(episode_return: Option<f64>) -> Demonstrations {
        let episode = Episode {
            observations: vec![Observation::Vector(vec![0.0]); 3],
            actions: None,
            episode_return,
        };
        Demonstrations::new(vec![episode], None, &|_| "demos".into()).unwrap()
    }

    fn final_line(demos: &Demonstrations, returns: &[f64]) -> String {
        let curve: Vec<_> = returns
            .iter()
            .enumerate()
            .map(|(i, &r)| CurvePoint {
                env_steps: 100 * (i + 1),
                eval_return_mean: r,
                eval_return_std: 0.0,
            })
            .collect();
        let run = ImitationRun {
            method: "ilpo",
            label: "ILPO",
            env: "cartpole",
            seed: 0,
            curve: &curve,
            demos,
            eval_episodes: 1,
            started: Instant::now(),
            extra: serde_json::Map::new(),
        };
        run.final_line(curve.last().unwrap())
    }

    #[test]
    fn the_final_line_says_whether_and_when_the_demonstrations_were_reached() {
        assert_eq!(
            final_line(&demos(Some(20.0)), &[10.0, 25.0, 15.0]),
            "ILPO greedy return 15.00 ± 0.00 after 300 env steps \
             (demonstrations: 20.00, first reached after 200 env steps)"
        );
        assert_eq!(
            final_line(&demos(Some(20.0)), &[10.0]),
            "ILPO greedy return 10.00 ± 0.00 after 100 env steps \
             (demonstrations: 20.00, not reached)"
        );
        assert_eq!(
            final_line(&demos(None), &[10.0]),
            "ILPO greedy return 10.00 ± 0.00 after 100 env steps \
             (the demonstrations' return is unknown)"
        );
    }
}
