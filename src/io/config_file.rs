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
