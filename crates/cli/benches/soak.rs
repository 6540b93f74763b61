//! Soak benchmark: long and many runs of the real binary, reporting peak memory and every error.
//!
//! `cargo bench --profile release -p airride-cli --bench soak`
//!
//! 1. A 600 s drive on an ISO 8608 class D road (rough-road.toml at 80 km/h on 14 km of class D,
//!    a CSV of every 100th step), as one `airride run --json`.
//! 2. A 200-run random-parameter batch: each run one bundled scenario in a random valve mode
//!    with random but seeded `--set` values inside these documented ranges, 1–3 s long:
//!    - `duration_secs` 1–3, `step_secs` one of 0.5, 1, 2 ms, `seed` 0–2³²;
//!    - `initial.speed_kmh` 30–120, `road.friction` 0.5–1.2;
//!    - `controller.t1_n` 200–500 N with `controller.t2_n` 30–80 % of it;
//!    - `vehicle.damper.compression_n_s_per_m` and `rebound_n_s_per_m` 800–3000 N s/m;
//!    - `vehicle.air_spring.valve.port_diameter_m` 4–12 mm;
//!    - `vehicle.tire.vertical_stiffness_n_per_m` 150–350 kN/m.
//!
//!    Runs go two at a time (the runs are independent processes).
//!
//! Peak memory is each child's peak resident set (VmHWM of /proc/PID/status, sampled every
//! 5 ms until it exits). Every run that does not exit 0 is listed with its first error line. A
//! run stopped on a physical sanity limit (exit 1, "left its physical limits") is counted apart:
//! some random parameters do leave what the model can describe. Any other failure (a divergence,
//! exit 2 for an override the scenario does not take, a signal) is an error, and the bench then
//! exits 1.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const BATCH_RUNS: u64 = 200;
const BATCH_THREADS: usize = 2;

/// SplitMix64: the batch's parameters are the same on every machine.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[(self.next_u64() % items.len() as u64) as usize]
    }
}

/// What one child did.
struct Finished {
    code: Option<i32>,
    peak_rss_kib: u64,
    wall_secs: f64,
    stdout: String,
    stderr: String,
}

