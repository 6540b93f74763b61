//! Random mutations of the bundled scenario, vehicle and URDF files: byte flips, deleted,
//! duplicated and swapped lines, truncations, and numbers replaced by extremes (1e308, -0, NaN,
//! inf, 4294967295, ...). None may panic or abort: through the library's check and load path
//! (in-process, `check_file` and `RunModel::load`) every problem is an error, and through the
//! binary `airride check` exits 0 or 2 and `airride run` 0, 1 or 2.
//!
//! Deterministic: case `i` of a kind is built from a SplitMix64 stream seeded by the kind and
//! `i`, so a finding is reproduced by its case number (the mutated file is also kept under the
//! test's scratch directory, `findings/`). The in-process cases run in a child process (this
//! test binary, its ignored `fuzz_worker` test) under a 3 GB address-space limit, so that an
//! input that allocates without bound or overflows the stack is reported as a finding instead
//! of taking the machine or the test run down; a worker that dies is restarted after the case
//! that killed it.
//!
//! `AIRRIDE_FUZZ_CASES` sets the in-process cases per kind (default 10 000, CI's figure).

mod common;

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use airride_cli::check::check_file;
use airride_sim::RunModel;

/// In-process cases per file kind unless `AIRRIDE_FUZZ_CASES` says otherwise.
const DEFAULT_CASES: usize = 10_000;
/// Mutants through `airride check`, all kinds together.
const BINARY_CHECK_CASES: usize = 300;
/// Of those, how many are also run (the first that pass `check`, then any).
const BINARY_RUN_CASES: usize = 12;
/// Address-space limit of every child process [KiB].
const MEMORY_LIMIT_KIB: u64 = 3_000_000;
/// Longest a child may go without progress.
const CHILD_TIMEOUT: Duration = Duration::from_secs(120);

/// SplitMix64: a small deterministic generator, the same stream on every machine.
struct SplitMix(u64);

impl SplitMix {
    fn new(kind: Kind, case: u64) -> Self {
        Self(0xF1E5_0000_0000_0000 ^ ((kind as u64) << 40) ^ case.wrapping_mul(0x9E37_79B9))
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Scenario = 1,
    Vehicle = 2,
    Urdf = 3,
}

impl Kind {
    const ALL: [Kind; 3] = [Kind::Scenario, Kind::Vehicle, Kind::Urdf];

