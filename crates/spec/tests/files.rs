//! The bundled files parse and check clean; broken ones are reported field by field.

use std::path::{Path, PathBuf};

use airride_spec::{ScenarioFile, SpecError, VehicleFile, read_table};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn every_bundled_scenario_and_vehicle_loads() {
    let mut count = 0;
    for entry in std::fs::read_dir(repo().join("scenarios")).expect("scenarios/") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let loaded = ScenarioFile::load(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                !loaded.file.description.is_empty(),
                "{} explains itself",
                path.display()
            );
            count += 1;
        }
    }
    assert!(count >= 6, "the six bundled maneuvers at least ({count})");
    VehicleFile::load(&repo().join("vehicles/sedan.toml"), &[]).expect("the sedan loads");
}

#[test]
fn check_reports_every_problem_with_its_field() {
    let path = repo().join("scenarios/braking.toml");
    let table = read_table(&path).expect("reads");
    let mut file: ScenarioFile = table.try_into().expect("types");
    file.duration_secs = -1.0;
    file.step_secs = 0.5;
    file.initial.speed_kmh = f64::NAN;
    let problems = file.check(&path);
    let fields: Vec<String> = problems
        .iter()
        .map(|p| match p {
            SpecError::Invalid { field, .. } => field.clone(),
            other => panic!("unexpected {other}"),
        })
        .collect();
    assert_eq!(fields, ["duration_secs", "step_secs", "initial.speed_kmh"]);
    let message = problems[1].to_string();
    assert!(
        message.contains("braking.toml")
            && message.contains("step_secs")
            && message.contains("5e-3"),
        "{message}"
    );
}

#[test]
fn overrides_reach_the_scenario_and_the_vehicle() {
    let path = repo().join("scenarios/step-steer.toml");
    let overrides = vec![
        (
            "driver.steering.steering_wheel_deg".to_owned(),
            "-45".to_owned(),
        ),
        (
            "vehicle.damper.rebound_n_s_per_m".to_owned(),
            "2500".to_owned(),
        ),
    ];
    let loaded = ScenarioFile::load(&path, &overrides).expect("loads");
    match loaded.file.driver.steering {
        airride_spec::SteeringInputSpec::Step {
            steering_wheel_deg, ..
        } => assert_eq!(steering_wheel_deg, -45.0),
        other => panic!("{other:?}"),
    }
    assert_eq!(loaded.vehicle.file.damper.rebound_n_s_per_m, 2500.0);
}

#[test]
fn pedal_tables_outside_zero_to_one_are_rejected() {
    let path = repo().join("scenarios/braking.toml");
    let err = ScenarioFile::load(
        &path,
        &[(
            "driver.speed.brake.values".into(),
            "[0, 0, 1.5, 1.5, 0]".into(),
        )],
    )
    .expect_err("rejected");
    let message = err.to_string();
    assert!(
        message.contains("driver.speed.brake.values[2]") && message.contains("[0, 1]"),
        "{message}"
    );
}
