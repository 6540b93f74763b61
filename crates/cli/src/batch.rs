//! Batches: every combination of scenarios, valve modes and swept parameters, run on N
//! threads, each run's CSV kept (and, on request, its Rerun and MCAP recordings), one summary
//! table written as CSV, JSON and Markdown.
//!
//! The combination list is deterministic (scenarios × valve modes × sweep values, in the order
//! given), so `--shard K/N` takes a stable slice of it (every N-th combination, starting at the
//! K-th) and `merge` joins shard outputs into the table the unsharded batch writes. Runs are
//! independent and each is deterministic, and rows are written in combination order, so the
//! outputs are identical whatever the number of threads.
//!
//! Each output directory also holds `batch.json` ([`BatchInfo`]): the batch's identity (a hash
//! of its whole combination list and base overrides, [`identity`]), the shard `K/N`, the total
//! number of combinations and whether the batch completed. `merge` checks them: every shard
//! of one batch, each once, and an output directory that is none of its inputs.
//!
//! An interrupt (SIGINT, SIGTERM, SIGHUP) stops the runs in progress at their next step (their
//! files removed) and starts no new one; the summary is then written for the runs that
//! finished, the others marked `interrupted`, and `batch.json` says `"complete": false`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use airride_record::AtomicFile;
use airride_sim::indexes::RunIndexes;
use airride_sim::{Corner, RunModel};

use crate::outputs::{self, Input, Output};
use crate::runner::{self, Outputs, RunError};
use serde::{Deserialize, Serialize};

/// One `key=v1,v2,…` sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The dotted key (`controller.t1_n`, or `vehicle.…` for the vehicle file).
    pub key: String,
    /// The values, as written.
    pub values: Vec<String>,
}

impl Sweep {
    /// Parses `key=v1,v2,…`. Values are split at top-level commas only: a bracketed list,
    /// an inline table or a quoted string is one value (`k=[1,2],[3,4]` has two).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (key, values) = text.split_once('=').ok_or_else(|| {
            format!(
                "--sweep `{text}`: expected KEY=V1,V2,… e.g. --sweep controller.t1_n=250,300,350"
            )
        })?;
        let mut parts = Vec::new();
        let (mut depth, mut quote, mut start) = (0usize, None, 0);
        for (i, c) in values.char_indices() {
            match (c, quote) {
                (q, Some(open)) if q == open => quote = None,
                (_, Some(_)) => {}
                ('"' | '\'', None) => quote = Some(c),
                ('[' | '{', None) => depth += 1,
                (']' | '}', None) => {
                    depth = depth.checked_sub(1).ok_or_else(|| {
                        format!("--sweep `{text}`: `{c}` closes a bracket that was never opened")
                    })?;
                }
                (',', None) if depth == 0 => {
                    parts.push(&values[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        if depth > 0 || quote.is_some() {
            return Err(format!(
                "--sweep `{text}`: a bracket or a quote is never closed"
            ));
        }
        parts.push(&values[start..]);
        let values: Vec<String> = parts
            .into_iter()
            .map(|v| v.trim().to_owned())
            .filter(|v| !v.is_empty())
            .collect();
        if key.trim().is_empty() || values.is_empty() {
            return Err(format!(
                "--sweep `{text}`: needs a key and at least one value"
            ));
        }
        Ok(Self {
            key: key.trim().to_owned(),
            values,
        })
    }
}

/// A `K/N` shard of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Whether the run at `index` (0-based, in the whole list) is this shard's: every `N`-th
    /// from the `K`-th.
    pub fn holds(&self, index: usize) -> bool {
        index % self.count == self.index - 1
    }

    /// Parses `K/N` with 1 ≤ K ≤ N.
    pub fn parse(text: &str) -> Result<Self, String> {
        let parsed = text
            .split_once('/')
            .and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if count >= 1 && (1..=count).contains(&index) => {
                Ok(Self { index, count })
            }
            _ => Err(format!(
                "--shard `{text}`: expected K/N with 1 <= K <= N, e.g. --shard 2/3"
            )),
        }
    }
}

/// One run of a batch.
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// Position in the whole (unsharded) combination list.
    pub index: usize,
    /// The scenario file.
    pub scenario: PathBuf,
    /// The valve strategy, if the batch overrides the scenario's.
    pub valves: Option<String>,
    /// The sweep's key=value pairs for this run.
    pub settings: Vec<(String, String)>,
}

