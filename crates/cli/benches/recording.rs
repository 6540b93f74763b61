//! What recording costs: a 20 s scripted maneuver (the paper's chicane with the multichamber
//! controller) without outputs, with a CSV, with a Rerun `.rrd`, with MCAP, and with both, every
//! step recorded and the car posed at every step. Wall time per run (best of 5), overhead over
//! the run without recording, and file sizes. The goal: recording at full rate costs at most
//! 50 % over the run without it.
//!
//! `cargo bench -p airride-cli --bench recording`

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use airride_cli::runner::{Outputs, simulate};
use airride_sim::RunModel;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario = root.join("scenarios/paper-chicane.toml");
    let overrides = vec![("duration_secs".to_owned(), "20".to_owned())];
    let model = Arc::new(RunModel::load(&scenario, &overrides).expect("the bundled scenario"));
    let dir = std::env::temp_dir().join("airride-recording-bench");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch");
    let file = |name: &str| Some(dir.join(name));
    let cases: [(&str, Outputs); 5] = [
        ("no recording", Outputs::default()),
        (
            "CSV",
            Outputs {
                csv: file("run.csv"),
                ..Outputs::default()
            },
        ),
        (
            ".rrd",
            Outputs {
                rrd: file("run.rrd"),
                ..Outputs::default()
            },
        ),
        (
            "MCAP",
            Outputs {
                mcap: file("run.mcap"),
                ..Outputs::default()
            },
        ),
        (
            ".rrd + MCAP",
            Outputs {
                rrd: file("both.rrd"),
                mcap: file("both.mcap"),
                ..Outputs::default()
            },
        ),
    ];
    let mut best = [f64::INFINITY; 5];
    for _ in 0..5 {
        for (slot, (_, outputs)) in cases.iter().enumerate() {
            let started = Instant::now();
            let outcome = simulate(&model, outputs, |_, _| {}).expect("the run completes");
            best[slot] = best[slot].min(started.elapsed().as_secs_f64());
            assert_eq!(outcome.written.len(), outputs.files().len());
        }
    }
    let size = |p: &Option<PathBuf>| {
        p.as_ref()
            .and_then(|p| std::fs::metadata(p).ok())
            .map_or(0.0, |m| m.len() as f64 / 1e6)
    };
    println!("20 s chicane at 1 ms steps, every step recorded and posed (best of 5, wall time):");
    for (slot, (name, outputs)) in cases.iter().enumerate() {
        let mb: f64 = [&outputs.csv, &outputs.rrd, &outputs.mcap]
            .into_iter()
            .map(size)
            .sum();
        println!(
            "  {name:<13} {:6.3} s  ({:5.1}× real time)  overhead {:+6.1} %  {mb:6.1} MB",
            best[slot],
            20.0 / best[slot],
            100.0 * (best[slot] / best[0] - 1.0),
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