    fn name(self) -> &'static str {
        match self {
            Kind::Scenario => "scenario",
            Kind::Vehicle => "vehicle",
            Kind::Urdf => "urdf",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Numbers that break assumptions: overflow, signed zero, NaN and infinity (bare and as
/// strings), integer limits, subnormals, and values that are not numbers at all.
const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "\"NaN\"",
    "NaN",
    "\"inf\"",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "2147483648",
    "-1",
    "1e-308",
    "5e-324",
    "1e300",
    "1e9",
    "1e-9",
    "1_000_000",
    "0x7fffffff",
    "true",
    "\"\"",
    "[]",
    "{}",
];

/// Bytes a flip may write: TOML and XML structure, digits, signs.
const SPECIAL_BYTES: &[u8] = b"\"'=[]{},.\n#<>/0-e \\\t\x00\xff";

/// Spans of number-like tokens: a digit run not inside a word, with its sign, decimal point
/// and exponent.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            && (i == 0 || !(text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_'));
        if starts {
            let start = if i > 0 && text[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            let mut end = i;
            while end < text.len() && (text[end].is_ascii_digit() || b"._eE+-".contains(&text[end]))
            {
                end += 1;
            }
            spans.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    spans
}

/// Line spans (each with its newline).
fn line_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            spans.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        spans.push((start, text.len()));
    }
    spans
}

/// One to three random mutations of `text`.
fn mutate(rng: &mut SplitMix, mut text: Vec<u8>) -> Vec<u8> {
    let count = 1 + rng.below(3);
    for _ in 0..count {
        if text.is_empty() {
            text.extend_from_slice(b"x = 1\n");
        }
        match rng.below(10) {
            // A bit flip.
            0 => {
                let i = rng.below(text.len());
                text[i] ^= 1 << rng.below(8);
            }
            // A byte replaced by a structural one.
            1 => {
                let i = rng.below(text.len());
                text[i] = *rng.pick(SPECIAL_BYTES);
            }
            // A line deleted.
            2 => {
                let lines = line_spans(&text);
                let (a, b) = *rng.pick(&lines);
                text.drain(a..b);
            }
            // A line duplicated (a field or a section twice), next to itself or elsewhere.
            3 => {
                let lines = line_spans(&text);
                let (a, b) = *rng.pick(&lines);
                let mut line = text[a..b].to_vec();
                if !line.ends_with(b"\n") {
                    line.push(b'\n');
                }
                let at = if rng.below(2) == 0 {
                    b
                } else {
                    rng.pick(&lines).0
                };
                text.splice(at..at, line);
            }
            // Two lines swapped.
            4 => {
                let lines = line_spans(&text);
                let (x, y) = (*rng.pick(&lines), *rng.pick(&lines));
                let (first, second) = if x.0 <= y.0 { (x, y) } else { (y, x) };
                if first.1 <= second.0 {
                    let mut out = text[..first.0].to_vec();
                    out.extend_from_slice(&text[second.0..second.1]);
                    out.extend_from_slice(&text[first.1..second.0]);
                    out.extend_from_slice(&text[first.0..first.1]);
                    out.extend_from_slice(&text[second.1..]);
                    text = out;
                }
            }
            // Truncated.
            5 => {
                let at = rng.below(text.len());
                text.truncate(at);
            }
            // A number replaced by an extreme (three times as likely as the others).
            _ => {
                let numbers = number_spans(&text);
                if numbers.is_empty() {
                    continue;
                }
                let (a, b) = *rng.pick(&numbers);
                let extreme = rng.pick(EXTREMES).as_bytes().to_vec();
                text.splice(a..b, extreme);
            }
        }
    }
    text
}

/// The bundled files a kind mutates (paths relative to the repository).
fn sources(kind: Kind) -> Vec<PathBuf> {
    match kind {
        Kind::Scenario => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(common::repo().join("scenarios"))
                .expect("scenarios/")
                .map(|e| e.expect("entry").path())
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .map(|p| Path::new("scenarios").join(p.file_name().expect("name")))
                .collect();
            files.sort();
            assert!(files.len() >= 9, "the bundled scenarios: {files:?}");
            files
        }
        Kind::Vehicle => vec![PathBuf::from("vehicles/sedan.toml")],
        Kind::Urdf => vec![PathBuf::from("urdf/sedan.urdf")],
    }
}

/// Case `case` of `kind`: which file it mutates and the mutated bytes.
fn mutant(kind: Kind, case: u64) -> (PathBuf, Vec<u8>) {
    let mut rng = SplitMix::new(kind, case);
    let files = sources(kind);
    let source = rng.pick(&files).clone();
    let text = std::fs::read(common::repo().join(&source)).expect("bundled file");
    (source, mutate(&mut rng, text))
}

/// A scratch copy of the repository's scenarios/, vehicles/ and urdf/ under `name`, with the
/// probe files that lead each kind's mutant into a run:
/// - `scenarios/mutant.toml` (a mutated scenario);
/// - `vehicles/mutant.toml` (a mutated vehicle), run by `scenarios/probe-vehicle.toml`;
/// - `urdf/mutant.urdf` (a mutated URDF), named by `vehicles/probe-urdf.toml`, run by
///   `scenarios/probe-urdf.toml`.
struct Corpus {
    root: PathBuf,
    prefix: &'static str,
}

impl Corpus {
    fn new(name: &str, prefix: &'static str) -> Self {
        let root = common::fresh_dir("fuzz", name);
        for dir in ["scenarios", "vehicles", "urdf"] {
            std::fs::create_dir_all(root.join(dir)).expect("scratch");
            for entry in std::fs::read_dir(common::repo().join(dir)).expect("bundled dir") {
                let path = entry.expect("entry").path();
                if path.is_file() {
                    std::fs::copy(&path, root.join(dir).join(path.file_name().expect("name")))
                        .expect("copy");
                }
            }
        }
        std::fs::create_dir_all(root.join("findings")).expect("scratch");
        let corpus = Self { root, prefix };
        let step_steer = std::fs::read_to_string(corpus.root.join("scenarios/step-steer.toml"))
            .expect("step-steer");
        let sedan =
            std::fs::read_to_string(corpus.root.join("vehicles/sedan.toml")).expect("sedan");
        let replace_once = |text: &str, from: &str, to: &str| {
            assert_eq!(text.matches(from).count(), 1, "`{from}` once");
            text.replace(from, to)
        };
        let write = |rel: String, text: String| {
            std::fs::write(corpus.root.join(rel), text).expect("probe file");
        };
        write(
            format!("scenarios/{prefix}probe-vehicle.toml"),
            replace_once(
                &step_steer,
                "vehicle = \"../vehicles/sedan.toml\"",
                &format!("vehicle = \"../vehicles/{prefix}mutant.toml\""),
            ),
        );
        write(
            format!("vehicles/{prefix}probe-urdf.toml"),
            replace_once(
                &sedan,
                "urdf = \"../urdf/sedan.urdf\"",
                &format!("urdf = \"../urdf/{prefix}mutant.urdf\""),
            ),
        );
        write(
            format!("scenarios/{prefix}probe-urdf.toml"),
            replace_once(
                &step_steer,
                "vehicle = \"../vehicles/sedan.toml\"",
                &format!("vehicle = \"../vehicles/{prefix}probe-urdf.toml\""),
            ),
        );
        corpus
    }

