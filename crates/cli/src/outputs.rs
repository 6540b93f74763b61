//! The checks every output path passes before a run starts (`run`, each of a batch's runs and
//! the whole batch before its first run, `merge`):
//! - a directory (or a socket) is refused;
//! - a `.rrd` recording is written by the Rerun SDK itself, through a temporary file: it can
//!   only go to a regular file or a new path (or a link to one); a device, a named pipe or `-`
//!   is refused;
//! - no output may name an input (the scenario, its vehicle file, the URDF, its meshes) or
//!   another output (`/dev/null` excepted: any number of outputs may be thrown away there).
//!
//! Paths are compared canonically: every symbolic link resolved, and for a new file its
//! canonical parent joined with its name ([`OutputTarget::classify`]). Breaking a rule is bad
//! input: the message names both paths and the rule, and the binary exits with 2.

use std::path::{Path, PathBuf};

use airride_record::{OutputKind, OutputTarget};
use airride_sim::RunModel;
use airride_sim::articulation::Geometry;

/// A file a run reads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Input {
    /// What it is (`the scenario`, `the vehicle file`, `the URDF`, `a mesh`).
    pub role: &'static str,
    /// Its path, as the run names it.
    pub path: PathBuf,
}

/// An output a run writes: its option (`--csv`, `summary.json`) and its path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Output {
    /// Where it comes from, for messages (`--csv`, `--rrd`, `the batch summary`).
    pub role: String,
    /// Its path, as given.
    pub path: PathBuf,
    /// Whether it may only be a regular file or a new path (`.rrd`, written by the SDK).
    pub file_only: bool,
}

impl Output {
    /// An output that may be a file, a device, a pipe or `-`.
    pub fn any(role: impl Into<String>, path: impl Into<PathBuf>) -> Self {
        Self {
            role: role.into(),
            path: path.into(),
            file_only: false,
        }
    }

    /// An output that must be a regular file or a new path.
    pub fn file(role: impl Into<String>, path: impl Into<PathBuf>) -> Self {
        Self {
            file_only: true,
            ..Self::any(role, path)
        }
    }
}

/// The files `model`'s run reads: the scenario, its vehicle file, the URDF and every mesh it
/// names (resolved as the recorders resolve them).
pub fn run_inputs(model: &RunModel) -> Vec<Input> {
    let mut inputs = vec![
        Input {
            role: "the scenario",
            path: model.scenario_path.clone(),
        },
        Input {
            role: "the vehicle file",
            path: model.vehicle_path.clone(),
        },
    ];
    let urdf = &model.vehicle.articulation.path;
    inputs.push(Input {
        role: "the URDF",
        path: urdf.clone(),
    });
    let dir = urdf.parent().unwrap_or(Path::new(""));
    for link in &model.vehicle.articulation.links {
        for v in &link.visuals {
            if let Geometry::Mesh { filename, .. } = &v.geometry {
                let name = filename
                    .strip_prefix("package://")
                    .or_else(|| filename.strip_prefix("file://"))
                    .unwrap_or(filename);
                inputs.push(Input {
                    role: "a mesh",
                    path: dir.join(name),
                });
            }
        }
    }
    inputs
}

/// The canonical path of an existing input (inputs that do not exist cannot be overwritten).
fn canonical_input(path: &Path) -> Option<PathBuf> {
    std::fs::canonicalize(path).ok()
}

