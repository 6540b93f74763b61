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
    for file in ["summary.csv", "summary.json", "summary.md", "batch.json"] {
        assert_eq!(
            read(whole.join(file)),
            read(merged.join(file)),
            "{file} differs"
        );
    }
}

/// A three-run batch of 0.3 s runs (`--shard` in `extra`).
fn small_batch(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "batch",
        "scenarios/bump.toml",
        "--sweep",
        "controller.t1_n=250,300,350",
        "--set",
        "duration_secs=0.3",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    airride(&args)
}

fn merge(out: &Path, dirs: &[&Path]) -> Output {
    let mut args = vec!["merge", "--out", out.to_str().unwrap()];
    args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
    airride(&args)
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The shards 1/3, 2/3, 3/3 of the small batch.
fn small_shards(group: &str) -> Vec<PathBuf> {
    (1..=3)
        .map(|k| {
            let dir = scratch(&format!("{group}-shard{k}"));
            let o = small_batch(&dir, &["--shard", &format!("{k}/3")]);
            assert!(o.status.success(), "{}", err(&o));
            dir
        })
        .collect()
}

fn sizes(dir: &Path) -> Vec<(String, u64)> {
    let mut v: Vec<(String, u64)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                e.metadata().unwrap().len(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn each_shard_records_its_batch_identity_and_place() {
    let shards = small_shards("identity");
    let info: Vec<serde_json::Value> = shards
        .iter()
        .map(|d| serde_json::from_slice(&read(d.join("batch.json"))).unwrap())
        .collect();
    for (k, i) in info.iter().enumerate() {
        assert_eq!(i["shard"], format!("{}/3", k + 1));
        assert_eq!(i["combinations"], 3);
        assert_eq!(i["runs"], 1);
        assert_eq!(i["complete"], true);
        assert_eq!(i["identity"], info[0]["identity"]);
        let id = i["identity"].as_str().unwrap();
        assert!(id.starts_with("fnv1a64:") && id.len() == 8 + 16, "{id}");
    }
    let other = scratch("identity-other");
    assert!(small_batch(&other, &["--set", "seed=7"]).status.success());
    let other: serde_json::Value = serde_json::from_slice(&read(other.join("batch.json"))).unwrap();
    assert_ne!(
        other["identity"], info[0]["identity"],
        "another batch, another identity"
    );
    assert_eq!(other["shard"], "1/1");
}

#[test]
fn merge_refuses_an_output_that_is_one_of_its_inputs() {
    let shards = small_shards("self");
    let before = sizes(&shards[0].join("runs"));
    let all: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    for out in [
        shards[0].clone(),
        shards[0].join("merged"),
        shards[0].join("runs"),
    ] {
        let o = merge(&out, &all);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(
            err(&o).contains(&format!("--out {}", out.display()))
                && err(&o).contains(&format!("the input {}", shards[0].display())),
            "{}",
            err(&o)
        );
    }
    assert_eq!(
        sizes(&shards[0].join("runs")),
        before,
        "the shard's runs are intact"
    );
    assert!(before.iter().all(|(_, len)| *len > 0));
    assert!(!shards[0].join("merged").exists());
}

#[test]
fn merge_refuses_missing_duplicate_and_foreign_shards() {
    let shards = small_shards("sets");
    let out = scratch("sets-merged");
    let o = merge(&out, &[&shards[0], &shards[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("missing shard 2/3"), "{}", err(&o));
    let o = merge(&out, &[&shards[0], &shards[1], &shards[1], &shards[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("shard 2/3 appears twice"), "{}", err(&o));
    let foreign = scratch("sets-foreign");
    let o = small_batch(&foreign, &["--set", "seed=7", "--shard", "2/3"]);
    assert!(o.status.success(), "{}", err(&o));
    let o = merge(&out, &[&shards[0], &foreign, &shards[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains(&format!(
            "{} is a shard of another batch",
            foreign.display()
        )),
        "{}",
        err(&o)
    );
    assert!(!out.exists(), "nothing written");
    let o = merge(&out, &[&shards[0], &shards[1], &shards[2]]);
    assert!(o.status.success(), "{}", err(&o));
    let whole = scratch("sets-whole");
    assert!(small_batch(&whole, &[]).status.success());
    for file in ["summary.csv", "summary.json", "summary.md", "batch.json"] {
        assert_eq!(
            read(whole.join(file)),
            read(out.join(file)),
            "{file} differs"
        );
    }
}

#[test]
fn merge_refuses_a_summary_without_a_batch_identity() {
    let shards = small_shards("old");
    std::fs::remove_file(shards[1].join("batch.json")).unwrap();
    let out = scratch("old-merged");
    let all: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let o = merge(&out, &all);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains(&format!("{}", shards[1].join("batch.json").display()))
            && err(&o).contains("identity"),
        "{}",
        err(&o)
    );
}

#[test]
fn a_batch_checks_its_outputs_before_any_run() {
    let dir = scratch("checked");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let o = small_batch(&file, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains(&format!(
            "--out {}: is a regular file, not a directory",
            file.display()
        )),
        "{}",
        err(&o)
    );
    let out = dir.join("out");
    let o = small_batch(&out, &["--mcap-dir", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("--mcap-dir"), "{}", err(&o));
    assert!(!out.exists(), "no run started");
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