    /// Where a kind's mutant is written.
    fn mutant_path(&self, kind: Kind) -> PathBuf {
        let p = self.prefix;
        self.root.join(match kind {
            Kind::Scenario => format!("scenarios/{p}mutant.toml"),
            Kind::Vehicle => format!("vehicles/{p}mutant.toml"),
            Kind::Urdf => format!("urdf/{p}mutant.urdf"),
        })
    }

    /// The file `airride check` is given for a kind's mutant (a URDF through its vehicle).
    fn checked_path(&self, kind: Kind) -> PathBuf {
        match kind {
            Kind::Urdf => self
                .root
                .join(format!("vehicles/{}probe-urdf.toml", self.prefix)),
            _ => self.mutant_path(kind),
        }
    }

    /// The scenario that runs a kind's mutant.
    fn scenario_path(&self, kind: Kind) -> PathBuf {
        let p = self.prefix;
        match kind {
            Kind::Scenario => self.mutant_path(kind),
            Kind::Vehicle => self.root.join(format!("scenarios/{p}probe-vehicle.toml")),
            Kind::Urdf => self.root.join(format!("scenarios/{p}probe-urdf.toml")),
        }
    }

    fn write_mutant(&self, kind: Kind, case: u64) -> PathBuf {
        let (_, bytes) = mutant(kind, case);
        let path = self.mutant_path(kind);
        std::fs::write(&path, bytes).expect("mutant");
        path
    }

    /// Keeps case `case`'s mutant for inspection; returns where.
    fn keep(&self, kind: Kind, case: u64) -> PathBuf {
        let (source, bytes) = mutant(kind, case);
        let ext = source.extension().and_then(|e| e.to_str()).unwrap_or("txt");
        let path = self
            .root
            .join("findings")
            .join(format!("{}-{case}.{ext}", kind.name()));
        std::fs::write(&path, bytes).expect("finding");
        path
    }
}

/// `program args` under the address-space limit, from the repository root.
fn limited(program: &Path, args: &[&str]) -> Command {
    let mut command = Command::new("sh");
    command
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_LIMIT_KIB} && exec \"$0\" \"$@\""
        ))
        .arg(program)
        .args(args)
        .current_dir(common::repo());
    command
}

/// Runs `command` to its end or the timeout; `None` if it had to be killed.
fn run_with_timeout(mut command: Command) -> Option<ExitStatus> {
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the child starts");
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            return Some(status);
        }
        if started.elapsed() > CHILD_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn describe(status: Option<ExitStatus>) -> String {
    use std::os::unix::process::ExitStatusExt;
    match status {
        None => format!("no end within {} s (killed)", CHILD_TIMEOUT.as_secs()),
        Some(s) => match (s.code(), s.signal()) {
            (Some(code), _) => format!("exit {code}"),
            (None, Some(signal)) => format!("killed by signal {signal}"),
            (None, None) => format!("{s}"),
        },
    }
}

/// What a panic said, and where (recorded by the worker's panic hook).
static LAST_PANIC: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// The in-process check of one case: every call must return, whatever it returns.
fn check_in_process(corpus: &Corpus, kind: Kind, case: u64) -> Result<(), String> {
    corpus.write_mutant(kind, case);
    let checked = corpus.checked_path(kind);
    let scenario = corpus.scenario_path(kind);
    let outcome = std::panic::catch_unwind(|| {
        let _ = check_file(&checked);
        if kind != Kind::Scenario {
            // `check_file` loads a clean scenario itself; a vehicle or URDF goes through a run
            // model too.
            let _ = RunModel::load(&scenario, &[]);
        }
    });
    outcome.map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned());
        let location = LAST_PANIC
            .lock()
            .ok()
            .and_then(|mut l| l.take())
            .unwrap_or_default();
        format!("{message} ({location})")
    })
}