/// Checks `outputs` against the rules of this module and against `inputs`.
///
/// # Errors
/// The first rule broken, naming the path(s) and the rule.
pub fn check(outputs: &[Output], inputs: &[Input]) -> Result<Vec<OutputTarget>, String> {
    let mut targets = Vec::with_capacity(outputs.len());
    for o in outputs {
        let t = OutputTarget::classify(&o.path).map_err(|e| format!("{}: {e}", o.role))?;
        if !t.kind.writable() {
            return Err(format!(
                "{} {}: is {}; an output must be a file (or a device, a named pipe, or - for \
                 standard output)",
                o.role,
                o.path.display(),
                t.kind.describe()
            ));
        }
        if o.file_only && t.kind.in_place() {
            return Err(format!(
                "{} {}: is {}; a Rerun recording is written by the Rerun SDK through a \
                 temporary file and can only go to a regular file or a new path",
                o.role,
                o.path.display(),
                t.kind.describe()
            ));
        }
        targets.push(t);
    }
    let canonical: std::collections::HashMap<PathBuf, &Input> = inputs
        .iter()
        .filter_map(|i| canonical_input(&i.path).map(|c| (c, i)))
        .collect();
    for (o, t) in outputs.iter().zip(&targets) {
        if t.kind == OutputKind::Stdout {
            continue;
        }
        if let Some(i) = canonical.get(&t.resolved) {
            return Err(format!(
                "{} {} is {} {}: an output must not overwrite an input",
                o.role,
                o.path.display(),
                i.role,
                i.path.display()
            ));
        }
    }
    let mut seen: std::collections::HashMap<&Path, &Output> = std::collections::HashMap::new();
    for (ob, tb) in outputs.iter().zip(&targets) {
        if tb.kind == OutputKind::Device {
            continue;
        }
        if let Some(oa) = seen.insert(&tb.resolved, ob) {
            return Err(format!(
                "{} {} and {} {} name the same {}: each output needs its own file",
                oa.role,
                oa.path.display(),
                ob.role,
                ob.path.display(),
                if tb.kind == OutputKind::Stdout {
                    "stream"
                } else {
                    "file"
                }
            ));
        }
    }
    Ok(targets)
}

/// A directory a command writes into (a batch's `--out`, `--rrd-dir`, `--mcap-dir`, merge's
/// `--out`): it must be a directory or not exist yet.
///
/// # Errors
/// It exists and is not a directory.
pub fn check_dir(role: &str, dir: &Path) -> Result<PathBuf, String> {
    let t = OutputTarget::classify(dir).map_err(|e| format!("{role}: {e}"))?;
    match t.kind {
        OutputKind::Directory | OutputKind::New => Ok(t.resolved),
        kind => Err(format!(
            "{role} {}: is {}, not a directory",
            dir.display(),
            kind.describe()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir()
            .join(format!("airride-outputs-{}", std::process::id()))
            .join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn an_output_may_not_name_an_input_even_through_a_link_or_dots() {
        let dir = scratch("input");
        let scenario = dir.join("s.toml");
        std::fs::write(&scenario, "x").unwrap();
        let inputs = [Input {
            role: "the scenario",
            path: scenario.clone(),
        }];
        let dotted = dir.join("sub/../s.toml");
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(&scenario, dir.join("link.csv")).unwrap();
        for path in [scenario.clone(), dotted, dir.join("link.csv")] {
            let e = check(&[Output::any("--csv", &path)], &inputs).unwrap_err();
            assert!(
                e.contains("is the scenario") && e.contains("must not overwrite an input"),
                "{e}"
            );
        }
        assert!(check(&[Output::any("--csv", dir.join("new.csv"))], &inputs).is_ok());
    }

    #[test]
    fn two_outputs_may_not_share_a_file_but_may_share_dev_null() {
        let dir = scratch("same");
        let a = Output::any("--csv", dir.join("x"));
        let b = Output::any("--mcap", dir.join("sub/../x"));
        let e = check(&[a, b], &[]).unwrap_err();
        assert!(
            e.contains("--csv") && e.contains("--mcap") && e.contains("same file"),
            "{e}"
        );
        let e = check(
            &[Output::any("--csv", "-"), Output::any("--mcap", "-")],
            &[],
        )
        .unwrap_err();
        assert!(e.contains("same stream"), "{e}");
        #[cfg(target_os = "linux")]
        assert!(
            check(
                &[
                    Output::any("--csv", "/dev/null"),
                    Output::any("--mcap", "/dev/null")
                ],
                &[]
            )
            .is_ok()
        );
    }

    #[test]
    fn directories_and_streamed_recordings_are_refused() {
        let dir = scratch("dir");
        let e = check(&[Output::any("--csv", &dir)], &[]).unwrap_err();
        assert!(
            e.contains("is a directory") && e.contains(&dir.display().to_string()),
            "{e}"
        );
        let e = check(&[Output::file("--rrd", "-")], &[]).unwrap_err();
        assert!(e.contains("--rrd -: is standard output"), "{e}");
        let file = dir.join("f");
        std::fs::write(&file, "").unwrap();
        let e = check_dir("--out", &file).unwrap_err();
        assert!(e.contains("is a regular file, not a directory"), "{e}");
    }
}
