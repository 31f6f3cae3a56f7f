//! A trained value network on disk: its configuration as JSON beside its parameters, so
//! `pgs pvo rl` or a user's code can rebuild and reload it.

use crate::io::atomic::write_json;
use crate::io::module_file::{load_module, save_module};
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_models::{ValueNetwork, ValueNetworkConfig};
use std::path::Path;

const CONFIG_FILE: &str = "value_network.json";
const PARAMETERS_FILE: &str = "value_network.bpk";

/// Writes `network` into `dir` (created if missing), each file atomically.
pub fn save_value_network(network: &ValueNetwork, dir: &Path) -> Result<()> {
    write_json(&dir.join(CONFIG_FILE), network.config())?;
    save_module(network, &dir.join(PARAMETERS_FILE))
}

/// Rebuilds the network saved in `dir` on `device`.
pub fn load_value_network(dir: &Path, device: &Device) -> Result<ValueNetwork> {
    let path = dir.join(CONFIG_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let config: ValueNetworkConfig = serde_json::from_str(&text)
        .map_err(|e| Error::data(&path, format!("not a value-network configuration: {e}")))?;
    let network = config.try_init(device).map_err(|e| Error::data(&path, e))?;
    load_module(network, &dir.join(PARAMETERS_FILE))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saved_network_reloads_with_the_same_values() {
        let device = crate::device::ndarray();
        let convolutional = ValueNetworkConfig::new(3, 9, 9)
            .with_filters([4, 4, 4, 4, 4])
            .with_value_offset(0.7)
            .with_value_scale(0.1);
        let planner = convolutional
            .clone()
            .with_planner(Some(perceptual_goals_models::ValuePlannerConfig::new()));
        let images =
            Tensor::<4>::random([2, 3, 9, 9], burn::tensor::Distribution::Default, &device);
        let dir = tempfile::tempdir().unwrap();
        for config in [convolutional, planner] {
            let network = config.try_init(&device).unwrap();
            let before: Vec<f32> = network.forward(images.clone()).into_data().iter().collect();
            save_value_network(&network, dir.path()).unwrap();
            let loaded = load_value_network(dir.path(), &device).unwrap();
            assert_eq!(loaded.planner().is_some(), config.planner.is_some());
            let after: Vec<f32> = loaded.forward(images.clone()).into_data().iter().collect();
            assert_eq!(before, after);
        }

        std::fs::write(dir.path().join(CONFIG_FILE), "{}").unwrap();
        let error = load_value_network(dir.path(), &device)
            .unwrap_err()
            .to_string();
        assert!(error.contains(CONFIG_FILE), "{error}");
    }
}
