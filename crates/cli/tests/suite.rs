//! `airride suite` through the library: the same rows whatever the number of threads, the
//! figures normalized by the right reference, and suite-file errors that name the field.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use airride_cli::suite::{self, Suite};
use airride_sim::Registry;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("airride-suite-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_suite(dir: &Path, body: &str) -> PathBuf {
    let file = dir.join("suite.toml");
    std::fs::write(&file, body).unwrap();
    file
}

#[test]
fn one_or_two_threads_give_the_same_summary() {
    let dir = temp_dir("jobs");
    let scenarios = root().join("scenarios");
    let file = write_suite(
        &dir,
        &format!(
            "name = \"small\"\nvalves = [\"hard\", \"basic\", \"multichamber\"]\n\
             [[scenario]]\npath = \"{}\"\n[[scenario]]\npath = \"{}\"\n",
            scenarios.join("bump.toml").display(),
            scenarios.join("step-steer.toml").display()
        ),
    );
    let suite = Suite::load(&file).expect("loads");
    let registry = Arc::new(Registry::bundled());
    let one = suite::run(&suite, &suite.valves, &[], &registry, 1, &|_, _| {});
    let two = suite::run(&suite, &suite.valves, &[], &registry, 2, &|_, _| {});
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(one.len(), 6);
    assert!(one.iter().all(|r| r.status == "ok"), "{one:?}");
    assert_eq!(suite::to_csv(&one), suite::to_csv(&two));
    // The hard car normalized by itself is 1 wherever the figure exists.
    let csv = suite::to_csv(&one);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "peak_roll_by_hard")
        .unwrap();
    for line in csv.lines().skip(1).filter(|l| l.contains(",hard,")) {
        assert_eq!(line.split(',').nth(col), Some("1"), "{line}");
    }
}

#[test]
fn suite_file_errors_name_the_file_and_the_field() {
    let dir = temp_dir("errors");
    let file = write_suite(
        &dir,
        "name = \"x\"\n[[scenario]]\npath = \"nowhere.toml\"\n",
    );
    let e = Suite::load(&file).unwrap_err();
    assert!(
        e.contains("scenario[0].path") && e.contains("suite.toml"),
        "{e}"
    );
    let file = write_suite(&dir, "name = \"x\"\nscenarios = []\n");
    let e = Suite::load(&file).unwrap_err();
    assert!(e.contains("scenarios"), "{e}");
    let bump = root().join("scenarios/bump.toml");
    let file = write_suite(
        &dir,
        &format!(
            "name = \"x\"\n[[scenario]]\npath = \"{0}\"\n[[scenario]]\npath = \"{0}\"\n",
            bump.display()
        ),
    );
    let e = Suite::load(&file).unwrap_err();
    std::fs::remove_dir_all(&dir).ok();
    assert!(e.contains("listed twice"), "{e}");
}

#[test]
fn the_bundled_suites_load() {
    for file in ["suites/handling.toml", "holdout/holdout.toml"] {
        let suite = Suite::load(&root().join(file)).expect(file);
        assert!(suite.scenarios.len() >= 6, "{file}");
    }
    let handling = Suite::load(&root().join("suites/handling.toml")).unwrap();
    assert!(handling.scenarios.len() >= 16);
    // The holdout set is apart from the suite: no scenario in both.
    let holdout = Suite::load(&root().join("holdout/holdout.toml")).unwrap();
    for (p, _) in &holdout.scenarios {
        assert!(
            !handling.scenarios.iter().any(|(q, _)| q == p),
            "{} is in the suite and the holdout set",
            p.display()
        );
    }
}

#[test]
fn check_takes_a_suite_and_names_its_problems() {
    use airride_cli::check::{FileKind, check_file};
    let (kind, problems) = check_file(&root().join("suites/handling.toml"));
    assert_eq!(
        (kind, problems.len()),
        (Some(FileKind::Suite), 0),
        "{problems:?}"
    );
    let dir = temp_dir("check");
    let bump = root().join("scenarios/bump.toml");
    let file = write_suite(
        &dir,
        &format!(
            "name = \"x\"\nvalves = [\"hard\", \"fast\"]\n[[scenario]]\npath = \"{}\"\n",
            bump.display()
        ),
    );
    let (kind, problems) = check_file(&file);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(kind, Some(FileKind::Suite));
    assert!(
        problems.len() == 1 && problems[0].contains("`fast`") && problems[0].contains("valves"),
        "{problems:?}"
    );
}