impl Combination {
    /// The sweep settings as the summary writes them: `key=value` joined by `;`.
    pub fn settings_text(&self) -> String {
        settings_text(&self.settings)
    }

    /// A file-name-safe id: index, scenario stem, valves, settings.
    pub fn id(&self) -> String {
        let stem = self
            .scenario
            .file_stem()
            .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned());
        let mut id = format!("{:04}-{stem}", self.index);
        if let Some(v) = &self.valves {
            id.push('-');
            id.push_str(v);
        }
        for (k, v) in &self.settings {
            let key = k.rsplit('.').next().unwrap_or(k);
            id.push_str(&format!("-{key}={v}"));
        }
        id.chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "-_=.".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    }
}

/// Swept settings as the summaries write them: `key=value` joined by `;`.
pub fn settings_text(settings: &[(String, String)]) -> String {
    settings
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";")
}

/// The whole combination list, in its fixed order.
pub fn combinations(
    scenarios: &[PathBuf],
    valves: &[String],
    sweeps: &[Sweep],
) -> Vec<Combination> {
    let mut settings: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for sweep in sweeps {
        settings = settings
            .iter()
            .flat_map(|s| {
                sweep.values.iter().map(move |v| {
                    let mut next = s.clone();
                    next.push((sweep.key.clone(), v.clone()));
                    next
                })
            })
            .collect();
    }
    let modes: Vec<Option<String>> = if valves.is_empty() {
        vec![None]
    } else {
        valves.iter().cloned().map(Some).collect()
    };
    let mut out = Vec::new();
    for scenario in scenarios {
        for mode in &modes {
            for s in &settings {
                out.push(Combination {
                    index: out.len(),
                    scenario: scenario.clone(),
                    valves: mode.clone(),
                    settings: s.clone(),
                });
            }
        }
    }
    out
}

/// The slice of `all` that shard `shard` runs: every `count`-th combination from `index − 1`.
pub fn shard(all: Vec<Combination>, shard: Option<Shard>) -> Vec<Combination> {
    match shard {
        None => all,
        Some(s) => all.into_iter().filter(|c| s.holds(c.index)).collect(),
    }
}

/// One row of the summary table. Only deterministic quantities: no wall-clock time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Position in the whole combination list.
    pub index: usize,
    /// The run's id (and the stem of its CSV).
    pub id: String,
    /// The scenario file as given.
    pub scenario: String,
    /// The valve mode run.
    pub valves: String,
    /// The sweep settings, `key=value` joined by `;`.
    pub settings: String,
    /// `ok` or `error`.
    pub status: String,
    /// The error, for a failed run.
    pub error: String,
    /// Simulated time [s].
    pub duration_secs: f64,
    /// Peak |roll| [deg].
    pub peak_roll_deg: f64,
    /// Peak |pitch| [deg].
    pub peak_pitch_deg: f64,
    /// Peak |lateral acceleration| [m/s²].
    pub peak_ay_mps2: f64,
    /// J_roll [deg].
    pub j_roll_deg: Option<f64>,
    /// J_pitch [deg].
    pub j_pitch_deg: Option<f64>,
    /// J_z at the CoG [m/s²].
    pub j_z_mps2: Option<f64>,
    /// J_z above the front axle [m/s²].
    pub j_z_front_mps2: Option<f64>,
    /// J_z above the rear axle [m/s²].
    pub j_z_rear_mps2: Option<f64>,
    /// Wk-weighted rms of A_z [m/s²].
    pub wk_rms_az_mps2: Option<f64>,
    /// Largest kick force [N].
    pub max_kick_n: f64,
    /// Valve switches, all corners.
    pub valve_switches: usize,
}

/// The outcome of one run: its row (and its CSV, written under `runs/`).
fn run_one(
    c: &Combination,
    base_overrides: &[(String, String)],
    out: &Path,
    recording: &Recording,
) -> Row {
    let settings = c.settings_text();
    let mut row = empty_row(c.index, c.id(), c.scenario.display().to_string(), settings);
    match simulate(c, base_overrides, out, recording) {
        Ok((model, summary, ix)) => fill(&mut row, &model, &summary, &ix),
        Err(RunError::Interrupted(signal)) => mark_interrupted(&mut row, c, signal),
        Err(e) => {
            row.valves = c.valves.clone().unwrap_or_default();
            row.status = "error".into();
            row.error = e.to_string();
        }
    }
    row
}

