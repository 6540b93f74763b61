//! Peak memory against simulated time: the ISO 4138 steady-state circle (a path-following
//! driver, one long held maneuver) run for 10 s, 100 s and 1000 s with a CSV, an MCAP file and a
//! Rerun `.rrd` written together, each run in its own process so that its peak resident set
//! (`VmHWM`) is its own. The goal: peak memory flat in run length (within 10 %) and under
//! 100 MB.
//!
//! `cargo bench --profile release -p airride-cli --bench memory`
//!
//! `AIRRIDE_MEMORY_EVERY_STEPS` sets the recording's `output.every_steps` (default 1: every
//! 1 ms step recorded, about 5 GB of files for the 1000 s run, removed after it);
//! `AIRRIDE_MEMORY_OUTPUTS` which outputs are written (default `csv,mcap,rrd`; empty: none).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Instant;

use airride_cli::runner::{Outputs, simulate};
use airride_sim::RunModel;

const CASE_VAR: &str = "AIRRIDE_MEMORY_CASE_SECS";
const DURATIONS_SECS: [u32; 3] = [10, 100, 1000];

fn main() {
    if let Ok(secs) = std::env::var(CASE_VAR) {
        run_case(&secs);
        return;
    }
    let exe = std::env::current_exe().expect("the bench binary's path");
    println!("peak memory of one run with CSV + MCAP + .rrd (steady-state circle, 1 ms steps)");
    println!("| simulated | wall time | peak RSS | files |");
    println!("|---|---|---|---|");
    let mut peaks = Vec::new();
    for secs in DURATIONS_SECS {
        let out = Command::new(&exe)
            .env(CASE_VAR, secs.to_string())
            .output()
            .expect("the bench binary runs itself");
        let text = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() {
            eprintln!(
                "{secs} s run failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            std::process::exit(1);
        }
        let field = |name: &str| -> f64 {
            text.lines()
                .find_map(|l| l.strip_prefix(name)?.trim().parse().ok())
                .unwrap_or(f64::NAN)
        };
        let (peak_kib, wall_secs, file_mb) =
            (field("peak_rss_kib"), field("wall_secs"), field("files_mb"));
        println!(
            "| {secs} s | {wall_secs:.1} s | {:.1} MB | {file_mb:.0} MB |",
            peak_kib / 1024.0
        );
        peaks.push(peak_kib);
    }
    let (lo, hi) = peaks.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    println!(
        "largest / smallest peak: {:.3} (goal <= 1.10); largest {:.1} MB (goal < 100 MB)",
        hi / lo,
        hi / 1024.0
    );
}

/// One run in this process, then its peak resident set.
fn run_case(secs: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario = root.join("scenarios/steady-state-circle.toml");
    let every = std::env::var("AIRRIDE_MEMORY_EVERY_STEPS").unwrap_or_else(|_| "1".into());
    let overrides = vec![
        ("duration_secs".to_owned(), secs.to_owned()),
        ("output.every_steps".to_owned(), every),
    ];
    let model = Arc::new(RunModel::load(&scenario, &overrides).expect("the bundled scenario"));
    let dir = std::env::temp_dir().join(format!("airride-memory-bench-{secs}"));
    let _ = std::fs::remove_dir_all(&dir);
    let wanted = std::env::var("AIRRIDE_MEMORY_OUTPUTS").unwrap_or_else(|_| "csv,mcap,rrd".into());
    let file = |name: &str| -> Option<PathBuf> {
        let kind = name.rsplit('.').next().unwrap_or_default();
        wanted.split(',').any(|w| w == kind).then(|| dir.join(name))
    };
    let outputs = Outputs {
        csv: file("run.csv"),
        rrd: file("run.rrd"),
        mcap: file("run.mcap"),
        ..Outputs::default()
    };
    let started = Instant::now();
    let outcome = simulate(&model, &outputs, |_, _| {}).expect("the run completes");
    let wall_secs = started.elapsed().as_secs_f64();
    let bytes: u64 = outcome
        .written
        .iter()
        .filter_map(|p| std::fs::metadata(p).ok())
        .map(|m| m.len())
        .sum();
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let peak_kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(f64::NAN);
    let _ = std::fs::remove_dir_all(&dir);
    println!("peak_rss_kib {peak_kib}");
    println!("wall_secs {wall_secs}");
    println!("files_mb {}", bytes as f64 / 1e6);
}
