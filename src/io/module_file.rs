//! Saving and loading burn modules as burnpack files, atomically and with errors that name the file.

use crate::io::atomic::write_atomic;
use crate::{Error, Result};
use burn::prelude::*;
use burn::store::ModuleRecord;
use burn::tensor::Bytes;
use std::path::Path;

/// Writes `module`'s parameters to `path` (burnpack), replacing any old file atomically.
pub fn save_module<M: Module>(module: &M, path: &Path) -> Result<()> {
    let bytes = module
        .clone()
        .into_record()
        .into_bytes()
        .map_err(|e| Error::data(path, format!("cannot serialise the model: {e}")))?;
    write_atomic(path, &bytes)
}

/// Loads parameters from `path` into `module` (built with the same config), keeping its device.
pub fn load_module<M: Module>(module: M, path: &Path) -> Result<M> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let record = ModuleRecord::from_bytes(Bytes::from_bytes_vec(bytes))
        .map_err(|e| Error::data(path, format!("not a valid model checkpoint: {e}")))?;
    module
        .try_load_record(record)
        .map_err(|e| Error::data(path, format!("checkpoint does not fit this model: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_models::MlpQNetworkConfig;

    #[test]
    fn round_trips_and_names_bad_files() {
        let device = crate::device::ndarray();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("q.bpk");
        let config = MlpQNetworkConfig::new(4, 2).with_hidden(vec![8]);
        let net = config.init(&device);
        save_module(&net, &path).unwrap();
        let loaded = load_module(config.init(&device), &path).unwrap();
        let x = Tensor::<2>::ones([1, 4], &device);
        let diff = (net.forward(x.clone()) - loaded.forward(x)).abs().max();
        assert_eq!(diff.into_scalar::<f32>(), 0.0);

        std::fs::write(&path, b"garbage").unwrap();
        let err = load_module(config.init(&device), &path)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("q.bpk") && err.contains("not a valid model checkpoint"),
            "{err}"
        );
        let wrong = MlpQNetworkConfig::new(4, 2)
            .with_hidden(vec![16])
            .init(&device);
        save_module(&net, &path).unwrap();
        assert!(load_module(wrong, &path).is_err());
    }
}