/// The row of a run that a signal stopped or that never started.
fn mark_interrupted(row: &mut Row, c: &Combination, signal: i32) {
    row.valves = c.valves.clone().unwrap_or_default();
    row.status = STATUS_INTERRUPTED.into();
    row.error = format!("interrupted by {}", crate::interrupt::name(signal));
}

/// The status of a run that an interrupt stopped or kept from starting.
pub const STATUS_INTERRUPTED: &str = "interrupted";

/// A single run's row (for `airride run --json`).
pub fn single_row(
    scenario: &Path,
    model: &RunModel,
    summary: &airride_sim::RunSummary,
    ix: &RunIndexes,
) -> Row {
    let mut row = empty_row(
        0,
        model.name.clone(),
        scenario.display().to_string(),
        String::new(),
    );
    fill(&mut row, model, summary, ix);
    row
}

fn empty_row(index: usize, id: String, scenario: String, settings: String) -> Row {
    Row {
        index,
        id,
        scenario,
        valves: String::new(),
        settings,
        status: "ok".into(),
        error: String::new(),
        duration_secs: 0.0,
        peak_roll_deg: 0.0,
        peak_pitch_deg: 0.0,
        peak_ay_mps2: 0.0,
        j_roll_deg: None,
        j_pitch_deg: None,
        j_z_mps2: None,
        j_z_front_mps2: None,
        j_z_rear_mps2: None,
        wk_rms_az_mps2: None,
        max_kick_n: 0.0,
        valve_switches: 0,
    }
}

fn fill(row: &mut Row, model: &RunModel, summary: &airride_sim::RunSummary, ix: &RunIndexes) {
    row.valves = model.valves.name().to_owned();
    row.duration_secs = summary.duration_secs;
    row.peak_roll_deg = summary.peak_roll_rad.to_degrees();
    row.peak_pitch_deg = summary.peak_pitch_rad.to_degrees();
    row.peak_ay_mps2 = summary.peak_ay_mps2;
    row.j_roll_deg = ix.j_roll_rad.map(f64::to_degrees);
    row.j_pitch_deg = ix.j_pitch_rad.map(f64::to_degrees);
    row.j_z_mps2 = ix.j_z_mps2;
    row.j_z_front_mps2 = ix.j_z_front_mps2;
    row.j_z_rear_mps2 = ix.j_z_rear_mps2;
    row.wk_rms_az_mps2 = ix.weighted_rms_az_mps2;
    row.max_kick_n = ix.max_kick_n;
    row.valve_switches = Corner::ALL
        .iter()
        .map(|&k| ix.switches[k].openings + ix.switches[k].closings)
        .sum();
}

/// Where a batch records its runs besides their CSVs (`--rrd-dir`, `--mcap-dir`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    /// One `<id>.rrd` per run here.
    pub rrd_dir: Option<PathBuf>,
    /// One `<id>.mcap` per run here.
    pub mcap_dir: Option<PathBuf>,
    /// Pose rate of the 3D recordings [Hz] (default: every recorded step).
    pub pose_rate_hz: Option<f64>,
}

/// The outputs of combination `c`'s run.
fn run_outputs(c: &Combination, out: &Path, recording: &Recording) -> Outputs {
    let id = c.id();
    Outputs {
        csv: Some(out.join("runs").join(format!("{id}.csv"))),
        rrd: recording
            .rrd_dir
            .as_ref()
            .map(|d| d.join(format!("{id}.rrd"))),
        connect: None,
        mcap: recording
            .mcap_dir
            .as_ref()
            .map(|d| d.join(format!("{id}.mcap"))),
        pose_rate_hz: recording.pose_rate_hz,
    }
}

fn simulate(
    c: &Combination,
    base_overrides: &[(String, String)],
    out: &Path,
    recording: &Recording,
) -> Result<(Arc<RunModel>, airride_sim::RunSummary, RunIndexes), RunError> {
    let mut overrides = base_overrides.to_vec();
    overrides.extend(c.settings.iter().cloned());
    let mut model = RunModel::load(&c.scenario, &overrides).map_err(RunError::Sim)?;
    if let Some(v) = &c.valves {
        model = model.with_valves(v).map_err(RunError::Sim)?;
    }
    let model = Arc::new(model);
    let outputs = run_outputs(c, out, recording);
    let inputs = outputs::run_inputs(&model);
    let outcome = runner::simulate_checked(&model, &outputs, &inputs, |_, _| {})?;
    Ok((model, outcome.summary, outcome.indexes))
}

