//! A trained policy on disk: `model.bpk` (weights) beside `model.json` (what network it is), so
//! `pgs eval` and `pgs demos` can rebuild it without being told the architecture.

use burn::prelude::*;
use perceptual_goals::dqn::NetworkConfig;
use perceptual_goals::io::atomic::write_json;
use perceptual_goals::io::module_file::{load_module, save_module};
use perceptual_goals::rl::policy::{Greedy, Policy};
use perceptual_goals::{Error, Result};
use perceptual_goals_envs::EnvSpec;
use perceptual_goals_models::{BcPolicy, BcPolicyConfig, QNetwork};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What kind of network `model.bpk` holds, and for which environment.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PolicyDescription {
    /// A Q-network, acting greedily on its values.
    Dqn {
        spec: EnvSpec,
        network: NetworkConfig,
    },
    /// A behavioural-cloning policy, acting on its most likely action.
    Bc { spec: EnvSpec },
}

impl PolicyDescription {
    pub fn spec(&self) -> &EnvSpec {
        match self {
            PolicyDescription::Dqn { spec, .. } | PolicyDescription::Bc { spec } => spec,
        }
    }
}

/// Either network a saved policy can hold.
pub enum PolicyNetwork<'a> {
    Dqn(&'a QNetwork),
    Bc(&'a BcPolicy),
}

/// Writes `model.bpk` and `model.json` into `dir`.
pub fn save_policy(
    dir: &Path,
    description: &PolicyDescription,
    network: PolicyNetwork<'_>,
) -> Result<()> {
    let weights = dir.join("model.bpk");
    match network {
        PolicyNetwork::Dqn(net) => save_module(net, &weights)?,
        PolicyNetwork::Bc(net) => save_module(net, &weights)?,
    }
    write_json(&dir.join("model.json"), description)
}

/// Resolves a run directory or a `model.bpk` path to the pair of files, or an error that
/// names the path as given: the description file is an internal name the user never typed.
fn files(path: &Path) -> Result<(PathBuf, PathBuf)> {
    let metadata = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    let dir = if metadata.is_dir() {
        path
    } else {
        path.parent().unwrap_or(Path::new("."))
    };
    let json = dir.join("model.json");
    if !json.is_file() {
        let place = if metadata.is_dir() {
            "in it"
        } else {
            "beside it"
        };
        return Err(Error::data(
            path,
            format!(
                "not a saved policy (no model.json {place}); give the --out directory of a \
                 pgs dqn or pgs bc run"
            ),
        ));
    }
    Ok((json, dir.join("model.bpk")))
}

/// Loads a saved policy as a greedy [`Policy`] on `device`, with its description.
pub fn load_policy(path: &Path, device: &Device) -> Result<(PolicyDescription, Box<dyn Policy>)> {
    let (json, weights) = files(path)?;
    let text = std::fs::read_to_string(&json).map_err(|e| Error::io(&json, e))?;
    let description: PolicyDescription = serde_json::from_str(&text)
        .map_err(|e| Error::data(&json, format!("not a policy description: {e}")))?;
    let spec = description.spec().clone();
    let policy: Box<dyn Policy> = match &description {
        PolicyDescription::Dqn { network, .. } => {
            let fresh = perceptual_goals::dqn::build_network(network, &spec, device)?;
            Box::new(Greedy::new(
                &load_module(fresh, &weights)?,
                spec.observation,
                device,
            ))
        }
        PolicyDescription::Bc { .. } => {
            let perceptual_goals_envs::ObservationSpace::Vector { dim } = spec.observation else {
                return Err(Error::data(&json, "a BC policy needs vector observations"));
            };
            let fresh = BcPolicyConfig::new(dim, spec.num_actions()).init(device);
            Box::new(Greedy::new(
                &load_module(fresh, &weights)?,
                spec.observation,
                device,
            ))
        }
    };
    Ok((description, policy))
}