/// The worker: runs cases `start..end` of a kind in this process, printing `case N` before
/// each and `panic N: ...` for each panic, then `done`. Started by the tests below.
#[test]
#[ignore = "started by the fuzz tests in a child process"]
fn fuzz_worker() {
    let spec = std::env::var("AIRRIDE_FUZZ_WORKER").expect("AIRRIDE_FUZZ_WORKER=kind:start:end");
    let parts: Vec<&str> = spec.split(':').collect();
    let kind = Kind::from_name(parts[0]).expect("a kind");
    let (start, end): (u64, u64) = (
        parts[1].parse().expect("start"),
        parts[2].parse().expect("end"),
    );
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = info.location().map(|l| l.to_string());
        }
    }));
    let corpus = Corpus::new(&format!("worker-{}", kind.name()), "");
    let mut out = std::io::stdout().lock();
    for case in start..end {
        writeln!(out, "case {case}").expect("stdout");
        out.flush().expect("stdout");
        if let Err(message) = check_in_process(&corpus, kind, case) {
            writeln!(out, "panic {case}: {}", message.replace('\n', " ")).expect("stdout");
        }
    }
    writeln!(out, "done").expect("stdout");
}

/// Runs `cases` in-process cases of `kind` in limited worker processes; returns the findings.
fn fuzz_in_process(kind: Kind, cases: u64) -> Vec<String> {
    let exe = std::env::current_exe().expect("this test binary");
    let corpus = Corpus::new(&format!("parent-{}", kind.name()), "");
    let mut findings = Vec::new();
    let mut next = 0;
    while next < cases {
        let mut command = limited(
            &exe,
            &[
                "fuzz_worker",
                "--exact",
                "--ignored",
                "--nocapture",
                "--test-threads=1",
            ],
        );
        command
            .env(
                "AIRRIDE_FUZZ_WORKER",
                format!("{}:{next}:{cases}", kind.name()),
            )
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null());
        let mut child = command.spawn().expect("the worker starts");
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = mpsc::channel();
        let reader = std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut current = None;
        let mut done = false;
        loop {
            match rx.recv_timeout(CHILD_TIMEOUT) {
                Ok(line) => {
                    if let Some(n) = line.strip_prefix("case ") {
                        current = n.parse::<u64>().ok();
                    } else if let Some(rest) = line.strip_prefix("panic ") {
                        let case: u64 = rest
                            .split(':')
                            .next()
                            .and_then(|n| n.parse().ok())
                            .unwrap_or(u64::MAX);
                        let kept = corpus.keep(kind, case);
                        findings.push(format!("panic: {rest} — input kept as {}", kept.display()));
                    } else if line == "done" {
                        done = true;
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    let _ = child.kill();
                    break;
                }
            }
        }
        let status = child.wait().ok();
        let _ = reader.join();
        if done && status.is_some_and(|s| s.success()) {
            break;
        }
        // The worker died (abort, signal, out of memory) or hung on `current`.
        let case = current.unwrap_or(next);
        let kept = corpus.keep(kind, case);
        findings.push(format!(
            "{} case {case}: the worker ended with {} — input kept as {}",
            kind.name(),
            describe(status),
            kept.display()
        ));
        next = case + 1;
    }
    findings
}

