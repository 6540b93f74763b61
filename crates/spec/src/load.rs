use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::budget::{
    MAX_FILE_BYTES, MAX_OVERRIDE_KEY_BYTES, MAX_OVERRIDE_KEY_PARTS, MAX_REPORTED_PROBLEMS,
};
use crate::error::SpecError;

/// Reads the text of the file at `path`, at most `max_bytes` of it: a longer file (or a device
/// or pipe that never ends) is an error naming the limit, found after reading `max_bytes + 1`
/// bytes, never more.
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, SpecError> {
    use std::io::Read;
    let read_err = |source| SpecError::Read {
        path: path.to_owned(),
        source,
    };
    let file = std::fs::File::open(path).map_err(read_err)?;
    let mut bytes = Vec::new();
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > max_bytes {
        return Err(SpecError::Parse {
            path: path.to_owned(),
            message: format!(
                "the file is larger than {max_bytes} bytes, the limit for an input file \
                 (MAX_FILE_BYTES)"
            ),
        });
    }
    String::from_utf8(bytes).map_err(|e| SpecError::Parse {
        path: path.to_owned(),
        message: format!("the file is not UTF-8 text: {e}"),
    })
}

/// Reads a TOML file into a table, so that overrides can be applied before it is typed. Files
/// over [`MAX_FILE_BYTES`] are refused.
pub fn read_table(path: &Path) -> Result<toml::Table, SpecError> {
    parse_table(path, &read_text(path, MAX_FILE_BYTES)?)
}

