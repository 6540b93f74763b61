use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::error::SpecError;

/// Reads a TOML file into a table, so that overrides can be applied before it is typed.
pub fn read_table(path: &Path) -> Result<toml::Table, SpecError> {
    let text = std::fs::read_to_string(path).map_err(|source| SpecError::Read {
        path: path.to_owned(),
        source,
    })?;
    text.parse::<toml::Table>().map_err(|e| SpecError::Parse {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Types a table read from `path`; unknown fields, missing fields and wrong types are errors
/// that name the field.
pub fn from_table<T: DeserializeOwned>(path: &Path, table: toml::Table) -> Result<T, SpecError> {
    T::deserialize(table).map_err(|e| SpecError::Parse {
        path: path.to_owned(),
        message: e.to_string().trim_end().to_owned(),
    })
}

/// Sets `key` (dotted, e.g. `driver.speed.target_kmh`) to `value` in `table`. The value is parsed
/// as a TOML value (`250`, `1.5`, `true`, `"text"`, `[1, 2]`); a bare word that is not TOML is
/// taken as a string. Intermediate tables are created when missing; a key that crosses a
/// non-table value is an error.
pub fn set_override(table: &mut toml::Table, key: &str, value: &str) -> Result<(), SpecError> {
    let assignment = format!("{key}={value}");
    let parsed = parse_value(value);
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(SpecError::Override {
            assignment,
            rule: "the key has an empty part".into(),
        });
    }
    let (last, parents) = parts.split_last().expect("split yields at least one part");
    let mut current = table;
    for (depth, part) in parents.iter().enumerate() {
        let entry = current
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        current = match entry {
            toml::Value::Table(t) => t,
            _ => {
                return Err(SpecError::Override {
                    assignment,
                    rule: format!("`{}` is a value, not a table", parts[..=depth].join(".")),
                });
            }
        };
    }
    current.insert((*last).to_owned(), parsed);
    Ok(())
}

fn parse_value(text: &str) -> toml::Value {
    let wrapped = format!("v = {text}");
    match wrapped.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("the key was just written"),
        Err(_) => toml::Value::String(text.to_owned()),
    }
}

/// Resolves `relative` against the directory of the file `base` (paths inside a file are
/// relative to that file, so a scenario can be run from anywhere).
pub fn resolve(base: &Path, relative: &Path) -> PathBuf {
    if relative.is_absolute() {
        relative.to_owned()
    } else {
        base.parent()
            .unwrap_or_else(|| Path::new("."))
            .join(relative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_parse_values_and_create_tables() {
        let mut table: toml::Table = "a = 1\n[b]\nc = 2\n".parse().unwrap();
        set_override(&mut table, "b.c", "3.5").unwrap();
        set_override(&mut table, "b.d.e", "true").unwrap();
        set_override(&mut table, "name", "hello").unwrap();
        assert_eq!(table["b"]["c"].as_float(), Some(3.5));
        assert_eq!(table["b"]["d"]["e"].as_bool(), Some(true));
        assert_eq!(table["name"].as_str(), Some("hello"));
        let err = set_override(&mut table, "a.x", "1").unwrap_err();
        assert!(err.to_string().contains("`a` is a value"), "{err}");
    }

    #[test]
    fn relative_paths_follow_the_file() {
        let p = resolve(
            Path::new("scenarios/x.toml"),
            Path::new("../vehicles/sedan.toml"),
        );
        assert_eq!(p, Path::new("scenarios/../vehicles/sedan.toml"));
        assert_eq!(
            resolve(Path::new("x.toml"), Path::new("/abs")),
            Path::new("/abs")
        );
    }
}