#[test]
fn a_sweep_runs_the_references_once_and_every_setting_beside_the_defaults() {
    use airride_cli::batch::Sweep;
    let dir = temp_dir("sweep");
    let chicane = root().join("scenarios/paper-chicane.toml");
    let file = write_suite(
        &dir,
        &format!(
            "name = \"sweep\"\n[[scenario]]\npath = \"{}\"\ntags = [\"paper-gain\"]\n",
            chicane.display()
        ),
    );
    let suite = Suite::load(&file).expect("loads");
    let sweeps = [Sweep::parse("controller.kick_cap_n=200,inf").unwrap()];
    let strategies = ["multichamber".to_owned()];
    let plans = suite::plans(&strategies, &sweeps);
    let labels: Vec<&str> = plans.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "hard",
            "basic",
            "multichamber",
            "multichamber[controller.kick_cap_n=200]",
            "multichamber[controller.kick_cap_n=inf]"
        ]
    );
    let registry = Arc::new(Registry::bundled());
    let rows = suite::run_plans(&suite, &plans, &[], &registry, 2, &|_, _| {});
    assert!(rows.iter().all(|r| r.status == "ok"), "{rows:?}");
    let front = suite::front(&suite, &plans, &rows);
    let written = suite::write_front(&dir, &suite, &front).expect("writes");
    let csv = std::fs::read_to_string(dir.join("front.csv")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(written.len(), 5, "{written:?}");
    assert_eq!(front.len(), 3);
    assert_eq!(csv.lines().count(), 4, "{csv}");
    // The defaults (650 N) and no cap kick alike here; a 200 N cap holds openings back: less
    // kick, less gain.
    let (default, capped, free) = (&front[0], &front[1], &front[2]);
    assert!(default.settings.is_empty());
    assert!(capped.max_kick_n <= 200.0 + 1e-9, "{capped:?}");
    assert!(capped.max_kick_n < free.max_kick_n, "{capped:?} {free:?}");
    let gain = |f: &suite::FrontRow| f.j_roll_by_hard.expect("held phases");
    assert!(gain(capped) > gain(default), "{capped:?} {default:?}");
    // The paper's chicane on the sedan: 0.89 × hard, short of the 0.85 of its tag.
    assert!((gain(default) - 0.891).abs() < 0.01, "{default:?}");
    assert_eq!(default.gains_missed, 1);
}

/// `airride suite --shard K/N` and `airride merge`: the shards of a swept run join into the
/// unsharded run's files, byte for byte (summary, targets, heatmaps, front); a missing shard,
/// a shard given twice, shards of another run and a mix with batch outputs are refused with
/// exit 2 and nothing written.
#[test]
fn suite_shards_merge_into_the_unsharded_outputs() {
    use std::process::Command;
    let airride = env!("CARGO_BIN_EXE_airride");
    let dir = temp_dir("shards");
    let scenarios = root().join("scenarios");
    let file = write_suite(
        &dir,
        &format!(
            "name = \"small\"\n\
             [[scenario]]\npath = \"{}\"\ntags = [\"paper-gain\"]\n\
             [[scenario]]\npath = \"{}\"\ntags = [\"turn-exit\"]\n",
            scenarios.join("paper-chicane.toml").display(),
            scenarios.join("turn-exit-fast-overshoot.toml").display()
        ),
    );
    let run = |extra: &[&str], out: &Path| {
        let mut args = vec![
            "suite".to_owned(),
            file.display().to_string(),
            "--valves".to_owned(),
            "hard,basic,multichamber".to_owned(),
            "--sweep".to_owned(),
            "controller.kick_cap_n=200,inf".to_owned(),
            "--jobs".to_owned(),
            "2".to_owned(),
            "--out".to_owned(),
            out.display().to_string(),
        ];
        args.extend(extra.iter().map(|s| (*s).to_owned()));
        Command::new(airride).args(&args).output().expect("runs")
    };
    let merge = |out: &Path, inputs: &[&Path]| {
        let mut cmd = Command::new(airride);
        cmd.arg("merge").arg("--out").arg(out).args(inputs);
        cmd.output().expect("runs")
    };
    let whole = dir.join("whole");
    assert!(run(&[], &whole).status.success());
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("s{k}"))).collect();
    for (k, out) in shards.iter().enumerate() {
        let o = run(&["--shard", &format!("{}/3", k + 1)], out);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // A shard writes its rows only: a summary of part of the suite would judge on part.
        let names: Vec<String> = std::fs::read_dir(out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, [suite::SHARD_FILE]);
    }
    let merged = dir.join("merged");
    let refs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let o = merge(&merged, &[refs[2], refs[0], refs[1]]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in [
        "summary.csv",
        "summary.json",
        "summary.md",
        "front.csv",
        "front-kick.svg",
        "heatmap-roll.svg",
        "heatmap-comfort.png",
    ] {
        let a = std::fs::read(whole.join(name)).unwrap();
        let b = std::fs::read(merged.join(name)).unwrap();
        assert!(
            a == b,
            "{name} differs between the whole run and the merged shards"
        );
    }

    // Refused, exit 2, nothing written.
    let refused = |o: std::process::Output, needle: &str, out: &Path| {
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
        assert!(!out.exists(), "{} was written", out.display());
    };
    let out = dir.join("refused");
    refused(merge(&out, &refs[..2]), "missing shards: 3/3", &out);
    refused(
        merge(&out, &[refs[0], refs[0], refs[1]]),
        "given twice",
        &out,
    );
    let other = dir.join("other");
    let o = run(
        &["--shard", "3/3", "--set", "driver.speed.target_kmh=70"],
        &other,
    );
    assert!(o.status.success());
    refused(
        merge(&out, &[refs[0], refs[1], other.as_path()]),
        "another suite run",
        &out,
    );
    refused(
        merge(&out, &[refs[0], whole.as_path()]),
        "suite shards",
        &out,
    );
    let o = run(&["--shard", "4/3"], &dir.join("bad"));
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard `4/3`"));
    std::fs::remove_dir_all(&dir).ok();
}
