//! `airride`: run scripted maneuvers on the multichamber-suspension sedan.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use airride_record::CsvWriter;
use airride_sim::indexes::{self, RunIndexes};
use airride_sim::{
    Corner, RunModel, RunSummary, SimError, Simulation, StepRecord, Summarizer, ValveMode,
};
use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser, Debug)]
#[command(
    name = "airride",
    version,
    about = "3D vehicle dynamics of multichamber air suspensions"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run one scenario and print a summary.
    #[command(after_help = "Examples:\n  airride run scenarios/step-steer.toml\n  \
        airride run scenarios/bump.toml --valves hard --csv out/bump-hard.csv\n  \
        airride run scenarios/step-steer.toml --set driver.steering.steering_wheel_deg=-60")]
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Override the scenario's valve mode.
        #[arg(long, value_enum)]
        valves: Option<Valves>,
        /// Write one CSV row per recorded step here (overrides the scenario's `output.csv`).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Override a scenario field (`driver.speed.target_kmh=60`) or, with a `vehicle.`
        /// prefix, a vehicle field (`vehicle.damper.rebound_n_s_per_m=2000`). Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Valves {
    /// Every valve open: the soft spring.
    Soft,
    /// Every valve closed: the hard spring.
    Hard,
    /// The basic hardening logic: close above T1, open below T2.
    Basic,
    /// The paper's multichamber logic as published.
    Paper,
    /// airride's multichamber logic (early inversion detection, stroke-timed re-close).
    Multichamber,
}

impl From<Valves> for ValveMode {
    fn from(v: Valves) -> Self {
        match v {
            Valves::Soft => ValveMode::Soft,
            Valves::Hard => ValveMode::Hard,
            Valves::Basic => ValveMode::Basic,
            Valves::Paper => ValveMode::Paper,
            Valves::Multichamber => ValveMode::Multichamber,
        }
    }
}

/// Exit codes: 0 success, 1 the run failed (diverged, output not written), 2 bad input.
fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            scenario,
            valves,
            csv,
            overrides,
        } => run(scenario, valves, csv, overrides),
    }
}

fn parse_overrides(raw: &[String]) -> Result<Vec<(String, String)>, String> {
    raw.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_owned(), v.trim().to_owned())),
            _ => Err(format!(
                "--set `{s}`: expected KEY=VALUE, e.g. --set driver.speed.target_kmh=60"
            )),
        })
        .collect()
}

fn run(
    scenario: PathBuf,
    valves: Option<Valves>,
    csv: Option<PathBuf>,
    overrides: Vec<String>,
) -> ExitCode {
    let overrides = match parse_overrides(&overrides) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut model = match RunModel::load(&scenario, &overrides) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!(
                "hint: `airride run --help` shows the options; the bundled files in scenarios/ and vehicles/ are worked examples"
            );
            return ExitCode::from(2);
        }
    };
    if let Some(v) = valves {
        model = match model.with_valves(v.into()) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
    }
    let csv_path = csv.or_else(|| model.csv_path.clone());
    let model = Arc::new(model);
    let started = Instant::now();
    match simulate(&model, csv_path.as_ref()) {
        Ok((summary, indexes)) => {
            print_summary(
                &model,
                &summary,
                started.elapsed().as_secs_f64(),
                csv_path.as_ref(),
            );
            print_indexes(&indexes);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            if matches!(e, RunError::Sim(SimError::Diverged { .. })) {
                eprintln!(
                    "hint: a smaller step (--set step_secs=0.0005) or a milder maneuver may help; no output was written"
                );
            }
            ExitCode::from(1)
        }
    }
}

#[derive(Debug)]
enum RunError {
    Sim(SimError),
    Record(airride_record::RecordError),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => e.fmt(f),
            RunError::Record(e) => e.fmt(f),
        }
    }
}

fn simulate(
    model: &Arc<RunModel>,
    csv: Option<&PathBuf>,
) -> Result<(RunSummary, RunIndexes), RunError> {
    let mut sim = Simulation::new(Arc::clone(model)).map_err(RunError::Sim)?;
    let mut writer = csv
        .map(|p| CsvWriter::create(p))
        .transpose()
        .map_err(RunError::Record)?;
    let mut summary = Summarizer::new(model.duration_secs);
    let every = u64::from(model.record_every_steps);
    let mut step = 0_u64;
    let (_, total) = sim.progress();
    let mut records: Vec<StepRecord> = Vec::with_capacity(total as usize);
    while !sim.is_finished() {
        let record = sim.step().map_err(RunError::Sim)?;
        step += 1;
        summary.add(record);
        records.push(*record);
        if let Some(w) = writer.as_mut()
            && step.is_multiple_of(every)
        {
            w.write(record).map_err(RunError::Record)?;
        }
    }
    if let Some(w) = writer {
        w.finish().map_err(RunError::Record)?;
    }
    Ok((
        summary.finish(),
        indexes::compute(&records, model.step_secs),
    ))
}

fn print_indexes(ix: &RunIndexes) {
    let deg = |v: Option<f64>| {
        v.map_or("   -   ".to_owned(), |v| {
            format!("{:7.3} deg", v.to_degrees())
        })
    };
    let acc = |v: Option<f64>| v.map_or("   -   ".to_owned(), |v| format!("{v:7.3} m/s2"));
    println!(
        "  indexes  J_roll {} ({} phases)  J_pitch {}",
        deg(ix.j_roll_rad),
        ix.roll_phases,
        deg(ix.j_pitch_rad)
    );
    println!(
        "           J_z {}  (front axle {}, rear axle {})  Wk rms {}",
        acc(ix.j_z_mps2),
        acc(ix.j_z_front_mps2),
        acc(ix.j_z_rear_mps2),
        acc(ix.weighted_rms_az_mps2)
    );
    let switches: Vec<String> = Corner::ALL
        .iter()
        .map(|&c| {
            let s = ix.switches[c];
            format!("{c} {}/{}", s.closings, s.openings)
        })
        .collect();
    println!(
        "  valves   closings/openings {}   largest kick {:.0} N",
        switches.join("  "),
        ix.max_kick_n
    );
}

fn print_summary(model: &RunModel, s: &RunSummary, wall_secs: f64, csv: Option<&PathBuf>) {
    println!(
        "{} ({} valves, {:.1} s at {} ms steps)",
        model.name,
        model.valves.name(),
        s.duration_secs,
        model.step_secs * 1e3
    );
    println!(
        "  roll      peak {:7.3} deg   steady {:7.3} deg",
        s.peak_roll_rad.to_degrees(),
        s.steady_roll_rad.to_degrees()
    );
    println!(
        "  pitch     peak {:7.3} deg   steady {:7.3} deg",
        s.peak_pitch_rad.to_degrees(),
        s.steady_pitch_rad.to_degrees()
    );
    println!(
        "  lateral   peak {:7.3} m/s2  steady {:7.3} m/s2",
        s.peak_ay_mps2, s.steady_ay_mps2
    );
    println!(
        "  longit.   peak {:7.3} m/s2  final speed {:.1} km/h",
        s.peak_ax_mps2,
        s.final_speed_mps * 3.6
    );
    println!(
        "  (steady = mean over the last {:.1} s)",
        s.steady_window_secs
    );
    println!(
        "  run time {:.2} s, real-time factor {:.1}",
        wall_secs,
        s.duration_secs / wall_secs.max(1e-9)
    );
    if let Some(p) = csv {
        println!("  wrote {}", p.display());
    }
}