/// The files written into `out` besides the runs: the summary tables and `batch.json`.
pub const SUMMARY_FILES: [&str; 4] = ["summary.csv", "summary.json", "summary.md", "batch.json"];

/// Checks every output of a batch before its first run: the output and recording folders are
/// folders (or new), and no run's output, nor a summary file, names an input of the batch (a
/// scenario, its vehicle file or URDF) or another output.
///
/// # Errors
/// The first rule broken, naming the path(s) and the rule.
pub fn check_outputs(
    combos: &[Combination],
    base_overrides: &[(String, String)],
    out: &Path,
    recording: &Recording,
) -> Result<(), String> {
    outputs::check_dir("--out", out)?;
    outputs::check_dir("--out", &out.join("runs"))?;
    if let Some(d) = &recording.rrd_dir {
        outputs::check_dir("--rrd-dir", d)?;
    }
    if let Some(d) = &recording.mcap_dir {
        outputs::check_dir("--mcap-dir", d)?;
    }
    let mut inputs = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for c in combos {
        if !seen.insert(&c.scenario) {
            continue;
        }
        inputs.push(Input {
            role: "the scenario",
            path: c.scenario.clone(),
        });
        if let Ok(loaded) = airride_spec::ScenarioFile::load(&c.scenario, base_overrides) {
            inputs.push(Input {
                role: "the vehicle file",
                path: loaded.vehicle.path,
            });
            inputs.push(Input {
                role: "the URDF",
                path: loaded.vehicle.urdf_path,
            });
        }
    }
    let mut files: Vec<Output> = SUMMARY_FILES
        .iter()
        .map(|f| Output::any("the batch summary", out.join(f)))
        .collect();
    for c in combos {
        let o = run_outputs(c, out, recording);
        files.extend(o.checked().into_iter().map(|mut f| {
            f.role = format!("run {} ({})", c.index, f.role.trim_start_matches('-'));
            f
        }));
    }
    outputs::check(&files, &inputs).map(drop)
}

/// Runs `combos` on `jobs` threads and returns their rows in combination order. `progress` is
/// called (from worker threads) after each run with the number done. After an interrupt no new
/// run starts: the runs in progress stop at their next step, and every run that did not finish
/// gets a row with status [`STATUS_INTERRUPTED`].
pub fn run_all(
    combos: &[Combination],
    base_overrides: &[(String, String)],
    jobs: usize,
    out: &Path,
    recording: &Recording,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Row> {
    let slots = run_indexed(
        combos,
        jobs,
        |c| run_one(c, base_overrides, out, recording),
        progress,
    );
    let signal = crate::interrupt::requested();
    slots
        .into_iter()
        .zip(combos)
        .map(|(r, c)| {
            r.unwrap_or_else(|| {
                let mut row = empty_row(c.index, c.id(), c.scenario.display().to_string(), {
                    c.settings
                        .iter()
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect::<Vec<_>>()
                        .join(";")
                });
                mark_interrupted(&mut row, c, signal.unwrap_or(0));
                row
            })
        })
        .collect()
}

/// Runs `work` on every item on `jobs` threads (a shared counter hands out the items) and
/// returns the results in the items' order, whatever the number of threads; after an
/// interrupt no new item starts, and those not run are `None`. `progress(done)` is called
/// (from the worker threads) after each item.
pub(crate) fn run_indexed<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    work: impl Fn(&T) -> R + Sync,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Option<R>> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots = std::sync::Mutex::new((0..items.len()).map(|_| None).collect::<Vec<_>>());
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, items.len().max(1)) {
            scope.spawn(|| {
                loop {
                    if crate::interrupt::requested().is_some() {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    let result = work(item);
                    slots.lock().expect("no worker panics holding the lock")[i] = Some(result);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                }
            });
        }
    });
    slots.into_inner().expect("no worker panicked")
}

/// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The batch's identity: `fnv1a64:` and 16 lowercase hex digits, the FNV-1a hash of this text
/// (UTF-8, every line ending in `\n`):
/// ```text
/// airride-batch 1
/// set KEY=VALUE            one line per base override (--set), in the order given
/// run INDEX\tSCENARIO\tVALVES\tK1=V1;K2=V2
///                          one line per combination of the whole (unsharded) list, in order:
///                          the scenario path as given, the valve mode or `-`, the settings
/// ```
/// Every shard of one batch computes the same identity; a batch with other scenarios, modes,
/// sweeps or overrides computes another (FNV-1a catches accidents, not forgeries).
pub fn identity(all: &[Combination], base_overrides: &[(String, String)]) -> String {
    let mut text = String::from("airride-batch 1\n");
    for (k, v) in base_overrides {
        text.push_str(&format!("set {k}={v}\n"));
    }
    for c in all {
        let settings = c.settings_text();
        text.push_str(&format!(
            "run {}\t{}\t{}\t{settings}\n",
            c.index,
            c.scenario.display(),
            c.valves.as_deref().unwrap_or("-"),
        ));
    }
    format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes()))
}

/// What `batch.json` says of an output directory.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchInfo {
    /// The format of this file (1).
    pub format: u32,
    /// The batch's [`identity`].
    pub identity: String,
    /// This directory's shard, `K/N` (`1/1` for a whole batch or a complete merge).
    pub shard: String,
    /// Combinations in the whole batch.
    pub combinations: usize,
    /// Runs in this shard (rows of its summary).
    pub runs: usize,
    /// Whether every run of this shard ran (false after an interrupt).
    pub complete: bool,
    /// The signal that stopped it, if one did (`SIGINT`).
    pub interrupted_by: Option<String>,
}

impl BatchInfo {
    /// The info of shard `shard` (none: the whole batch) of the batch `all`, with its rows.
    pub fn new(
        all: &[Combination],
        base_overrides: &[(String, String)],
        shard: Option<Shard>,
        rows: &[Row],
        interrupted: Option<i32>,
    ) -> Self {
        let shard = shard.unwrap_or(Shard { index: 1, count: 1 });
        Self {
            format: 1,
            identity: identity(all, base_overrides),
            shard: format!("{}/{}", shard.index, shard.count),
            combinations: all.len(),
            runs: rows.len(),
            complete: interrupted.is_none() && rows.iter().all(|r| r.status != STATUS_INTERRUPTED),
            interrupted_by: interrupted.map(crate::interrupt::name),
        }
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| format!("{v}"))
}

/// The summary as CSV (RFC 4180 quoting, through the `csv` crate).
pub fn to_csv(rows: &[Row]) -> String {
    const HEADER: [&str; 19] = [
        "index",
        "id",
        "scenario",
        "valves",
        "settings",
        "status",
        "error",
        "duration_secs",
        "peak_roll_deg",
        "peak_pitch_deg",
        "peak_ay_mps2",
        "j_roll_deg",
        "j_pitch_deg",
        "j_z_mps2",
        "j_z_front_mps2",
        "j_z_rear_mps2",
        "wk_rms_az_mps2",
        "max_kick_n",
        "valve_switches",
    ];
    let records = rows.iter().map(|r| {
        vec![
            r.index.to_string(),
            r.id.clone(),
            r.scenario.clone(),
            r.valves.clone(),
            r.settings.clone(),
            r.status.clone(),
            r.error.clone(),
            r.duration_secs.to_string(),
            r.peak_roll_deg.to_string(),
            r.peak_pitch_deg.to_string(),
            r.peak_ay_mps2.to_string(),
            fmt_opt(r.j_roll_deg),
            fmt_opt(r.j_pitch_deg),
            fmt_opt(r.j_z_mps2),
            fmt_opt(r.j_z_front_mps2),
            fmt_opt(r.j_z_rear_mps2),
            fmt_opt(r.wk_rms_az_mps2),
            r.max_kick_n.to_string(),
            r.valve_switches.to_string(),
        ]
    });
    csv_text(&HEADER, records)
}