/// Parses the TOML `text` of the file at `path` into a table.
pub fn parse_table(path: &Path, text: &str) -> Result<toml::Table, SpecError> {
    text.parse::<toml::Table>().map_err(|e| SpecError::Parse {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

/// Types a table read from `path`; unknown fields, missing fields and wrong types are errors
/// that name the field. The first problem of [`type_problems`].
pub fn from_table<T: DeserializeOwned>(path: &Path, table: toml::Table) -> Result<T, SpecError> {
    match T::deserialize(table.clone()) {
        Ok(t) => Ok(t),
        Err(e) => Err(type_problems::<T>(path, &table)
            .into_iter()
            .next()
            .unwrap_or_else(|| SpecError::Parse {
                path: path.to_owned(),
                message: e.to_string().trim_end().to_owned(),
            })),
    }
}

/// Sets `key` (dotted, e.g. `driver.speed.target_kmh`) to `value` in `table`. The value is parsed
/// as a TOML value (`250`, `1.5`, `true`, `"text"`, `[1, 2]`); a bare word that is not TOML is
/// taken as a string. Intermediate tables are created when missing; a key that crosses a
/// non-table value is an error.
pub fn set_override(table: &mut toml::Table, key: &str, value: &str) -> Result<(), SpecError> {
    let assignment = format!("{key}={value}");
    if key.len() > MAX_OVERRIDE_KEY_BYTES {
        return Err(SpecError::Override {
            assignment: format!("{}…={value}", truncate(key, 64)),
            rule: format!(
                "the key is {} bytes long; at most {MAX_OVERRIDE_KEY_BYTES} are allowed \
                 (MAX_OVERRIDE_KEY_BYTES)",
                key.len()
            ),
        });
    }
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() > MAX_OVERRIDE_KEY_PARTS {
        return Err(SpecError::Override {
            assignment,
            rule: format!(
                "the key has {} dotted parts; at most {MAX_OVERRIDE_KEY_PARTS} are allowed \
                 (MAX_OVERRIDE_KEY_PARTS)",
                parts.len()
            ),
        });
    }
    let parsed = parse_value(value);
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

/// The first `max_chars` characters of `text`.
fn truncate(text: &str, max_chars: usize) -> &str {
    text.char_indices()
        .nth(max_chars)
        .map_or(text, |(i, _)| &text[..i])
}

/// Every type problem of `table` read as a `T` (from the file at `path`): unknown fields, values
/// of the wrong type, unknown variants, in the order serde meets them, then the first missing
/// field; at most [`MAX_REPORTED_PROBLEMS`]. Serde stops at its first error, so each problem
/// found is repaired in a scratch copy (an unknown field removed, a wrong value replaced by one
/// of the expected type) and the table is typed again. Each message ends with the field, as
/// ``in `road.obstacles[1].height_m` `` (serde names only the enclosing table inside tagged
/// sections; the field is found from the value it quotes).
pub fn type_problems<T: DeserializeOwned>(path: &Path, table: &toml::Table) -> Vec<SpecError> {
    let mut scratch = toml::Value::Table(table.clone());
    let mut problems = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    while problems.len() < MAX_REPORTED_PROBLEMS {
        let toml::Value::Table(current) = &scratch else {
            break;
        };
        let error = match T::deserialize(current.clone()) {
            Ok(_) => break,
            Err(e) => e.to_string(),
        };
        let (text, location) = split_location(error.trim_end());
        let keys: Vec<&str> = location.map_or_else(Vec::new, |l| l.split('.').collect());
        let culprit = find_culprit(&scratch, &keys, text);
        let field = match &culprit {
            Some(p) => display_path(p),
            None => keys.join("."),
        };
        let message = if field.is_empty() {
            text.to_owned()
        } else {
            format!("{text}\nin `{field}`")
        };
        if seen.contains(&message) {
            break;
        }
        seen.push(message.clone());
        problems.push(SpecError::Parse {
            path: path.to_owned(),
            message,
        });
        let repaired = culprit.is_some_and(|p| repair(&mut scratch, &p, text));
        if !repaired {
            break;
        }
    }
    problems
}

/// Splits serde's "TEXT\nin `a.b`" into the text and the dotted location.
fn split_location(message: &str) -> (&str, Option<&str>) {
    match message.rsplit_once("\nin `") {
        Some((text, rest)) => (text, rest.strip_suffix('`')),
        None => (message, None),
    }
}

/// One step of a path into a TOML value.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn display_path(path: &[Step]) -> String {
    let mut out = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// The value a serde message quotes: `string "x"`, ``integer `3` ``, ``floating point `1.5` ``,
/// ``boolean `true` ``, ``unknown variant `x` `` or `invalid length 2`.
fn quoted_value_matches(text: &str, value: &toml::Value) -> bool {
    let between = |s: &str| s.split('`').nth(1).map(str::to_owned);
    let unexpected = text
        .strip_prefix("invalid type: ")
        .or_else(|| text.strip_prefix("invalid value: "))
        .and_then(|t| t.split(", expected").next());
    if let Some(u) = unexpected {
        return match value {
            toml::Value::String(s) => u == format!("string {s:?}"),
            toml::Value::Integer(i) => {
                u.starts_with("integer") && between(u).is_some_and(|q| q == i.to_string())
            }
            toml::Value::Float(f) => {
                u.starts_with("floating point")
                    && between(u)
                        .and_then(|q| q.parse::<f64>().ok())
                        .is_some_and(|q| q == *f || (q.is_nan() && f.is_nan()))
            }
            toml::Value::Boolean(b) => {
                u.starts_with("boolean") && between(u).is_some_and(|q| q == b.to_string())
            }
            toml::Value::Array(_) => u == "sequence",
            toml::Value::Table(_) => u == "map",
            toml::Value::Datetime(_) => false,
        };
    }
    if let Some(rest) = text.strip_prefix("unknown variant ") {
        return matches!(value, toml::Value::String(s) if between(rest).is_some_and(|q| q == *s));
    }
    if let Some(rest) = text.strip_prefix("invalid length ") {
        let n = rest
            .split(',')
            .next()
            .and_then(|n| n.trim().parse::<usize>().ok());
        return matches!(value, toml::Value::Array(a) if Some(a.len()) == n);
    }
    false
}

/// Where the problem `text`, reported at the dotted `keys`, lies in `root`. Serde's location
/// skips array indices and stops at tagged sections, so every element of an array on the way is
/// searched, and below the location the first value that the message quotes is taken.
fn find_culprit(root: &toml::Value, keys: &[&str], text: &str) -> Option<Vec<Step>> {
    if let Some(rest) = text.strip_prefix("unknown field ") {
        let name = rest.split('`').nth(1)?;
        return search(
            root,
            keys,
            &mut Vec::new(),
            &|v, _| matches!(v, toml::Value::Table(t) if t.contains_key(name)),
        )
        .map(|mut p| {
            p.push(Step::Key(name.to_owned()));
            p
        });
    }
    if text.starts_with("missing field ") {
        return None;
    }
    // A leaf where serde points is the culprit whatever it quotes; below a table, the value
    // the message quotes.
    search(root, keys, &mut Vec::new(), &|v, at_location| {
        quoted_value_matches(text, v)
            || (at_location && !matches!(v, toml::Value::Table(_) | toml::Value::Array(_)))
    })
}

/// Depth-first search from `node` along `keys` (every array element tried), then through the
/// whole subtree at the location, for the first value `wanted` accepts (its second argument:
/// the value is the location itself).
fn search(
    node: &toml::Value,
    keys: &[&str],
    path: &mut Vec<Step>,
    wanted: &dyn Fn(&toml::Value, bool) -> bool,
) -> Option<Vec<Step>> {
    match (keys.split_first(), node) {
        (_, toml::Value::Array(items)) if !keys.is_empty() => {
            for (i, item) in items.iter().enumerate() {
                path.push(Step::Index(i));
                let found = search(item, keys, path, wanted);
                path.pop();
                if found.is_some() {
                    return found;
                }
            }
            None
        }
        (Some((first, rest)), toml::Value::Table(t)) => {
            let child = t.get(*first)?;
            path.push(Step::Key((*first).to_owned()));
            let found = search(child, rest, path, wanted);
            path.pop();
            found
        }
        (Some(_), _) => None,
        (None, _) => {
            if wanted(node, true) {
                return Some(path.clone());
            }
            subtree(node, path, &|v| wanted(v, false))
        }
    }
}

fn subtree(
    node: &toml::Value,
    path: &mut Vec<Step>,
    wanted: &dyn Fn(&toml::Value) -> bool,
) -> Option<Vec<Step>> {
    let children: Vec<(Step, &toml::Value)> = match node {
        toml::Value::Table(t) => t.iter().map(|(k, v)| (Step::Key(k.clone()), v)).collect(),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .map(|(i, v)| (Step::Index(i), v))
            .collect(),
        _ => return None,
    };
    for (step, child) in children {
        path.push(step);
        let found = if wanted(child) {
            Some(path.clone())
        } else {
            subtree(child, path, wanted)
        };
        path.pop();
        if found.is_some() {
            return found;
        }
    }
    None
}

/// Repairs the problem `text` at `path` in the scratch copy: an unknown field is removed, a
/// wrong value replaced by one of the type the message expects. False when it cannot be.
fn repair(root: &mut toml::Value, path: &[Step], text: &str) -> bool {
    let Some((last, parents)) = path.split_last() else {
        return false;
    };
    let mut node = root;
    for step in parents {
        node = match (step, node) {
            (Step::Key(k), toml::Value::Table(t)) => match t.get_mut(k) {
                Some(v) => v,
                None => return false,
            },
            (Step::Index(i), toml::Value::Array(a)) => match a.get_mut(*i) {
                Some(v) => v,
                None => return false,
            },
            _ => return false,
        };
    }
    if text.starts_with("unknown field ") {
        return match (last, node) {
            (Step::Key(k), toml::Value::Table(t)) => t.remove(k).is_some(),
            _ => false,
        };
    }
    let Some(placeholder) = placeholder(text) else {
        return false;
    };
    let slot = match (last, node) {
        (Step::Key(k), toml::Value::Table(t)) => t.get_mut(k),
        (Step::Index(i), toml::Value::Array(a)) => a.get_mut(*i),
        _ => None,
    };
    match slot {
        Some(v) if *v != placeholder => {
            *v = placeholder;
            true
        }
        _ => false,
    }
}

/// A value of the type serde's message expects (`expected f64`, `expected a boolean`,
/// ``expected `soft` or `hard` ``, `expected an array of length 3`, …).
fn placeholder(text: &str) -> Option<toml::Value> {
    let expected = text.rsplit_once("expected ")?.1.trim();
    if let Some(first) = expected.split('`').nth(1) {
        return Some(toml::Value::String(first.to_owned()));
    }
    let value = match expected {
        "f32" | "f64" | "a float" => toml::Value::Float(0.0),
        "u8" | "u16" | "u32" | "u64" | "usize" | "i8" | "i16" | "i32" | "i64" | "isize"
        | "an integer" => toml::Value::Integer(0),
        "a boolean" => toml::Value::Boolean(false),
        "a sequence" => toml::Value::Array(Vec::new()),
        e if e.contains("string") || e.contains("path") => toml::Value::String(String::new()),
        e if e.starts_with("an array of length ") => {
            let n: usize = e["an array of length ".len()..].parse().ok()?;
            toml::Value::Array(vec![toml::Value::Float(0.0); n.min(64)])
        }
        e if e.starts_with("struct") || e.contains("map") || e.contains("table") => {
            toml::Value::Table(toml::Table::new())
        }
        _ => return None,
    };
    Some(value)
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
