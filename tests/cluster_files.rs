//! The cluster files are well formed: the Kubernetes manifests parse as YAML and say what the
//! Indexed Job needs (kind Job, completionMode Indexed, completions == parallelism == the N of
//! `--shard`, `JOB_COMPLETION_INDEX`, a shared volume the merge job reads), and the Slurm
//! scripts pass `bash -n`, are executable and refuse bad usage with exit 2.
//!
//! The scripts themselves run against a real Slurm in `scripts/slurm/test-local-cluster`
//! (`.ci/run`).

use std::fs;
use std::path::PathBuf;
use std::process::Command;

use serde_yaml_ng::Value;

/// The repository root (the root package's manifest directory).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every YAML document of a file under `scripts/k8s/`, parsed.
fn documents(name: &str) -> Vec<Value> {
    let path = root().join("scripts/k8s").join(name);
    let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // Documents are separated by a line `---` (the files use no other document marker).
    let mut parts = vec![String::new()];
    for line in text.lines() {
        if line == "---" {
            parts.push(String::new());
        } else if let Some(part) = parts.last_mut() {
            part.push_str(line);
            part.push('\n');
        }
    }
    parts
        .iter()
        .enumerate()
        .map(|(i, part)| {
            serde_yaml_ng::from_str(part).unwrap_or_else(|e| {
                panic!(
                    "{}: document {}: not valid YAML: {e}",
                    path.display(),
                    i + 1
                )
            })
        })
        .collect()
}

/// The document of kind `kind` (exactly one).
fn the<'a>(docs: &'a [Value], kind: &str) -> &'a Value {
    let found: Vec<_> = docs.iter().filter(|d| d["kind"] == kind).collect();
    assert_eq!(found.len(), 1, "expected one {kind}, found {}", found.len());
    found[0]
}

fn str_of<'a>(v: &'a Value, what: &str) -> &'a str {
    v.as_str()
        .unwrap_or_else(|| panic!("{what}: expected a string, found {v:?}"))
}

/// The Job's one container.
fn container(job: &Value) -> &Value {
    let containers = job["spec"]["template"]["spec"]["containers"]
        .as_sequence()
        .expect("spec.template.spec.containers is a list");
    assert_eq!(containers.len(), 1, "one container");
    &containers[0]
}

/// The shell script the container runs (`command: [/bin/sh, -c]`, `args: [SCRIPT]`).
fn script(job: &Value) -> String {
    let c = container(job);
    let command: Vec<&str> = c["command"]
        .as_sequence()
        .expect("command is a list")
        .iter()
        .map(|v| str_of(v, "command"))
        .collect();
    assert_eq!(
        command,
        ["/bin/sh", "-c"],
        "the container runs a shell script"
    );
    let args = c["args"].as_sequence().expect("args is a list");
    assert_eq!(args.len(), 1, "args is the script");
    // Joined continuation lines: one command per line.
    str_of(&args[0], "args").replace("\\\n", " ")
}

/// The volume `claim` is mounted at, in `job`'s pod.
fn mount_of_claim(job: &Value, claim: &str) -> String {
    let pod = &job["spec"]["template"]["spec"];
    let volume = pod["volumes"]
        .as_sequence()
        .expect("volumes is a list")
        .iter()
        .find(|v| v["persistentVolumeClaim"]["claimName"] == claim)
        .unwrap_or_else(|| panic!("no volume of the claim {claim}"));
    let name = &volume["name"];
    let mount = container(job)["volumeMounts"]
        .as_sequence()
        .expect("volumeMounts is a list")
        .iter()
        .find(|m| &m["name"] == name)
        .unwrap_or_else(|| panic!("volume {name:?} is not mounted"));
    str_of(&mount["mountPath"], "mountPath").to_owned()
}