/// A CSV table: the header, then the records (every field as text), RFC 4180 quoting.
pub fn csv_text<I, R, F>(header: &[&str], records: I) -> String
where
    I: IntoIterator<Item = R>,
    R: IntoIterator<Item = F>,
    F: AsRef<[u8]>,
{
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing into memory fails only on a record of another length, which the callers'
    // fixed layouts rule out; such a record would be dropped, not panic.
    let _ = w.write_record(header);
    for r in records {
        let _ = w.write_record(r);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// The summary as Markdown.
pub fn to_markdown(rows: &[Row]) -> String {
    let f = |v: Option<f64>| v.map_or_else(|| "–".to_owned(), |v| format!("{v:.3}"));
    let mut s = String::from(
        "| # | scenario | valves | settings | status | J_roll [°] | J_pitch [°] | J_z [m/s²] | Wk rms [m/s²] | max kick [N] | switches |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let status = if r.status == "ok" {
            "ok".to_owned()
        } else {
            format!("error: {}", r.error.replace('|', "\\|"))
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} | {} |\n",
            r.index,
            r.scenario,
            r.valves,
            r.settings,
            status,
            f(r.j_roll_deg),
            f(r.j_pitch_deg),
            f(r.j_z_mps2),
            f(r.wk_rms_az_mps2),
            r.max_kick_n,
            r.valve_switches
        ));
    }
    s
}

/// Writes `summary.csv`, `summary.json`, `summary.md` and `batch.json` to `out`, each through
/// a temporary file, all moved into place together (or none of them).
///
/// # Errors
/// A file could not be written or moved into place.
pub fn write_summary(out: &Path, rows: &[Row], info: &BatchInfo) -> Result<Vec<PathBuf>, String> {
    write_files(out, &summary_files(rows, info)?, Vec::new())
}

fn summary_files(rows: &[Row], info: &BatchInfo) -> Result<Vec<(&'static str, String)>, String> {
    let json = serde_json::to_string_pretty(rows).map_err(|e| e.to_string())?;
    let batch = serde_json::to_string_pretty(info).map_err(|e| e.to_string())?;
    let mut md = to_markdown(rows);
    if !info.complete {
        let finished = rows
            .iter()
            .filter(|r| r.status != STATUS_INTERRUPTED)
            .count();
        md.push_str(&format!(
            "\n**Incomplete**: {}; {finished} of {} runs finished.\n",
            info.interrupted_by.as_deref().map_or_else(
                || "interrupted".to_owned(),
                |s| format!("interrupted by {s}")
            ),
            rows.len()
        ));
    }
    Ok(vec![
        ("summary.csv", to_csv(rows)),
        ("summary.json", json + "\n"),
        ("summary.md", md),
        ("batch.json", batch + "\n"),
    ])
}

/// Writes `files` (name, text) into `out` and the `copies` (source, destination) beside them,
/// all staged first and then moved into place together.
pub(crate) fn write_files(
    out: &Path,
    files: &[(&str, String)],
    copies: Vec<(PathBuf, PathBuf)>,
) -> Result<Vec<PathBuf>, String> {
    use std::io::Write as _;
    let mut staged = Vec::new();
    for (src, dst) in copies {
        let mut f = AtomicFile::create(&dst).map_err(|e| e.to_string())?;
        let mut input = std::fs::File::open(&src).map_err(|e| format!("{}: {e}", src.display()))?;
        std::io::copy(&mut input, &mut f).map_err(|e| f.error(e).to_string())?;
        staged.push(f.stage().map_err(|e| e.to_string())?);
    }
    for (name, text) in files {
        let mut f = AtomicFile::create(&out.join(name)).map_err(|e| e.to_string())?;
        f.write_all(text.as_bytes())
            .map_err(|e| f.error(e).to_string())?;
        staged.push(f.stage().map_err(|e| e.to_string())?);
    }
    airride_record::commit_all(staged).map_err(|e| e.to_string())
}

/// The rules on a merge's `--out` (batch or suite shards): a directory, or a path that does
/// not exist yet, that is not, is not inside and does not hold one of the inputs `dirs`.
pub fn check_merge_out(dirs: &[PathBuf], out: &Path) -> Result<PathBuf, String> {
    let out_canonical = outputs::check_dir("--out", out)?;
    for dir in dirs {
        let d = std::fs::canonicalize(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        if out_canonical == d || out_canonical.starts_with(&d) || d.starts_with(&out_canonical) {
            return Err(format!(
                "--out {} {} the input {}: merge would overwrite the shards it reads; give \
                 another --out",
                out.display(),
                if out_canonical == d {
                    "is"
                } else if out_canonical.starts_with(&d) {
                    "is inside"
                } else {
                    "holds"
                },
                dir.display()
            ));
        }
    }
    Ok(out_canonical)
}

/// Why `merge` wrote nothing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MergeError {
    /// The inputs do not make one whole batch, or the output is one of them: bad input.
    Refused(String),
    /// A file could not be read or written.
    Io(String),
}

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MergeError::Refused(e) | MergeError::Io(e) => f.write_str(e),
        }
    }
}