fn cases() -> u64 {
    std::env::var("AIRRIDE_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES as u64)
}

fn assert_no_findings(what: &str, findings: &[String]) {
    assert!(
        findings.is_empty(),
        "{what}: {} findings:\n{}",
        findings.len(),
        findings.join("\n")
    );
}

#[test]
fn mutated_scenarios_never_panic_in_check_or_load() {
    let findings = fuzz_in_process(Kind::Scenario, cases());
    assert_no_findings("scenario mutants", &findings);
}

#[test]
fn mutated_vehicles_never_panic_in_check_or_load() {
    let findings = fuzz_in_process(Kind::Vehicle, cases());
    assert_no_findings("vehicle mutants", &findings);
}

#[test]
fn mutated_urdfs_never_panic_in_check_or_load() {
    let findings = fuzz_in_process(Kind::Urdf, cases());
    assert_no_findings("URDF mutants", &findings);
}

/// The binary on mutants: `check` exits 0 or 2, never a signal; `run` 0, 1 or 2. Mutants of
/// this test are numbered from 1 000 000 (apart from the in-process cases).
#[test]
fn mutants_through_the_binary_exit_0_1_or_2_only() {
    let airride = Path::new(env!("CARGO_BIN_EXE_airride"));
    let corpus = Corpus::new("binary", "bin-");
    let mut findings = Vec::new();
    let mut to_run = Vec::new();
    let mut rejected = 0;
    for i in 0..BINARY_CHECK_CASES as u64 {
        let kind = Kind::ALL[(i % 3) as usize];
        let case = 1_000_000 + i;
        corpus.write_mutant(kind, case);
        let checked = corpus.checked_path(kind);
        let status = run_with_timeout(limited(
            airride,
            &["check", checked.to_str().expect("utf-8 path")],
        ));
        match status.and_then(|s| s.code()) {
            Some(0) => to_run.push((kind, case)),
            Some(2) => rejected += 1,
            _ => {
                let kept = corpus.keep(kind, case);
                findings.push(format!(
                    "`airride check` on {} case {case}: {} — input kept as {}",
                    kind.name(),
                    describe(status),
                    kept.display()
                ));
            }
        }
    }
    // Most mutants break a rule; some must still pass, or `run` below would only see rejects.
    assert!(
        rejected >= BINARY_CHECK_CASES / 3 && !to_run.is_empty(),
        "{rejected} rejected, {} accepted of {BINARY_CHECK_CASES}",
        to_run.len()
    );
    // Run the accepted ones first, then rejected ones, up to the handful.
    let mut extra =
        (0..BINARY_CHECK_CASES as u64).map(|i| (Kind::ALL[(i % 3) as usize], 1_000_000 + i));
    while to_run.len() < BINARY_RUN_CASES {
        let Some(c) = extra.next() else { break };
        if !to_run.contains(&c) {
            to_run.push(c);
        }
    }
    let csv = corpus.root.join("run.csv");
    for &(kind, case) in to_run.iter().take(BINARY_RUN_CASES) {
        corpus.write_mutant(kind, case);
        let scenario = corpus.scenario_path(kind);
        let _ = std::fs::remove_file(&csv);
        let status = run_with_timeout(limited(
            airride,
            &[
                "run",
                scenario.to_str().expect("utf-8 path"),
                "--set",
                "duration_secs=0.05",
                "--csv",
                csv.to_str().expect("utf-8 path"),
            ],
        ));
        match status.and_then(|s| s.code()) {
            Some(0) => assert!(
                csv.is_file(),
                "{} case {case}: exit 0 without the CSV",
                kind.name()
            ),
            Some(1 | 2) => assert!(
                !csv.exists(),
                "{} case {case}: a failed run left {}",
                kind.name(),
                csv.display()
            ),
            _ => {
                let kept = corpus.keep(kind, case);
                findings.push(format!(
                    "`airride run` on {} case {case}: {} — input kept as {}",
                    kind.name(),
                    describe(status),
                    kept.display()
                ));
            }
        }
    }
    assert_no_findings("binary", &findings);
}

/// The mutator does what it says: the same case gives the same bytes, cases differ, and the
/// mutants reach past the parser (some keep every rule, some break a rule that only the check
/// sees).
#[test]
fn mutants_are_deterministic_and_varied() {
    for kind in Kind::ALL {
        assert_eq!(mutant(kind, 17), mutant(kind, 17));
        let distinct: std::collections::BTreeSet<Vec<u8>> =
            (0..200).map(|c| mutant(kind, c).1).collect();
        assert!(
            distinct.len() > 190,
            "{}: {} distinct of 200",
            kind.name(),
            distinct.len()
        );
    }
    let corpus = Corpus::new("mutator", "mut-");
    let (mut clean, mut invalid) = (0, 0);
    for case in 0..200 {
        corpus.write_mutant(Kind::Scenario, case);
        let (_, problems) = check_file(&corpus.checked_path(Kind::Scenario));
        if problems.is_empty() {
            clean += 1;
        } else if problems.iter().any(|p| p.contains(" must ")) {
            // A field rule ("`field` = value must ..."), not a parse error.
            invalid += 1;
        }
    }
    assert!(
        clean >= 10 && invalid >= 10,
        "{clean} clean, {invalid} breaking a field rule"
    );
}
