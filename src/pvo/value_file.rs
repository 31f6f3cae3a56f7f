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
    use burn::tensor::Distribution;
    use perceptual_goals_models::{ObservationBatch, ValueMlpConfig};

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
        let mlp = ValueNetworkConfig::for_vectors(ValueMlpConfig::new(6).with_hidden(vec![5, 7]))
            .with_value_offset(0.7)
            .with_value_scale(0.1);
        let images =
            ObservationBatch::Image(Tensor::random([2, 3, 9, 9], Distribution::Default, &device));
        let vectors =
            ObservationBatch::Vector(Tensor::random([2, 6], Distribution::Default, &device));
        let dir = tempfile::tempdir().unwrap();
        for (config, observations) in [
            (convolutional, images.clone()),
            (planner.clone(), images),
            (mlp.clone(), vectors),
        ] {
            let network = config.try_init(&device).unwrap();
            let values = |network: &ValueNetwork| -> Vec<f32> {
                let values = network.forward_observations(observations.clone());
                values.into_data().iter().collect()
            };
            let before = values(&network);
            save_value_network(&network, dir.path()).unwrap();
            let loaded = load_value_network(dir.path(), &device).unwrap();
            assert_eq!(loaded.planner().is_some(), config.planner.is_some());
            assert_eq!(
                loaded.vector_dim(),
                config.mlp.as_ref().map(|m| m.input_dim)
            );
            assert_eq!(before, values(&loaded));
        }

        // The parameters of one kind of network do not load into another.
        let planner_dir = tempfile::tempdir().unwrap();
        save_value_network(&planner.try_init(&device).unwrap(), planner_dir.path()).unwrap();
        std::fs::copy(
            dir.path().join(CONFIG_FILE),
            planner_dir.path().join(CONFIG_FILE),
        )
        .unwrap();
        assert!(load_value_network(planner_dir.path(), &device).is_err());

        std::fs::write(dir.path().join(CONFIG_FILE), "{}").unwrap();
        let error = load_value_network(dir.path(), &device)
            .unwrap_err()
            .to_string();
        assert!(error.contains(CONFIG_FILE), "{error}");
    }

    #[test]
    fn a_configuration_saved_before_vector_networks_loads_as_an_image_network() {
        let saved = r#"{"channels":3,"height":9,"width":9,"filters":[4,4,4,4,4],
            "kernels":[16,8,4,2,1],"hidden":32,"negative_slope":0.2,"value_offset":0.0,
            "value_scale":1.0,"planner":null}"#;
        let config: ValueNetworkConfig = serde_json::from_str(saved).unwrap();
        assert_eq!(config.mlp, None);
    }
}