/// A merge's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The rows, in combination order.
    pub rows: Vec<Row>,
    /// The merged `batch.json`.
    pub info: BatchInfo,
}

fn read_shard(dir: &Path) -> Result<(BatchInfo, Vec<Row>), MergeError> {
    let refused = MergeError::Refused;
    let info_path = dir.join("batch.json");
    let text = std::fs::read_to_string(&info_path).map_err(|e| {
        refused(format!(
            "{}: {e}; every shard records its batch's identity there (a summary without it \
             comes from an older airride or is not a batch output: run the shard again)",
            info_path.display()
        ))
    })?;
    let info: BatchInfo = serde_json::from_str(&text)
        .map_err(|e| refused(format!("{}: not a batch record: {e}", info_path.display())))?;
    if info.format != 1 {
        return Err(refused(format!(
            "{}: format {} is not known to this airride (1)",
            info_path.display(),
            info.format
        )));
    }
    let path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&path).map_err(|e| refused(format!("{}: {e}", path.display())))?;
    let rows: Vec<Row> = serde_json::from_str(&text)
        .map_err(|e| refused(format!("{}: not a batch summary: {e}", path.display())))?;
    if rows.len() != info.runs {
        return Err(refused(format!(
            "{} has {} rows but {} says the shard has {} runs",
            path.display(),
            rows.len(),
            info_path.display(),
            info.runs
        )));
    }
    Ok((info, rows))
}