/// The value after `flag` on the line of `program` in `script`, unquoted.
fn flag_value(script: &str, program: &str, flag: &str) -> String {
    let line = script
        .lines()
        .find(|l| l.contains(program))
        .unwrap_or_else(|| panic!("the script runs no `{program}`:\n{script}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let at = words
        .iter()
        .position(|w| *w == flag)
        .unwrap_or_else(|| panic!("`{program}` has no {flag}: {line}"));
    words
        .get(at + 1)
        .unwrap_or_else(|| panic!("{flag} has no value: {line}"))
        .trim_matches('"')
        .to_owned()
}

#[test]
fn the_indexed_job_runs_shard_index_plus_one_of_its_completions() {
    let docs = documents("airride-indexed-job.yaml");
    let job = the(&docs, "Job");
    assert_eq!(job["apiVersion"], "batch/v1");
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"], "Indexed");
    let completions = spec["completions"]
        .as_u64()
        .expect("completions is a number");
    let parallelism = spec["parallelism"]
        .as_u64()
        .expect("parallelism is a number");
    assert!(completions >= 1);
    assert_eq!(
        parallelism, completions,
        "parallelism ({parallelism}) must be completions ({completions}): every shard at once"
    );
    let pod = &spec["template"]["spec"];
    assert_eq!(
        pod["restartPolicy"], "Never",
        "podFailurePolicy needs restartPolicy Never"
    );

    let script = script(job);
    let shard = flag_value(&script, "airride batch", "--shard");
    let (k, n) = shard.rsplit_once('/').expect("--shard K/N");
    assert_eq!(
        k, "$((JOB_COMPLETION_INDEX+1))",
        "--shard's K is the completion index + 1"
    );
    assert_eq!(
        n.parse::<u64>().ok(),
        Some(completions),
        "--shard's N ({n}) must be the Job's completions ({completions})"
    );
    assert_eq!(flag_value(&script, "airride batch", "--jobs"), "$CPUS");
    let cpus = container(job)["env"]
        .as_sequence()
        .expect("env is a list")
        .iter()
        .find(|e| e["name"] == "CPUS")
        .expect("env CPUS");
    assert_eq!(
        cpus["valueFrom"]["resourceFieldRef"]["resource"],
        "requests.cpu"
    );

    // Each shard into its own folder of the shared volume.
    let claim = the(&docs, "PersistentVolumeClaim");
    let claim_name = str_of(&claim["metadata"]["name"], "the claim's name");
    let modes = claim["spec"]["accessModes"]
        .as_sequence()
        .expect("accessModes");
    assert!(
        modes.iter().any(|m| m == "ReadWriteMany"),
        "several pods mount the volume at once: ReadWriteMany"
    );
    let mount = mount_of_claim(job, claim_name);
    let out = flag_value(&script, "airride batch", "--out");
    assert!(
        out.starts_with(&format!("{mount}/")) && out.ends_with("/shards/$shard"),
        "--out {out}: a shard's own folder on the volume at {mount}"
    );
    assert!(
        script.contains("shard=$((JOB_COMPLETION_INDEX+1))"),
        "{script}"
    );
    // Exit codes 1 (a run failed) and 2 (bad input) are not retried.
    let rules = spec["podFailurePolicy"]["rules"]
        .as_sequence()
        .expect("podFailurePolicy.rules");
    assert!(rules.iter().any(|r| {
        r["action"] == "FailJob"
            && r["onExitCodes"]["values"]
                .as_sequence()
                .is_some_and(|v| v.iter().any(|c| c == 1) && v.iter().any(|c| c == 2))
    }));
}

#[test]
fn the_merge_job_reads_the_shards_the_indexed_job_writes() {
    let sweep = documents("airride-indexed-job.yaml");
    let job = the(&sweep, "Job");
    let claim = str_of(
        &the(&sweep, "PersistentVolumeClaim")["metadata"]["name"],
        "the claim's name",
    );
    let out = flag_value(&script(job), "airride batch", "--out");
    let shards = out.trim_end_matches("/$shard");

    let docs = documents("airride-merge-job.yaml");
    assert_eq!(docs.len(), 1);
    let merge = the(&docs, "Job");
    assert_eq!(merge["apiVersion"], "batch/v1");
    let script = script(merge);
    let merged = flag_value(&script, "airride merge", "--out");
    let line = script
        .lines()
        .find(|l| l.contains("airride merge"))
        .expect("airride merge");
    assert!(
        line.trim_end().ends_with(&format!(" {shards}/*")),
        "the merge reads every folder under {shards}: {line}"
    );
    assert!(
        !merged.starts_with(&format!("{shards}/")),
        "--out {merged} is not inside the shards' folder"
    );
    // The same volume at the same place.
    assert_eq!(mount_of_claim(merge, claim), mount_of_claim(job, claim));
    assert_eq!(
        container(merge)["image"],
        container(job)["image"],
        "the same image"
    );
}

const SCRIPTS: [&str; 4] = [
    "scripts/slurm/airride-array.sbatch",
    "scripts/slurm/airride-merge.sbatch",
    "scripts/slurm/submit",
    "scripts/slurm/test-local-cluster",
];

#[test]
fn the_slurm_scripts_are_strict_executable_bash() {
    use std::os::unix::fs::PermissionsExt as _;
    for script in SCRIPTS {
        let path = root().join(script);
        let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("{script}: {e}"));
        assert!(
            text.starts_with("#!/usr/bin/env bash\n"),
            "{script}: bash shebang"
        );
        assert!(
            text.lines().any(|l| l == "set -euo pipefail"),
            "{script}: set -euo pipefail"
        );
        let mode = fs::metadata(&path).expect("metadata").permissions().mode();
        assert!(mode & 0o111 != 0, "{script}: not executable");
        let check = Command::new("bash")
            .arg("-n")
            .arg(&path)
            .output()
            .expect("bash runs");
        assert!(
            check.status.success(),
            "{script}: bash -n: {}",
            String::from_utf8_lossy(&check.stderr)
        );
    }
    let array = fs::read_to_string(root().join(SCRIPTS[0])).expect("array script");
    for needle in [
        "--shard \"$shard/$count\"",
        "shard=$((task + 1))",
        "${SLURM_CPUS_PER_TASK:-1}",
        "task=$SLURM_ARRAY_TASK_ID",
        "count=${SLURM_ARRAY_TASK_COUNT",
    ] {
        assert!(array.contains(needle), "{}: no `{needle}`", SCRIPTS[0]);
    }
}

/// Runs a script with no Slurm variables; returns its exit code and stderr.
fn run(script: &str, args: &[&str]) -> (Option<i32>, String) {
    let mut command = Command::new(root().join(script));
    command.args(args).current_dir(root());
    for (key, _) in std::env::vars_os() {
        if key.to_string_lossy().starts_with("SLURM_") {
            command.env_remove(key);
        }
    }
    let out = command.output().expect("the script runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_slurm_scripts_refuse_bad_usage_with_exit_2() {
    let cases: [(&str, &[&str], &str); 6] = [
        ("scripts/slurm/submit", &[], "--out OUT is required"),
        (
            "scripts/slurm/submit",
            &["--out", "x"],
            "no batch arguments",
        ),
        (
            "scripts/slurm/submit",
            &["--out", "x", "--", "a.toml", "--shard", "1/2"],
            "must not hold `--shard`",
        ),
        (
            "scripts/slurm/submit",
            &["--out", "x", "--array-size", "0", "--", "a.toml"],
            "--array-size 0",
        ),
        (
            "scripts/slurm/airride-array.sbatch",
            &["out", "a.toml"],
            "SLURM_ARRAY_TASK_ID is not set",
        ),
        (
            "scripts/slurm/airride-merge.sbatch",
            &["out", "none"],
            "not a positive number",
        ),
    ];
    for (script, args, message) in cases {
        let (code, stderr) = run(script, args);
        assert_eq!(code, Some(2), "{script} {args:?}: exit {code:?}: {stderr}");
        assert!(
            stderr.contains(message),
            "{script} {args:?}: expected `{message}` in: {stderr}"
        );
    }
}