/// Peak resident set of `pid` so far [KiB], if it is still running.
fn vm_hwm_kib(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// Runs `airride args` from the repository root, sampling its peak memory.
fn airride(args: &[String]) -> Finished {
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_airride"))
        .args(args)
        .current_dir(repo())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let pid = child.id();
    let mut out = child.stdout.take().expect("piped");
    let mut err = child.stderr.take().expect("piped");
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let mut peak = 0;
    let status = loop {
        if let Some(kib) = vm_hwm_kib(pid) {
            peak = peak.max(kib);
        }
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Finished {
        code: status.code(),
        peak_rss_kib: peak,
        wall_secs: started.elapsed().as_secs_f64(),
        stdout: out_reader.join().unwrap_or_default(),
        stderr: err_reader.join().unwrap_or_default(),
    }
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn mib(kib: u64) -> f64 {
    kib as f64 / 1024.0
}

fn first_error(stderr: &str) -> String {
    stderr
        .lines()
        .find(|l| l.starts_with("error"))
        .or_else(|| stderr.lines().next())
        .unwrap_or("(no message)")
        .to_owned()
}

fn long_drive() -> bool {
    let csv = std::env::temp_dir().join(format!("airride-soak-{}.csv", std::process::id()));
    let args: Vec<String> = [
        "run",
        "scenarios/rough-road.toml",
        "--set",
        "road.class=D",
        "--set",
        "road.length_m=14000",
        "--set",
        "duration_secs=600",
        "--set",
        "output.every_steps=100",
        "--json",
        "--csv",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .chain([csv.display().to_string()])
    .collect();
    let f = airride(&args);
    let rows = std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count().saturating_sub(1));
    let _ = std::fs::remove_file(&csv);
    println!(
        "soak/600 s class D drive: exit {:?}, peak RSS {:.1} MiB, wall {:.1} s (real-time factor \
         {:.1}), {rows} CSV rows",
        f.code,
        mib(f.peak_rss_kib),
        f.wall_secs,
        600.0 / f.wall_secs.max(1e-9)
    );
    if f.code != Some(0) {
        println!("  error: {}", first_error(&f.stderr));
        return false;
    }
    // The JSON row has the run's status.
    if !f.stdout.contains("\"status\": \"ok\"") {
        println!("  the summary is not ok:\n{}", f.stdout);
        return false;
    }
    true
}

const SCENARIOS: [&str; 9] = [
    "braking",
    "bump",
    "double-lane-change",
    "mixed-brake-turn",
    "paper-braking",
    "paper-chicane",
    "rough-road",
    "steady-state-circle",
    "step-steer",
];
const VALVES: [&str; 5] = ["soft", "hard", "basic", "paper", "multichamber"];

/// Run `i` of the batch: its arguments, seeded by `i`.
fn batch_run(i: u64) -> Vec<String> {
    let mut rng = SplitMix(0x50A4_0000 + i);
    let scenario = rng.pick(&SCENARIOS);
    let valves = rng.pick(&VALVES);
    let t1 = rng.uniform(200.0, 500.0);
    let sets = [
        format!("duration_secs={:.3}", rng.uniform(1.0, 3.0)),
        format!("step_secs={}", rng.pick(&[0.0005, 0.001, 0.002])),
        format!("seed={}", rng.next_u64() >> 32),
        format!("initial.speed_kmh={:.2}", rng.uniform(30.0, 120.0)),
        format!("road.friction={:.3}", rng.uniform(0.5, 1.2)),
        format!("controller.t1_n={t1:.1}"),
        format!("controller.t2_n={:.1}", t1 * rng.uniform(0.3, 0.8)),
        format!(
            "vehicle.damper.compression_n_s_per_m={:.0}",
            rng.uniform(800.0, 3000.0)
        ),
        format!(
            "vehicle.damper.rebound_n_s_per_m={:.0}",
            rng.uniform(800.0, 3000.0)
        ),
        format!(
            "vehicle.air_spring.valve.port_diameter_m={:.5}",
            rng.uniform(0.004, 0.012)
        ),
        format!(
            "vehicle.tire.vertical_stiffness_n_per_m={:.0}",
            rng.uniform(150e3, 350e3)
        ),
    ];
    let mut args = vec![
        "run".to_owned(),
        format!("scenarios/{scenario}.toml"),
        "--valves".to_owned(),
        (*valves).to_owned(),
        "--json".to_owned(),
    ];
    for s in sets {
        args.push("--set".to_owned());
        args.push(s);
    }
    args
}

fn random_batch() -> bool {
    let next = Mutex::new(0_u64);
    let results: Mutex<Vec<(u64, Vec<String>, Finished)>> = Mutex::new(Vec::new());
    let started = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..BATCH_THREADS {
            scope.spawn(|| {
                loop {
                    let i = {
                        let mut n = next.lock().expect("counter");
                        let i = *n;
                        *n += 1;
                        i
                    };
                    if i >= BATCH_RUNS {
                        break;
                    }
                    let args = batch_run(i);
                    let f = airride(&args);
                    results.lock().expect("results").push((i, args, f));
                }
            });
        }
    });
    let mut results = results.into_inner().expect("results");
    results.sort_by_key(|r| r.0);
    let mut peaks: Vec<u64> = results.iter().map(|r| r.2.peak_rss_kib).collect();
    peaks.sort_unstable();
    let ok = results.iter().filter(|r| r.2.code == Some(0)).count();
    println!(
        "soak/random batch: {} runs on {BATCH_THREADS} threads in {:.1} s; {ok} ok; peak RSS \
         median {:.1} MiB, max {:.1} MiB",
        results.len(),
        started.elapsed().as_secs_f64(),
        mib(peaks[peaks.len() / 2]),
        mib(*peaks.last().unwrap_or(&0)),
    );
    for (i, args, f) in &results {
        if f.code != Some(0) {
            println!(
                "  run {i} (exit {:?}): {}\n    airride {}",
                f.code,
                first_error(&f.stderr),
                args.join(" ")
            );
        }
    }
    // A run stopped on a physical sanity limit is a correct, named outcome of some random
    // parameters (e.g. full throttle on a wet road: the model has no traction control, gearbox or
    // rev limiter, and the rear wheels spin to several times the road speed); anything else that
    // is not exit 0 is an error.
    let limited = results
        .iter()
        .filter(|r| r.2.code == Some(1) && r.2.stderr.contains("left its physical limits"))
        .count();
    println!(
        "soak/random batch: {limited} stopped on a physical limit, {} other errors",
        results.len() - ok - limited
    );
    ok + limited == results.len()
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument runs only the matching part.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let wanted = |name: &str| filter.as_deref().is_none_or(|f| name.contains(f));
    let mut ok = true;
    if wanted("drive") {
        ok &= long_drive();
    }
    if wanted("batch") {
        ok &= random_batch();
    }
    if !ok {
        std::process::exit(1);
    }
}
