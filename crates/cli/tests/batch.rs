//! `airride batch`, `merge` and `check` as a user runs them.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::{airride, repo};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("batch")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Two short maneuvers × two modes × two thresholds: eight runs of 1.5 s.
fn batch_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = [
        "batch",
        "scenarios/paper-chicane.toml",
        "scenarios/paper-braking.toml",
        "--valves",
        "basic,multichamber",
        "--sweep",
        "controller.t1_n=250,350",
        "--set",
        "duration_secs=1.5",
        "--out",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    args.push(out.display().to_string());
    args.extend(extra.iter().map(|s| (*s).to_owned()));
    args
}

fn run_batch(out: &Path, extra: &[&str]) -> Output {
    let args = batch_args(out, extra);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    airride(&refs)
}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn one_and_two_threads_give_identical_outputs() {
    let (one, two) = (scratch("jobs1"), scratch("jobs2"));
    assert!(run_batch(&one, &["--jobs", "1"]).status.success());
    assert!(run_batch(&two, &["--jobs", "2"]).status.success());
    for file in ["summary.csv", "summary.json", "summary.md"] {
        assert_eq!(read(one.join(file)), read(two.join(file)), "{file} differs");
    }
    let summary = String::from_utf8(read(one.join("summary.csv"))).unwrap();
    assert_eq!(summary.lines().count(), 9, "a header and eight runs");
    for entry in std::fs::read_dir(one.join("runs")).unwrap() {
        let name = entry.unwrap().file_name();
        assert_eq!(
            read(one.join("runs").join(&name)),
            read(two.join("runs").join(&name)),
            "{name:?}"
        );
    }
}

#[test]
fn merged_shards_equal_the_unsharded_batch() {
    let whole = scratch("whole");
    assert!(run_batch(&whole, &["--jobs", "2"]).status.success());
    let shards: Vec<PathBuf> = (1..=3).map(|k| scratch(&format!("shard{k}"))).collect();
    for (k, dir) in shards.iter().enumerate() {
        let spec = format!("{}/3", k + 1);
        assert!(run_batch(dir, &["--shard", &spec]).status.success());
    }
    let merged = scratch("merged");
    let mut args = vec![
        "merge".to_owned(),
        "--out".to_owned(),
        merged.display().to_string(),
    ];
    args.extend(shards.iter().map(|d| d.display().to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = airride(&refs);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for file in ["summary.csv", "summary.json", "summary.md"] {
        assert_eq!(
            read(whole.join(file)),
            read(merged.join(file)),
            "{file} differs"
        );
    }
}

#[test]
fn a_batch_row_equals_the_single_run() {
    let out = scratch("single");
    assert!(run_batch(&out, &["--jobs", "2"]).status.success());
    let csv = out.join("single.csv");
    let o = airride(&[
        "run",
        "scenarios/paper-chicane.toml",
        "--valves",
        "multichamber",
        "--set",
        "duration_secs=1.5",
        "--set",
        "controller.t1_n=350",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    // Combination 3: paper-chicane, multichamber, t1 = 350.
    let batch_csv = out.join("runs/0003-paper-chicane-multichamber-t1_n=350.csv");
    assert_eq!(
        read(batch_csv),
        read(csv),
        "the batch run's CSV equals the single run's"
    );
}

#[test]
fn a_bad_file_fails_its_runs_and_not_the_others() {
    let out = scratch("bad");
    let bad = out.with_extension("toml");
    std::fs::create_dir_all(bad.parent().unwrap()).unwrap();
    std::fs::write(
        &bad,
        "name = \"bad\"\nvehicle = \"nowhere.toml\"\nduration_secs = 1.0\n",
    )
    .unwrap();
    let o = airride(&[
        "batch",
        "scenarios/paper-braking.toml",
        bad.to_str().unwrap(),
        "--set",
        "duration_secs=1.0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "a failed run makes the batch fail"
    );
    let summary = String::from_utf8(read(out.join("summary.csv"))).unwrap();
    let rows: Vec<&str> = summary.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert!(
        rows[0].contains(",ok,"),
        "the good run completed: {}",
        rows[0]
    );
    assert!(
        rows[1].contains(",error,") && rows[1].contains("bad.toml"),
        "{}",
        rows[1]
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("error: run 1"));
}

#[test]
fn check_lists_every_problem_and_exits_2() {
    let dir = scratch("check");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("broken.toml");
    let vehicle = repo().join("vehicles/sedan.toml");
    std::fs::write(
        &file,
        format!(
            "name = \"broken\"\nvehicle = {:?}\nduration_secs = -1.0\nstep_secs = 0.5\n\
             [road]\ntype = \"flat\"\n[initial]\nspeed_kmh = 80.0\n\
             [driver.steering]\ntype = \"fixed\"\n[driver.speed]\ntype = \"hold\"\n",
            vehicle.display().to_string()
        ),
    )
    .unwrap();
    let o = airride(&["check", "vehicles/sedan.toml", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("ok     vehicles/sedan.toml"), "{out}");
    for field in ["duration_secs", "step_secs", "driver.speed"] {
        assert!(
            out.contains(&format!("`{field}`")),
            "{field} not reported:\n{out}"
        );
    }
}