/// Reads each directory's `batch.json` and `summary.json`, checks that they are every shard of
/// one batch, each once, and joins the rows in combination order. `out`, where the merge is to
/// be written, must be none of the directories nor inside one (nor hold one).
///
/// # Errors
/// [`MergeError::Refused`]: `out` is (or is inside, or holds) an input; a directory is not a
/// batch output; shards of different batches (identities); a shard given twice; missing shards
/// (named); rows that do not belong to their shard.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Merged, MergeError> {
    let refused = MergeError::Refused;
    check_merge_out(dirs, out).map_err(refused)?;
    let mut shards: Vec<(usize, &PathBuf, BatchInfo, Vec<Row>)> = Vec::new();
    for dir in dirs {
        let (info, rows) = read_shard(dir)?;
        let shard = Shard::parse(&info.shard)
            .map_err(|e| refused(format!("{}/batch.json: {e}", dir.display())))?;
        if let Some((_, first, first_info, _)) = shards.first() {
            if info.identity != first_info.identity || info.combinations != first_info.combinations
            {
                return Err(refused(format!(
                    "{} is a shard of another batch (identity {}, {} combinations) than {} \
                     (identity {}, {} combinations): merge joins the shards of one batch",
                    dir.display(),
                    info.identity,
                    info.combinations,
                    first.display(),
                    first_info.identity,
                    first_info.combinations
                )));
            }
            let count = Shard::parse(&first_info.shard).map_or(0, |s| s.count);
            if shard.count != count {
                return Err(refused(format!(
                    "{} is shard {} but {} is shard {}: the shards of one merge are K/N with \
                     the same N",
                    dir.display(),
                    info.shard,
                    first.display(),
                    first_info.shard
                )));
            }
        }
        if let Some((_, other, _, _)) = shards.iter().find(|(k, ..)| *k == shard.index) {
            return Err(refused(format!(
                "shard {} appears twice: {} and {}",
                info.shard,
                other.display(),
                dir.display()
            )));
        }
        for r in &rows {
            if r.index >= info.combinations || !shard.holds(r.index) {
                return Err(refused(format!(
                    "{}/summary.json: run {} does not belong to shard {} of {} combinations",
                    dir.display(),
                    r.index,
                    info.shard,
                    info.combinations
                )));
            }
        }
        shards.push((shard.index, dir, info, rows));
    }
    let Some((_, _, first, _)) = shards.first() else {
        return Err(refused(
            "merge needs at least one shard directory".to_owned(),
        ));
    };
    let count = Shard::parse(&first.shard).map_or(1, |s| s.count);
    let missing: Vec<String> = (1..=count)
        .filter(|k| !shards.iter().any(|(i, ..)| i == k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(refused(format!(
            "missing shard{} {} of this batch: merge needs every shard (given: {})",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            shards
                .iter()
                .map(|(_, d, i, _)| format!("{} ({})", d.display(), i.shard))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let info = BatchInfo {
        format: 1,
        identity: first.identity.clone(),
        shard: "1/1".to_owned(),
        combinations: first.combinations,
        runs: 0,
        complete: shards.iter().all(|(_, _, i, _)| i.complete),
        interrupted_by: shards
            .iter()
            .find_map(|(_, _, i, _)| i.interrupted_by.clone()),
    };
    let mut rows: Vec<Row> = shards.into_iter().flat_map(|(.., r)| r).collect();
    rows.sort_by_key(|r| r.index);
    if let Some(w) = rows.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(refused(format!(
            "run {} appears in more than one shard",
            w[0].index
        )));
    }
    if rows.len() != info.combinations {
        return Err(refused(format!(
            "the shards hold {} runs of a batch of {}",
            rows.len(),
            info.combinations
        )));
    }
    Ok(Merged {
        info: BatchInfo {
            runs: rows.len(),
            ..info
        },
        rows,
    })
}

/// [`merge`], then writes the merged summary into `out` with copies of every shard's run CSVs
/// (`runs/`), all staged first and moved into place together.
///
/// # Errors
/// As [`merge`]; [`MergeError::Io`] when a file cannot be read or written (nothing is then left
/// of the merge's new files).
pub fn merge_into(dirs: &[PathBuf], out: &Path) -> Result<Merged, MergeError> {
    let merged = merge(dirs, out)?;
    let io = MergeError::Io;
    let mut copies = Vec::new();
    for dir in dirs {
        let runs = dir.join("runs");
        if runs.is_dir() {
            let entries =
                std::fs::read_dir(&runs).map_err(|e| io(format!("{}: {e}", runs.display())))?;
            for entry in entries {
                let entry = entry.map_err(|e| io(format!("{}: {e}", runs.display())))?;
                let name = entry.file_name();
                // Hidden files are temporary files of a run in progress, not runs.
                if name.to_string_lossy().starts_with('.') {
                    continue;
                }
                copies.push((entry.path(), out.join("runs").join(name)));
            }
        }
    }
    let files = summary_files(&merged.rows, &merged.info).map_err(io)?;
    write_files(out, &files, copies).map_err(io)?;
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(overrides: &[(&str, &str)], t1: &[&str]) -> String {
        let sweeps = [Sweep {
            key: "controller.t1_n".into(),
            values: t1.iter().map(|v| (*v).to_owned()).collect(),
        }];
        let all = combinations(
            &[PathBuf::from("scenarios/bump.toml")],
            &["basic".to_owned()],
            &sweeps,
        );
        let overrides: Vec<(String, String)> = overrides
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        identity(&all, &overrides)
    }

    #[test]
    fn the_readme_lists_the_summary_columns_in_order() {
        let csv = to_csv(&[]);
        let header = csv.lines().next().expect("a header line");
        let documented = header.split(',').collect::<Vec<_>>().join(", ");
        let readme = include_str!("../../../README.md")
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            readme.contains(&format!("`{documented}`")),
            "README.md does not list the summary columns `{documented}`"
        );
    }

    #[test]
    fn the_identity_is_the_fnv1a_hash_of_the_documented_text() {
        let text = "airride-batch 1\nset duration_secs=1\n\
                    run 0\tscenarios/bump.toml\tbasic\tcontroller.t1_n=250\n\
                    run 1\tscenarios/bump.toml\tbasic\tcontroller.t1_n=350\n";
        assert_eq!(
            batch(&[("duration_secs", "1")], &["250", "350"]),
            format!("fnv1a64:{:016x}", fnv1a64(text.as_bytes()))
        );
        // FNV-1a's published test vectors.
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn another_list_or_override_is_another_identity() {
        let base = batch(&[], &["250", "350"]);
        assert_eq!(base, batch(&[], &["250", "350"]));
        assert_ne!(base, batch(&[], &["350", "250"]));
        assert_ne!(base, batch(&[], &["250"]));
        assert_ne!(base, batch(&[("seed", "7")], &["250", "350"]));
    }
}
