//! `airride`: run scripted maneuvers on the multichamber-suspension sedan.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use airride_cli::runner::{Outcome, Outputs, RunError};
use airride_control::Registry;
use airride_sim::indexes::RunIndexes;
use airride_sim::{Corner, RunModel, RunSummary, SimError};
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
        airride run scenarios/step-steer.toml --set driver.steering.steering_wheel_deg=-60\n  \
        airride run scenarios/paper-chicane.toml --rrd out/chicane.rrd      # then: rerun out/chicane.rrd\n  \
        airride run scenarios/paper-chicane.toml --connect                  # into a running `rerun` viewer\n  \
        airride run scenarios/double-lane-change.toml --mcap out/dlc.mcap   # Foxglove or Rerun\n\n\
        Recordings hold the car in 3D (URDF visuals posed every recorded step, or at --pose-rate-hz),\n\
        the road, the path and gates, the tire forces as arrows, and every CSV signal on the\n\
        simulated-time timeline; .rrd files open with a layout of the car beside roll and pitch.")]
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Override the scenario's valve strategy (`airride strategies` lists them).
        #[arg(long, value_name = "STRATEGY")]
        valves: Option<String>,
        /// Write one CSV row per recorded step here (overrides the scenario's `output.csv`).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Override a scenario field (`driver.speed.target_kmh=60`) or, with a `vehicle.`
        /// prefix, a vehicle field (`vehicle.damper.rebound_n_s_per_m=2000`). Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Write a Rerun recording here (.rrd).
        #[arg(long)]
        rrd: Option<PathBuf>,
        /// Stream the recording to a running Rerun viewer: HOST:PORT or a
        /// rerun+http://HOST:PORT/proxy URL (default 127.0.0.1:9876, where `rerun` listens).
        #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "")]
        connect: Option<String>,
        /// Write an MCAP recording here (Foxglove protobuf schemas).
        #[arg(long)]
        mcap: Option<PathBuf>,
        /// Pose the car in .rrd and MCAP recordings at this rate (default: every recorded step).
        #[arg(long, value_name = "HZ")]
        pose_rate_hz: Option<f64>,
        /// Print the summary and indexes as one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Lift a physical sanity limit for a study (repeatable), as `limits.allow` does.
        #[arg(long = "allow", value_enum, value_name = "LIMIT")]
        allow: Vec<Allow>,
    },
    /// Run every combination of scenarios, valve modes and swept parameters on N threads.
    #[command(
        after_help = "Examples:\n  airride batch scenarios/paper-chicane.toml scenarios/paper-braking.toml \\\n      --valves soft,hard,basic,paper,multichamber --out out/paper\n  \
        airride batch scenarios/paper-chicane.toml --valves multichamber \\\n      --sweep controller.t1_n=200,300,400 --jobs 2 --out out/t1\n  \
        airride batch scenarios/*.toml --shard 2/3 --out out/shard2   # then: airride merge --out out/all out/shard*\n\n\
        airride batch scenarios/paper-*.toml --valves hard,multichamber --rrd-dir out/rrd --mcap-dir out/mcap --out out/rec\n\n\
        Writes OUT/summary.csv, OUT/summary.json, OUT/summary.md and OUT/runs/<id>.csv (and <id>.rrd,\n\
        <id>.mcap in the recording folders). A failed run is reported in the summary with its error;\n\
        the others complete; the exit code is then 1."
    )]
    Batch {
        /// Scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// Valve strategies to run each scenario with (comma-separated; `airride strategies`
        /// lists them); default: the scenario's own.
        #[arg(long, value_delimiter = ',', value_name = "STRATEGY,...")]
        valves: Vec<String>,
        /// A parameter and its values, `KEY=V1,V2,...`; repeatable (every combination is run).
        #[arg(long = "sweep", value_name = "KEY=V1,V2,...")]
        sweeps: Vec<String>,
        /// Overrides applied to every run, as for `run --set`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// Threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only the K-th of N deterministic slices of the combinations (1-based).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Write each run's Rerun recording to DIR/<id>.rrd.
        #[arg(long, value_name = "DIR")]
        rrd_dir: Option<PathBuf>,
        /// Write each run's MCAP recording to DIR/<id>.mcap.
        #[arg(long, value_name = "DIR")]
        mcap_dir: Option<PathBuf>,
        /// Pose rate of the recordings' 3D car (default: every recorded step).
        #[arg(long, value_name = "HZ")]
        pose_rate_hz: Option<f64>,
        /// Lift a physical sanity limit in every run (repeatable), as `limits.allow` does.
        #[arg(long = "allow", value_enum, value_name = "LIMIT")]
        allow: Vec<Allow>,
    },
    /// Join the outputs of sharded batches (or of a sharded suite run) into the unsharded
    /// run's outputs.
    #[command(
        after_help = "Examples:\n  airride merge --out out/all out/shard1 out/shard2 out/shard3\n  \
        airride merge --out out/handling out/s1 out/s2   # shards of airride suite --shard K/N"
    )]
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged summary (and copies of the runs' CSVs).
        #[arg(long)]
        out: PathBuf,
    },
    /// Run one scenario with every valve mode and compare the indexes (table and figures).
    #[command(
        after_help = "Examples:\n  airride compare scenarios/paper-chicane.toml --out out/chicane\n  \
        airride compare scenarios/paper-braking.toml --out out/braking --set controller.t1_n=250\n  \
        airride compare scenarios/step-steer.toml --out out/step --set duration_secs=4\n\n\
        Runs soft, hard, basic, paper and multichamber; prints the table and writes OUT/compare.md,\n\
        OUT/compare.csv (every index per mode and normalized by hard), OUT/compare-roll.{png,svg}\n\
        (roll against time, every mode) and OUT/compare-indexes.{png,svg} (the indexes normalized\n\
        by hard)."
    )]
    Compare {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Overrides applied to every run, as for `run --set`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
    /// Regenerate the paper's figures from the simulator (PNG and SVG).
    #[command(after_help = "Examples:\n  airride report --out out/report\n  \
        airride report --out out/report --scenarios path/to/scenarios\n\n\
        Writes OUT/elastic-maps (one corner's soft and hard maps, the shift after closing at +20 mm\n\
        and the kick of opening there), OUT/braking (paper-braking: load transfer with T1/T2,\n\
        stroke, pitch, A_z), OUT/chicane (paper-chicane: load transfer, stroke with the valve's\n\
        closings and openings, roll against full hard) and OUT/indexes (J_roll, J_pitch, J_z of\n\
        basic, paper and multichamber normalized by full hard), each as .png and .svg.")]
    Report {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// The directory holding paper-braking.toml and paper-chicane.toml.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
    },
    /// Run a maneuver suite with several valve strategies and compare them (tables, heatmaps).
    #[command(
        after_help = "Examples:\n  airride suite suites/handling.toml --out out/handling\n  \
        airride suite suites/handling.toml --valves hard,basic,multichamber --jobs 2 --out out/h\n  \
        airride suite holdout/holdout.toml --out out/holdout\n  \
        airride suite suites/handling.toml --shard 2/3 --out out/s2   # then: airride merge --out out/all out/s*\n\n\
        Writes OUT/summary.csv (every figure per scenario and strategy, and each normalized by hard\n\
        and by basic), OUT/summary.json, OUT/summary.md and the heatmaps OUT/heatmap-roll.{png,svg}\n\
        (peak roll / hard) and OUT/heatmap-comfort.{png,svg} (Wk rms / basic)."
    )]
    Suite {
        /// The suite file (TOML).
        suite: PathBuf,
        /// Valve strategies (comma-separated); default: the suite's `valves`, else every one.
        #[arg(long, value_delimiter = ',', value_name = "STRATEGY,...")]
        valves: Vec<String>,
        /// Overrides applied to every run, as for `run --set` (`controller.t1_n=250`).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
        /// A strategy parameter and its values, `KEY=V1,V2,...`; repeatable. Every combination
        /// is run for every strategy but the references (hard and basic, run once each), and
        /// OUT/front.csv and OUT/front-{kick,wk}.{png,svg} show the handling–comfort front.
        #[arg(long = "sweep", value_name = "KEY=V1,V2,...")]
        sweeps: Vec<String>,
        /// Threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only the K-th of N deterministic slices of the runs (1-based) and write
        /// OUT/suite-shard.json; `airride merge` joins the shards into the whole run's outputs.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
    /// Measure what a step costs on this machine: µs per step by stage, every bundled
    /// scenario's real-time factor, the two-core suite speed-up, each recording format's
    /// overhead and the peak memory.
    #[command(
        after_help = "Examples:\n  airride bench\n  airride bench --json > bench.json\n\n\
        Takes about a minute; wall-clock figures, so run it on an idle machine."
    )]
    Bench {
        /// The bundled scenarios' directory.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
    },
    /// List the valve strategies, their parameters (`[controller]` keys) and defaults.
    #[command(
        after_help = "Examples:\n  airride strategies\n  airride strategies --json\n\n\
        A scenario picks one with `valves = \"NAME\"` (or `--valves NAME`) and sets its parameters\n\
        in `[controller]` (or `--set controller.KEY=VALUE`); keys other strategies read are ignored."
    )]
    Strategies {
        /// Print them as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Check vehicle and scenario files and print every problem found.
    #[command(after_help = "Example:\n  airride check vehicles/sedan.toml scenarios/*.toml")]
    Check {
        /// Files to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// A physical sanity limit `--allow` lifts.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum Allow {
    /// |roll| and |pitch| (`limits.max_roll_deg`, `limits.max_pitch_deg`).
    Rollover,
    /// Tire surface speed against road speed (`limits.wheel_spin_*`).
    WheelSpin,
    /// The body's acceleration (`limits.max_body_accel_g`).
    Acceleration,
    /// |x|, |y|, |z| of the car (`limits.max_position_m`).
    Position,
}

/// `overrides` followed by the ones that lift each `allow`ed limit (set to `inf`, so a
/// scenario's own `limits.allow` list is kept).
fn with_allowed(mut overrides: Vec<String>, allow: &[Allow]) -> Vec<String> {
    use airride_spec::LimitName;
    for a in allow {
        let name = match a {
            Allow::Rollover => LimitName::Rollover,
            Allow::WheelSpin => LimitName::WheelSpin,
            Allow::Acceleration => LimitName::Acceleration,
            Allow::Position => LimitName::Position,
        };
        overrides.extend(
            name.lifting_overrides()
                .iter()
                .map(|(k, v)| format!("{k}={v}")),
        );
    }
    overrides
}

/// `airride suite`.
fn run_suite(
    path: &std::path::Path,
    valves: Vec<String>,
    overrides: &[String],
    sweeps: &[String],
    jobs: Option<usize>,
    shard: Option<&str>,
    out: &std::path::Path,
) -> ExitCode {
    use airride_cli::batch::{Shard, Sweep};
    use airride_cli::suite::{self, Suite};
    let registry = Arc::new(Registry::bundled());
    let shard = match shard.map(Shard::parse).transpose() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let overrides = match parse_overrides(overrides) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let suite = match Suite::load(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let strategies = if !valves.is_empty() {
        valves
    } else if !suite.valves.is_empty() {
        suite.valves.clone()
    } else {
        registry.names().into_iter().map(str::to_owned).collect()
    };
    if let Some(e) = unknown_strategy(&registry, &strategies) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let sweeps: Vec<Sweep> = match sweeps.iter().map(|s| Sweep::parse(s)).collect() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let plans = suite::plans(&strategies, &sweeps);
    // Every scenario compiles with every column before the first run.
    for (scenario, _) in &suite.scenarios {
        let checked = plans.iter().try_for_each(|plan| {
            let all = plan.overrides_after(&overrides);
            RunModel::load_in(scenario, &all, Arc::clone(&registry))
                .and_then(|m| m.with_valves(&plan.strategy).map(drop))
        });
        if let Err(e) = checked {
            eprintln!("error: {e} (in suite {})", path.display());
            return ExitCode::from(2);
        }
    }
    let jobs = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
        .max(1);
    if let Some(shard) = shard {
        return run_suite_shard(&suite, &plans, &overrides, &registry, jobs, shard, out);
    }
    let total = (suite.scenarios.len() * plans.len()) as u64;
    let bar = progress_bar(
        total,
        true,
        "{bar:40} {pos}/{len} runs ({elapsed}, {eta} left)",
    );
    let started = Instant::now();
    let rows = suite::run_plans(&suite, &plans, &overrides, &registry, jobs, &|done, _| {
        bar.set_position(done as u64)
    });
    bar.finish_and_clear();
    if let Some(signal) = airride_cli::interrupt::requested() {
        eprintln!("interrupted: no summary written");
        return ExitCode::from(128 + signal as u8);
    }
    let code = write_suite(out, &suite, &plans, &rows);
    eprintln!(
        "{} runs in {:.1} s on {jobs} threads",
        rows.len(),
        started.elapsed().as_secs_f64()
    );
    code
}

/// The outputs of a whole suite run (the summary, the heatmaps, the front when a column has
/// swept settings), printed as `airride suite` prints them: 0 if every run is ok, 1 if one
/// failed or a file could not be written.
fn write_suite(
    out: &std::path::Path,
    suite: &airride_cli::suite::Suite,
    plans: &[airride_cli::suite::Plan],
    rows: &[airride_cli::suite::SuiteRow],
) -> ExitCode {
    use airride_cli::suite;
    let labels: Vec<String> = plans.iter().map(|p| p.label.clone()).collect();
    let swept = plans.iter().any(|p| !p.overrides.is_empty());
    let written = suite::write(out, suite, &labels, rows).and_then(|mut files| {
        if swept {
            files.extend(suite::write_front(
                out,
                suite,
                &suite::front(suite, plans, rows),
            )?);
        }
        Ok(files)
    });
    match written {
        Ok(files) => {
            print!("{}", suite::to_markdown(suite, rows));
            for f in files {
                println!("wrote {}", f.display());
            }
            if rows.iter().all(|r| r.status == "ok") {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// `airride suite … --shard K/N`: this shard's runs into OUT/suite-shard.json, nothing else.
fn run_suite_shard(
    suite: &airride_cli::suite::Suite,
    plans: &[airride_cli::suite::Plan],
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
    jobs: usize,
    shard: airride_cli::batch::Shard,
    out: &std::path::Path,
) -> ExitCode {
    use airride_cli::suite::{self, SuiteShard};
    let total = suite.scenarios.len() * plans.len();
    let mine = (0..total).filter(|&i| shard.holds(i)).count();
    let bar = progress_bar(
        mine as u64,
        true,
        "{bar:40} {pos}/{len} runs ({elapsed}, {eta} left)",
    );
    let started = Instant::now();
    let rows = suite::run_shard(
        suite,
        plans,
        overrides,
        registry,
        jobs,
        shard,
        &|done, _| bar.set_position(done as u64),
    );
    bar.finish_and_clear();
    if let Some(signal) = airride_cli::interrupt::requested() {
        eprintln!("interrupted: no shard written");
        return ExitCode::from(128 + signal as u8);
    }
    let failed = rows.iter().any(|(_, r)| r.status != "ok");
    let file = SuiteShard {
        airride_version: env!("CARGO_PKG_VERSION").to_owned(),
        suite: suite.clone(),
        plans: plans.to_vec(),
        overrides: overrides.to_vec(),
        shard: format!("{}/{}", shard.index, shard.count),
        total,
        rows,
    };
    match suite::write_shard(out, &file) {
        Ok(path) => {
            println!(
                "shard {}: {mine} of {total} runs in {:.1} s on {jobs} threads; wrote {}",
                file.shard,
                started.elapsed().as_secs_f64(),
                path.display()
            );
            println!("join the shards with: airride merge --out DIR SHARD_DIR...");
            if failed {
                ExitCode::from(1)
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// `airride strategies`: every registered strategy with its parameters.
fn strategies(registry: &Registry, json: bool) -> ExitCode {
    use airride_control::ParamValue;
    if json {
        let list: Vec<serde_json::Value> = registry
            .infos()
            .map(|i| {
                let params: Vec<serde_json::Value> = i
                    .params
                    .iter()
                    .map(|p| {
                        let default = match p.default {
                            ParamValue::Number(x) => serde_json::json!(x),
                            ParamValue::Flag(b) => serde_json::json!(b),
                        };
                        serde_json::json!({"key": p.key, "default": default, "unit": p.unit, "doc": p.doc})
                    })
                    .collect();
                serde_json::json!({"name": i.name, "summary": i.summary, "params": params})
            })
            .collect();
        return print_text(&format!("{}\n", serde_json::Value::Array(list)));
    }
    let mut text = String::new();
    for info in registry.infos() {
        text.push_str(&format!("{}: {}\n", info.name, info.summary));
        for p in &info.params {
            let unit = if p.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", p.unit)
            };
            text.push_str(&format!(
                "    {:<30} {:>8}{unit:<6} {}\n",
                p.key,
                p.default.to_string(),
                p.doc
            ));
        }
    }
    print_text(&text)
}

/// Writes `text` to stdout; a reader that went away (`| head`) is not an error.
fn print_text(text: &str) -> ExitCode {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write to stdout: {e}");
            ExitCode::from(1)
        }
    }
}

/// The first of `names` that is not a registered strategy, as an error listing those that are.
fn unknown_strategy(registry: &Registry, names: &[String]) -> Option<String> {
    names
        .iter()
        .find_map(|n| registry.require(n).err())
        .map(|e| format!("--valves: {e}"))
}

/// Exit codes: 0 success, 1 the run failed (diverged, output not written), 2 bad input,
/// 128 + the signal's number when SIGINT (130), SIGTERM (143) or SIGHUP (129) stopped it.
fn main() -> ExitCode {
    let cli = Cli::parse();
    // SIGINT, SIGTERM and SIGHUP stop a run at its next step and remove its partial outputs.
    if matches!(
        cli.command,
        Command::Run { .. }
            | Command::Batch { .. }
            | Command::Compare { .. }
            | Command::Report { .. }
            | Command::Suite { .. }
    ) {
        if let Err(e) = airride_cli::interrupt::install() {
            eprintln!("error: cannot install the signal handlers: {e}");
            return ExitCode::from(1);
        }
        // Their loops do not poll the flag: the signal ends them at once, with the same code.
        if matches!(
            cli.command,
            Command::Compare { .. } | Command::Report { .. }
        ) {
            airride_cli::interrupt::exit_when_requested();
        }
    }
    match cli.command {
        Command::Run {
            scenario,
            valves,
            csv,
            rrd,
            connect,
            mcap,
            pose_rate_hz,
            overrides,
            json,
            allow,
        } => {
            let overrides = with_allowed(overrides, &allow);
            let connect = match connect
                .map(|a| airride_cli::runner::connect_url(Some(&a)))
                .transpose()
            {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let outputs = Outputs {
                csv,
                rrd,
                connect,
                mcap,
                pose_rate_hz,
            };
            run(scenario, valves, outputs, overrides, json)
        }
        Command::Batch {
            scenarios,
            valves,
            sweeps,
            overrides,
            jobs,
            shard,
            out,
            rrd_dir,
            mcap_dir,
            pose_rate_hz,
            allow,
        } => batch(BatchRequest {
            scenarios,
            valves,
            sweeps,
            overrides: with_allowed(overrides, &allow),
            jobs,
            shard,
            out,
            recording: airride_cli::batch::Recording {
                rrd_dir,
                mcap_dir,
                pose_rate_hz,
            },
        }),
        Command::Merge { dirs, out } => merge(dirs, out),
        Command::Suite {
            suite,
            valves,
            overrides,
            sweeps,
            jobs,
            shard,
            out,
        } => run_suite(
            &suite,
            valves,
            &overrides,
            &sweeps,
            jobs,
            shard.as_deref(),
            &out,
        ),
        Command::Bench { scenarios, json } => {
            let scratch =
                std::env::temp_dir().join(format!("airride-bench-{}", std::process::id()));
            match airride_cli::bench::run(&scenarios, &scratch) {
                Ok(report) if json => match serde_json::to_string_pretty(&report) {
                    Ok(text) => print_text(&(text + "\n")),
                    Err(e) => {
                        eprintln!("error: {e}");
                        ExitCode::from(1)
                    }
                },
                Ok(report) => print_text(&report.text()),
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Strategies { json } => strategies(&Registry::bundled(), json),
        Command::Check { files } => check(files),
        Command::Compare {
            scenario,
            out,
            overrides,
        } => compare(scenario, out, overrides),
        Command::Report { out, scenarios } => report(out, scenarios),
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
    valves: Option<String>,
    mut outputs: Outputs,
    overrides: Vec<String>,
    json: bool,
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
        if let Some(e) = unknown_strategy(&model.registry, std::slice::from_ref(&v)) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        model = match model.with_valves(&v) {
            Ok(m) => m,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
    }
    outputs.csv = outputs.csv.or_else(|| model.csv_path.clone());
    // The outputs, checked before the run: none is a directory, an input or another output.
    let inputs = airride_cli::outputs::run_inputs(&model);
    if let Err(e) = outputs.validate(&inputs) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    // An output on standard output (`-`) owns it: the summary is then not printed there.
    let to_stdout = outputs.uses_stdout();
    if to_stdout && json {
        eprintln!("error: --json prints to standard output, which an output (-) also writes");
        return ExitCode::from(2);
    }
    let model = Arc::new(model);
    let started = Instant::now();
    match simulate(&model, &outputs, &inputs) {
        Ok(Outcome {
            summary, indexes, ..
        }) if json => {
            let row = airride_cli::batch::single_row(&scenario, &model, &summary, &indexes);
            match serde_json::to_string_pretty(&row) {
                Ok(text) => {
                    println!("{text}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Ok(outcome) if to_stdout => {
            let written: Vec<String> = outcome
                .written
                .iter()
                .map(|p| airride_cli::runner::display_output(p))
                .collect();
            eprintln!(
                "{} ({} valves, {:.1} s): wrote {}",
                model.name,
                model.valves.name(),
                outcome.summary.duration_secs,
                written.join(", ")
            );
            ExitCode::SUCCESS
        }
        Ok(outcome) => {
            print_summary(
                &model,
                &outcome.summary,
                started.elapsed().as_secs_f64(),
                &outcome.written,
            );
            if let Some(url) = &outputs.connect {
                println!("  streamed to {url}");
            }
            print_indexes(&outcome.indexes);
            ExitCode::SUCCESS
        }
        Err(RunError::Interrupted(signal)) => {
            eprintln!("error: {}", RunError::Interrupted(signal));
            ExitCode::from(airride_cli::interrupt::exit_code(signal))
        }
        Err(e) if e.is_bad_input() => {
            eprintln!("error: {e}");
            ExitCode::from(2)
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

/// Runs `model` with `outputs`, with a progress bar on a terminal for runs over 10 s of
/// simulated time.
fn simulate(
    model: &Arc<RunModel>,
    outputs: &Outputs,
    inputs: &[airride_cli::outputs::Input],
) -> Result<Outcome, RunError> {
    let bar = progress_bar(
        model.steps_total(),
        model.duration_secs > 10.0,
        "{bar:40} {percent:>3}% simulated {msg} ({eta} left)",
    );
    let outcome =
        airride_cli::runner::simulate_checked(model, outputs, inputs, |step, time_secs| {
            bar.set_position(step);
            bar.set_message(format!("{time_secs:.1} s"));
        });
    bar.finish_and_clear();
    outcome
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

fn print_summary(model: &RunModel, s: &RunSummary, wall_secs: f64, written: &[PathBuf]) {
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
    for p in written {
        println!("  wrote {}", p.display());
    }
}

/// `airride batch`'s arguments.
struct BatchRequest {
    scenarios: Vec<PathBuf>,
    valves: Vec<String>,
    sweeps: Vec<String>,
    overrides: Vec<String>,
    jobs: Option<usize>,
    shard: Option<String>,
    out: PathBuf,
    recording: airride_cli::batch::Recording,
}

fn batch(request: BatchRequest) -> ExitCode {
    use airride_cli::batch::{self, Shard, Sweep};
    let BatchRequest {
        scenarios,
        valves,
        sweeps,
        overrides,
        jobs,
        shard,
        out,
        recording,
    } = request;
    let parsed = (|| -> Result<_, String> {
        let sweeps = sweeps
            .iter()
            .map(|s| Sweep::parse(s))
            .collect::<Result<Vec<_>, _>>()?;
        let shard = shard.as_deref().map(Shard::parse).transpose()?;
        let overrides = parse_overrides(&overrides)?;
        Ok((sweeps, shard, overrides))
    })();
    let (sweeps, shard, overrides) = match parsed {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(e) = unknown_strategy(&Registry::bundled(), &valves) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let all = batch::combinations(&scenarios, &valves, &sweeps);
    let combos = batch::shard(all.clone(), shard);
    // Every output of every run, checked before the first run starts.
    if let Err(e) = batch::check_outputs(&combos, &overrides, &out, &recording) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let jobs = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
        .max(1);
    let total = combos.len();
    let started = Instant::now();
    let bar = progress_bar(
        total as u64,
        true,
        "{bar:40} {pos}/{len} runs ({elapsed}, {eta} left)",
    );
    let progress = |done: usize| bar.set_position(done as u64);
    let rows = batch::run_all(&combos, &overrides, jobs, &out, &recording, &progress);
    bar.finish_and_clear();
    let interrupted = airride_cli::interrupt::requested();
    let info = batch::BatchInfo::new(&all, &overrides, shard, &rows, interrupted);
    if let Err(e) = batch::write_summary(&out, &rows, &info) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    let failed: Vec<_> = rows
        .iter()
        .filter(|r| r.status != "ok" && r.status != batch::STATUS_INTERRUPTED)
        .collect();
    let finished = rows
        .iter()
        .filter(|r| r.status != batch::STATUS_INTERRUPTED)
        .count();
    println!(
        "{finished} of {} runs on {jobs} threads in {:.1} s; summary in {}/summary.{{csv,json,md}}",
        rows.len(),
        started.elapsed().as_secs_f64(),
        out.display()
    );
    for r in &failed {
        eprintln!("error: run {} ({}): {}", r.index, r.id, r.error);
    }
    if let Some(signal) = interrupted {
        eprintln!(
            "error: interrupted by {}: {finished} of {} runs finished and kept; the summary is \
             marked incomplete",
            airride_cli::interrupt::name(signal),
            rows.len()
        );
        return ExitCode::from(airride_cli::interrupt::exit_code(signal));
    }
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn merge(dirs: Vec<PathBuf>, out: PathBuf) -> ExitCode {
    use airride_cli::batch::MergeError;
    use airride_cli::suite;
    let suites = dirs.iter().filter(|d| suite::is_shard_dir(d)).count();
    if suites > 0 {
        if suites < dirs.len() {
            eprintln!(
                "error: {} of the {} directories hold suite shards ({}) and the others do not: \
                 merge joins the shards of one batch or of one suite run",
                suites,
                dirs.len(),
                suite::SHARD_FILE
            );
            return ExitCode::from(2);
        }
        if let Err(e) = airride_cli::batch::check_merge_out(&dirs, &out) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        return match suite::merge_shards(&dirs) {
            Ok((s, plans, rows)) => {
                let code = write_suite(&out, &s, &plans, &rows);
                eprintln!(
                    "merged {} runs from {} shards into {}",
                    rows.len(),
                    dirs.len(),
                    out.display()
                );
                code
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        };
    }
    let merged = match airride_cli::batch::merge_into(&dirs, &out) {
        Ok(m) => m,
        Err(e @ MergeError::Refused(_)) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        Err(e @ MergeError::Io(_)) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    println!(
        "merged {} runs from {} directories into {}",
        merged.rows.len(),
        dirs.len(),
        out.display()
    );
    if !merged.info.complete {
        eprintln!("error: a shard was interrupted: the merged summary is marked incomplete");
    }
    if merged.rows.iter().any(|r| r.status != "ok") {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn compare(scenario: PathBuf, out: PathBuf, overrides: Vec<String>) -> ExitCode {
    let overrides = match parse_overrides(&overrides) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // A file that does not load is bad input (2), and so is a controller parameter one of
    // the modes cannot take; a run that fails is 1.
    let model = match RunModel::load(&scenario, &overrides) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!("hint: `airride compare --help` shows the options");
            return ExitCode::from(2);
        }
    };
    for mode in model.registry.names() {
        if let Err(e) = model.with_valves(mode) {
            eprintln!("error: {e} (compare runs every valve strategy; this is --valves {mode})");
            return ExitCode::from(2);
        }
    }
    match airride_report::compare(&scenario, &overrides, &out) {
        Ok(done) => {
            print!("{}", done.comparison.markdown());
            println!();
            for f in &done.files {
                println!("wrote {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn report(out: PathBuf, scenarios: PathBuf) -> ExitCode {
    for name in ["paper-braking.toml", "paper-chicane.toml"] {
        let path = scenarios.join(name);
        let checked = RunModel::load(&path, &[]).and_then(|model| {
            model
                .registry
                .names()
                .into_iter()
                .try_for_each(|mode| model.with_valves(mode).map(drop))
        });
        if let Err(e) = checked {
            eprintln!("error: {e}");
            eprintln!(
                "hint: run from the repository root or pass --scenarios DIR (the directory holding {name})"
            );
            return ExitCode::from(2);
        }
    }
    match airride_report::report(&scenarios, &out) {
        Ok(files) => {
            for f in &files {
                println!("wrote {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn check(files: Vec<PathBuf>) -> ExitCode {
    let mut bad = 0;
    for file in &files {
        let (kind, problems) = airride_cli::check::check_file(file);
        if problems.is_empty() {
            println!(
                "ok     {} ({})",
                file.display(),
                kind.map_or("file", airride_cli::check::FileKind::name)
            );
            if kind == Some(airride_cli::check::FileKind::Vehicle) {
                for line in airride_cli::check::vehicle_summary(file) {
                    println!("       {line}");
                }
            }
        } else {
            bad += 1;
            for p in problems {
                println!("error  {p}");
            }
        }
    }
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        eprintln!("{bad} of {} files have problems", files.len());
        ExitCode::from(2)
    }
}

/// A progress bar on stderr if it is a terminal and `wanted`; hidden otherwise (pipes, CI, tests).
fn progress_bar(len: u64, wanted: bool, template: &str) -> indicatif::ProgressBar {
    if !(wanted && std::io::IsTerminal::is_terminal(&std::io::stderr())) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}
