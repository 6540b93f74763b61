//! The full car step, no output: microseconds per step, real-time factor, and the split by
//! stage. Runs the bundled step steer (80 km/h, 6 s at 1 ms) and prints the figures.
//!
//! `cargo bench -p airride-sim --bench car_step`

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use airride_sim::{RunModel, Simulation, StageTimes};

fn main() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/step-steer.toml");
    let model = Arc::new(RunModel::load(&scenario, &[]).expect("the bundled scenario loads"));
    let steps = (model.duration_secs / model.step_secs).round() as u32;

    // Whole runs, best of five (the machine is shared; the minimum is the least disturbed).
    let mut best = Duration::MAX;
    for _ in 0..5 {
        let mut sim = Simulation::new(Arc::clone(&model));
        let started = Instant::now();
        while !sim.is_finished() {
            std::hint::black_box(sim.step().expect("runs"));
        }
        best = best.min(started.elapsed());
    }
    let per_step_us = best.as_secs_f64() * 1e6 / f64::from(steps);
    println!(
        "car step ({steps} steps of {} ms, step-steer at 80 km/h)",
        model.step_secs * 1e3
    );
    println!(
        "  {per_step_us:.1} µs per step, real-time factor {:.1}",
        model.step_secs * 1e6 / per_step_us
    );

    // One profiled run: where the time goes.
    let mut sim = Simulation::new(Arc::clone(&model));
    let mut clock = StageTimes::default();
    while !sim.is_finished() {
        std::hint::black_box(sim.step_with(&mut clock).expect("runs"));
    }
    let total: f64 = clock.totals().map(|(_, t)| t.as_secs_f64()).sum();
    println!("  split (profiled run, timer overhead included):");
    for (stage, t) in clock.totals() {
        let us = t.as_secs_f64() * 1e6 / f64::from(steps);
        println!(
            "    {:<18} {us:6.2} µs  {:5.1} %",
            format!("{stage:?}"),
            100.0 * t.as_secs_f64() / total
        );
    }
}
