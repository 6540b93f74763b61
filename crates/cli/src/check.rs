//! `airride check`: every problem in vehicle and scenario files, not only the first.

use std::path::Path;

use airride_sim::{RunModel, VehicleModel};
use airride_spec::{ScenarioFile, SpecError, VehicleFile, read_table};

/// What a file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scenario (it names a `vehicle`).
    Scenario,
    /// A vehicle (it names a `urdf`).
    Vehicle,
}

/// Checks one file and returns its kind and every problem found: parse errors first; then every
/// field rule of the file; then, if those pass, the compile step (URDF, physics parameters,
/// controller), which stops at its first problem.
pub fn check_file(path: &Path) -> (Option<FileKind>, Vec<String>) {
    let table = match read_table(path) {
        Ok(t) => t,
        Err(e) => return (None, vec![e.to_string()]),
    };
    let kind = if table.contains_key("vehicle") {
        FileKind::Scenario
    } else if table.contains_key("urdf") {
        FileKind::Vehicle
    } else {
        return (
            None,
            vec![format!(
                "{}: neither a scenario (no `vehicle` field) nor a vehicle file (no `urdf` field)",
                path.display()
            )],
        );
    };
    let problems: Vec<SpecError> = match kind {
        FileKind::Scenario => match table.clone().try_into::<ScenarioFile>() {
            Ok(file) => file.check(path),
            Err(e) => vec![SpecError::Parse {
                path: path.to_owned(),
                message: e.to_string().trim_end().to_owned(),
            }],
        },
        FileKind::Vehicle => match table.clone().try_into::<VehicleFile>() {
            Ok(file) => file.check(path),
            Err(e) => vec![SpecError::Parse {
                path: path.to_owned(),
                message: e.to_string().trim_end().to_owned(),
            }],
        },
    };
    let mut messages: Vec<String> = problems.iter().map(ToString::to_string).collect();
    if messages.is_empty() {
        let compiled = match kind {
            FileKind::Scenario => RunModel::load(path, &[]).map(|_| ()),
            FileKind::Vehicle => VehicleFile::load(path, &[])
                .map_err(airride_sim::SimError::from)
                .and_then(|v| VehicleModel::compile(&v).map(|_| ())),
        };
        if let Err(e) = compiled {
            messages.push(e.to_string());
        }
    }
    (Some(kind), messages)
}
