//! Batches: every combination of scenarios, valve modes and swept parameters, run on N
//! threads, each run's CSV kept (and, on request, its Rerun and MCAP recordings), one summary
//! table written as CSV, JSON and Markdown.
//!
//! The combination list is deterministic (scenarios × valve modes × sweep values, in the order
//! given), so `--shard K/N` takes a stable slice of it (every N-th combination, starting at the
//! K-th) and `merge` joins shard outputs into the table the unsharded batch writes. Runs are
//! independent and each is deterministic, and rows are written in combination order, so the
//! outputs are identical whatever the number of threads.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use airride_sim::indexes::RunIndexes;
use airride_sim::{Corner, RunModel, ValveMode};

use crate::runner::{self, Outputs};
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
    /// Parses `key=v1,v2,…`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (key, values) = text.split_once('=').ok_or_else(|| {
            format!(
                "--sweep `{text}`: expected KEY=V1,V2,… e.g. --sweep controller.t1_n=250,300,350"
            )
        })?;
        let values: Vec<String> = values
            .split(',')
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
    /// The valve mode, if the batch overrides the scenario's.
    pub valves: Option<ValveMode>,
    /// The sweep's key=value pairs for this run.
    pub settings: Vec<(String, String)>,
}

impl Combination {
    /// A file-name-safe id: index, scenario stem, valves, settings.
    pub fn id(&self) -> String {
        let stem = self
            .scenario
            .file_stem()
            .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned());
        let mut id = format!("{:04}-{stem}", self.index);
        if let Some(v) = self.valves {
            id.push('-');
            id.push_str(v.name());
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

/// The whole combination list, in its fixed order.
pub fn combinations(
    scenarios: &[PathBuf],
    valves: &[ValveMode],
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
    let modes: Vec<Option<ValveMode>> = if valves.is_empty() {
        vec![None]
    } else {
        valves.iter().copied().map(Some).collect()
    };
    let mut out = Vec::new();
    for scenario in scenarios {
        for &mode in &modes {
            for s in &settings {
                out.push(Combination {
                    index: out.len(),
                    scenario: scenario.clone(),
                    valves: mode,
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
        Some(s) => all
            .into_iter()
            .filter(|c| c.index % s.count == s.index - 1)
            .collect(),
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
    pub duration_s: f64,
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
    let settings = c
        .settings
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";");
    let mut row = empty_row(c.index, c.id(), c.scenario.display().to_string(), settings);
    match simulate(c, base_overrides, out, recording) {
        Ok((model, summary, ix)) => fill(&mut row, &model, &summary, &ix),
        Err(e) => {
            row.valves = c.valves.map_or_else(String::new, |v| v.name().to_owned());
            row.status = "error".into();
            row.error = e;
        }
    }
    row
}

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
        duration_s: 0.0,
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
    row.duration_s = summary.duration_secs;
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

fn simulate(
    c: &Combination,
    base_overrides: &[(String, String)],
    out: &Path,
    recording: &Recording,
) -> Result<(Arc<RunModel>, airride_sim::RunSummary, RunIndexes), String> {
    let mut overrides = base_overrides.to_vec();
    overrides.extend(c.settings.iter().cloned());
    let mut model = RunModel::load(&c.scenario, &overrides).map_err(|e| e.to_string())?;
    if let Some(v) = c.valves {
        model = model.with_valves(v).map_err(|e| e.to_string())?;
    }
    let model = Arc::new(model);
    let id = c.id();
    let outputs = Outputs {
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
    };
    let outcome = runner::simulate(&model, &outputs, |_, _| {}).map_err(|e| e.to_string())?;
    Ok((model, outcome.summary, outcome.indexes))
}

/// Runs `combos` on `jobs` threads and returns their rows in combination order. `progress` is
/// called (from worker threads) after each run with the number done.
pub fn run_all(
    combos: &[Combination],
    base_overrides: &[(String, String)],
    jobs: usize,
    out: &Path,
    recording: &Recording,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<Row> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let mut slots: Vec<Option<Row>> = vec![None; combos.len()];
    let results = std::sync::Mutex::new(&mut slots);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1).min(combos.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(c) = combos.get(i) else { break };
                    let row = run_one(c, base_overrides, out, recording);
                    results.lock().expect("no worker panics holding the lock")[i] = Some(row);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every combination ran"))
        .collect()
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| format!("{v}"))
}

/// The summary as CSV.
pub fn to_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "index,id,scenario,valves,settings,status,error,duration_s,peak_roll_deg,peak_pitch_deg,peak_ay_mps2,\
         j_roll_deg,j_pitch_deg,j_z_mps2,j_z_front_mps2,j_z_rear_mps2,wk_rms_az_mps2,max_kick_n,valve_switches\n",
    );
    let quote = |t: &str| {
        if t.contains([',', '"', '\n']) {
            format!("\"{}\"", t.replace('"', "\"\""))
        } else {
            t.to_owned()
        }
    };
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.index,
            quote(&r.id),
            quote(&r.scenario),
            r.valves,
            quote(&r.settings),
            r.status,
            quote(&r.error),
            r.duration_s,
            r.peak_roll_deg,
            r.peak_pitch_deg,
            r.peak_ay_mps2,
            fmt_opt(r.j_roll_deg),
            fmt_opt(r.j_pitch_deg),
            fmt_opt(r.j_z_mps2),
            fmt_opt(r.j_z_front_mps2),
            fmt_opt(r.j_z_rear_mps2),
            fmt_opt(r.wk_rms_az_mps2),
            r.max_kick_n,
            r.valve_switches
        ));
    }
    s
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

/// Writes `summary.csv`, `summary.json` and `summary.md` to `out`.
pub fn write_summary(out: &Path, rows: &[Row]) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    std::fs::write(out.join("summary.csv"), to_csv(rows))?;
    let json = serde_json::to_string_pretty(rows).map_err(std::io::Error::other)?;
    std::fs::write(out.join("summary.json"), json + "\n")?;
    std::fs::write(out.join("summary.md"), to_markdown(rows))
}

/// Reads the `summary.json` of each directory and joins the rows in combination order.
pub fn merge(dirs: &[PathBuf]) -> Result<Vec<Row>, String> {
    let mut rows = Vec::new();
    for dir in dirs {
        let path = dir.join("summary.json");
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut part: Vec<Row> = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a batch summary: {e}", path.display()))?;
        rows.append(&mut part);
    }
    rows.sort_by_key(|r| r.index);
    if let Some(w) = rows.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(format!("run {} appears in more than one shard", w[0].index));
    }
    Ok(rows)
}
