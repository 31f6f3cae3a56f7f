//! `--config FILE`: a TOML file whose keys override a method's defaults.

use crate::{Error, Result};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

/// `defaults` with every key of the TOML file at `path` laid over it (tables merge key by key).
/// Unknown keys and wrong types are errors that name the file.
pub fn with_overrides<T: Serialize + DeserializeOwned>(
    defaults: &T,
    path: Option<&Path>,
) -> Result<T> {
    let mut merged = toml::Value::try_from(defaults).map_err(|e| Error::Config(e.to_string()))?;
    let Some(path) = path else {
        return deserialize(merged, Path::new("defaults"));
    };
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let overrides: toml::Table = text
        .parse()
        .map_err(|e| Error::data(path, format!("not valid TOML: {e}")))?;
    merge(&mut merged, toml::Value::Table(overrides));
    deserialize(merged, path)
}

fn deserialize<T: DeserializeOwned>(value: toml::Value, path: &Path) -> Result<T> {
    value.try_into().map_err(|e: toml::de::Error| {
        Error::data(path, format!("invalid configuration: {}", e.message()))
    })
}

/// Lays `over` onto `base`: tables recurse, any other value replaces. A one-key base table that
/// shares no key with `over` is an enum variant (`{ hard = {..} }`) being switched
/// (`[target_update.polyak]`), so it is replaced rather than merged.
fn merge(base: &mut toml::Value, over: toml::Value) {
    match (base, over) {
        (toml::Value::Table(base), toml::Value::Table(over))
            if base.len() != 1 || over.keys().any(|k| base.contains_key(k)) =>
        {
            for (key, value) in over {
                match base.get_mut(&key) {
                    Some(slot) if slot.is_table() && value.is_table() => merge(slot, value),
                    _ => {
                        base.insert(key, value);
                    }
                }
            }
        }
        (base, over) => *base = over,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dqn::{DqnConfig, TargetUpdate};

    #[test]
    fn overrides_keys_and_rejects_typos() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.toml");
        let defaults = DqnConfig::for_env("cartpole");
        std::fs::write(
            &path,
            "learning_rate = 0.01\n[exploration]\nend = 0.2\n[target_update.polyak]\ntau = 0.005\n",
        )
        .unwrap();
        let config = with_overrides(&defaults, Some(&path)).unwrap();
        assert_eq!(config.learning_rate, 0.01);
        assert_eq!(config.exploration.end, 0.2);
        assert_eq!(config.exploration.start, defaults.exploration.start);
        assert_eq!(config.target_update, TargetUpdate::Polyak { tau: 0.005 });
        assert_eq!(config.batch_size, defaults.batch_size);

        std::fs::write(&path, "learning_rat = 0.01\n").unwrap();
        let err = with_overrides(&defaults, Some(&path))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("c.toml") && err.contains("learning_rat"),
            "{err}"
        );
        std::fs::write(&path, "batch_size = \"many\"\n").unwrap();
        assert!(with_overrides(&defaults, Some(&path)).is_err());
    }
}
