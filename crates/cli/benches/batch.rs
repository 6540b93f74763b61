//! A batch of 8 scripted maneuvers with 1 and with 2 threads: wall time and speed-up.
//!
//! `cargo bench -p airride-cli --bench batch`

use std::path::Path;
use std::time::Instant;

use airride_cli::batch::{Recording, combinations, run_all};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenarios: Vec<_> = ["step-steer", "braking", "bump", "paper-chicane"]
        .iter()
        .map(|s| root.join("scenarios").join(format!("{s}.toml")))
        .collect();
    let combos = combinations(
        &scenarios,
        &["hard".to_owned(), "multichamber".to_owned()],
        &[],
    );
    assert_eq!(combos.len(), 8);
    let out = std::env::temp_dir().join("airride-batch-bench");
    let overrides = vec![("duration_secs".to_owned(), "4.0".to_owned())];
    let mut best = [f64::INFINITY; 2];
    for _ in 0..3 {
        for (slot, jobs) in [1, 2].into_iter().enumerate() {
            let started = Instant::now();
            let rows = run_all(
                &combos,
                &overrides,
                jobs,
                &out,
                &Recording::default(),
                &|_| {},
            );
            assert!(rows.iter().all(|r| r.status == "ok"));
            best[slot] = best[slot].min(started.elapsed().as_secs_f64());
        }
    }
    let simulated = 8.0 * 4.0;
    println!("batch of 8 maneuvers × 4 s (best of 3):");
    println!(
        "  --jobs 1: {:.2} s ({:.1}× real time)",
        best[0],
        simulated / best[0]
    );
    println!(
        "  --jobs 2: {:.2} s ({:.1}× real time)",
        best[1],
        simulated / best[1]
    );
    println!("  speed-up on two cores: {:.2}×", best[0] / best[1]);
    let _ = std::fs::remove_dir_all(&out);
}
