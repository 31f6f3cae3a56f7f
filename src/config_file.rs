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
    let overrides = path.map(read_table).transpose()?;
    overridden(defaults, overrides, path)
}

/// `defaults` with the keys of table `[section]` of the TOML file at `path` laid over it, for
/// files that configure several things at once (`[ilpo]`, `[pvo]`, ...). A missing section
/// keeps the defaults; a top-level key that is not in `sections` is an error.
pub fn with_section_overrides<T: Serialize + DeserializeOwned>(
    defaults: &T,
    path: &Path,
    section: &str,
    sections: &[&str],
) -> Result<T> {
    let mut file = read_table(path)?;
    if let Some(unknown) = file.keys().find(|key| !sections.contains(&key.as_str())) {
        return Err(Error::data(
            path,
            format!(
                "unknown section [{unknown}]; expected one of {}",
                sections.join(", ")
            ),
        ));
    }
    let overrides = match file.remove(section) {
        None => None,
        Some(toml::Value::Table(table)) => Some(table),
        Some(_) => return Err(Error::data(path, format!("[{section}] must be a table"))),
    };
    overridden(defaults, overrides, Some(path))
}

fn read_table(path: &Path) -> Result<toml::Table> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    text.parse()
        .map_err(|e| Error::data(path, format!("not valid TOML: {e}")))
}

fn overridden<T: Serialize + DeserializeOwned>(
    defaults: &T,
    overrides: Option<toml::Table>,
    path: Option<&Path>,
) -> Result<T> {
    let mut merged = toml::Value::try_from(defaults).map_err(|e| Error::Config(e.to_string()))?;
    if let Some(overrides) = overrides {
        merge(&mut merged, toml::Value::Table(overrides));
    }
    deserialize(merged, path.unwrap_or(Path::new("defaults")))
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
    fn a_section_overrides_its_own_keys_and_unknown_sections_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.toml");
        let defaults = DqnConfig::for_env("cartpole");
        let sections = ["cartpole", "acrobot"];
        std::fs::write(&path, "[cartpole]\ngamma = 0.9\n[acrobot]\ngamma = 0.5\n").unwrap();
        let config = with_section_overrides(&defaults, &path, "cartpole", &sections).unwrap();
        assert_eq!(config.gamma, 0.9);
        assert_eq!(config.batch_size, defaults.batch_size);
        let untouched = with_section_overrides(
            &defaults,
            &path,
            "pendulum",
            &["cartpole", "acrobot", "pendulum"],
        );
        assert_eq!(untouched.unwrap().gamma, defaults.gamma);

        std::fs::write(&path, "[cartpol]\ngamma = 0.9\n").unwrap();
        let err = with_section_overrides(&defaults, &path, "cartpole", &sections)
            .unwrap_err()
            .to_string();
        assert!(err.contains("c.toml") && err.contains("[cartpol]"), "{err}");
        std::fs::write(&path, "cartpole = 3\n").unwrap();
        let err = with_section_overrides(&defaults, &path, "cartpole", &sections)
            .unwrap_err()
            .to_string();
        assert!(err.contains("must be a table"), "{err}");
    }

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
