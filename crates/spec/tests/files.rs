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

#[test]
fn type_problems_are_all_listed_each_with_its_field() {
    let path = repo().join("scenarios/bump.toml");
    let mut table = read_table(&path).expect("reads");
    airride_spec::set_override(&mut table, "seed", "\"one\"").unwrap();
    airride_spec::set_override(&mut table, "initial.bogus", "1").unwrap();
    // Inside a tagged section serde names only the section; the field is found.
    let road = table["road"].as_table_mut().unwrap();
    let obstacles = road["obstacles"].as_array_mut().unwrap();
    obstacles[0].as_table_mut().unwrap()["height_m"] = toml::Value::String("tall".into());
    let (file, problems) = ScenarioFile::check_table(&path, &table);
    assert!(file.is_none());
    let messages: Vec<String> = problems.iter().map(ToString::to_string).collect();
    assert_eq!(messages.len(), 3, "{messages:#?}");
    let all = messages.join("\n");
    for fragment in [
        "in `seed`",
        "unknown field `bogus`",
        "invalid type: string \"tall\", expected f64\nin `road.obstacles[0].height_m`",
    ] {
        assert!(all.contains(fragment), "lacks {fragment}:\n{all}");
    }
}

#[test]
fn override_keys_have_a_length_and_part_budget() {
    let mut table = toml::Table::new();
    let key = vec!["a"; airride_spec::MAX_OVERRIDE_KEY_PARTS + 1].join(".");
    let e = airride_spec::set_override(&mut table, &key, "1").unwrap_err();
    assert!(e.to_string().contains("MAX_OVERRIDE_KEY_PARTS"), "{e}");
    let key = "k".repeat(airride_spec::MAX_OVERRIDE_KEY_BYTES + 1);
    let e = airride_spec::set_override(&mut table, &key, "1").unwrap_err();
    assert!(e.to_string().contains("MAX_OVERRIDE_KEY_BYTES"), "{e}");
    let key = vec!["a"; airride_spec::MAX_OVERRIDE_KEY_PARTS].join(".");
    airride_spec::set_override(&mut table, &key, "1").expect("at the limit");
}

#[test]
fn a_bad_override_is_blamed_and_the_steps_are_budgeted() {
    let path = repo().join("scenarios/step-steer.toml");
    let e = ScenarioFile::load(
        &path,
        &[
            ("step_secs".into(), "1e-5".into()),
            ("duration_secs".into(), "3600".into()),
        ],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("--set duration_secs=3600 (applied to ")
            && e.contains("`duration_secs` = 3600 at step_secs = 0.00001 is 3.6e8 steps")
            && e.contains("MAX_STEPS"),
        "{e}"
    );
}
