//! Maneuver suites: a suite file lists scenarios; `airride suite` runs each with every valve
//! strategy asked for and writes, per scenario and strategy, the handling and comfort figures
//! a strategy is judged on, each also normalized by the passive hard car and by the basic
//! logic, as `summary.{csv,json,md}` and heatmaps (scenarios × strategies).
//!
//! A suite file (TOML):
//! ```toml
//! name = "handling"
//! description = "..."
//! valves = ["soft", "hard", "basic", "paper", "multichamber"]   # default strategies
//! [[scenario]]
//! path = "../scenarios/paper-chicane.toml"                      # relative to the suite file
//! tags = ["chicane", "paper"]                                   # optional
//! ```
//!
//! The figures of one run ([`SuiteMetrics`]): peak |roll| and |pitch|; J_roll and J_pitch where
//! held phases exist; the residual lean, the largest |roll| (low-passed with
//! [`LEAN_FILTER_SECS`], so that the road's roll is left out) at an instant when the steering
//! wheel has been within ±[`CENTRED_WHEEL_DEG`] of centre and |a_y| below
//! [`STRAIGHT_AY_MPS2`] for the [`SETTLE_SECS`] before it; the largest kick; J_z at the CoG and
//! above each axle; the Wk-weighted rms of a_z; the valve switches per second of the busiest
//! corner; and the openings at a maneuver inversion (into INV_OPEN) and the others.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use airride_control::{CornerMode, Registry};
use airride_sim::indexes::RunIndexes;
use airride_sim::stream::{self, Flow, StreamError};
use airride_sim::{Corner, RunModel, StepRecord};
use serde::{Deserialize, Serialize};

/// The steering wheel counts as centred within this angle of zero [deg].
pub const CENTRED_WHEEL_DEG: f64 = 1.0;
/// The car counts as going straight below this |a_y| [m/s²].
pub const STRAIGHT_AY_MPS2: f64 = 0.3;
/// How long wheel and car must have been straight before the lean is residual [s].
pub const SETTLE_SECS: f64 = 1.0;
/// The roll is low-passed with this time constant [s] before it counts as a lean: a lean is
/// a bias, the road's roll (1–10 Hz) is not.
pub const LEAN_FILTER_SECS: f64 = 0.25;

/// A suite file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SuiteFile {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    valves: Vec<String>,
    scenario: Vec<EntryFile>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct EntryFile {
    path: PathBuf,
    #[serde(default)]
    tags: Vec<String>,
}

/// A suite: its scenarios (paths resolved) and default strategies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Suite {
    /// The suite file.
    pub path: PathBuf,
    /// Its name.
    pub name: String,
    /// What it covers.
    pub description: String,
    /// The strategies it runs when none are asked for.
    pub valves: Vec<String>,
    /// The scenario files, resolved against the suite file, with their tags.
    pub scenarios: Vec<(PathBuf, Vec<String>)>,
}

impl Suite {
    /// Reads a suite file. Errors name the file and the field; every scenario must exist.
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        if text.len() > 1 << 20 {
            return Err(format!("{}: a suite file is at most 1 MiB", path.display()));
        }
        let file: SuiteFile =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if file.scenario.is_empty() {
            return Err(format!(
                "{}: `scenario` must list at least one [[scenario]]",
                path.display()
            ));
        }
        let mut scenarios = Vec::new();
        for (i, e) in file.scenario.iter().enumerate() {
            let resolved = airride_spec::resolve(path, &e.path);
            if !resolved.is_file() {
                return Err(format!(
                    "{}: scenario[{i}].path = \"{}\": no such file ({})",
                    path.display(),
                    e.path.display(),
                    resolved.display()
                ));
            }
            if scenarios.iter().any(|(p, _)| p == &resolved) {
                return Err(format!(
                    "{}: scenario[{i}].path = \"{}\" is listed twice",
                    path.display(),
                    e.path.display()
                ));
            }
            scenarios.push((resolved, e.tags.clone()));
        }
        Ok(Self {
            path: path.to_owned(),
            name: file.name,
            description: file.description,
            valves: file.valves,
            scenarios,
        })
    }
}

/// The figures of one run (SI inside; degrees where the name says so).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SuiteMetrics {
    /// Largest |roll| [deg].
    pub peak_roll_deg: f64,
    /// Largest |pitch| [deg].
    pub peak_pitch_deg: f64,
    /// J_roll, where held phases exist [deg].
    pub j_roll_deg: Option<f64>,
    /// J_pitch, where held phases exist [deg].
    pub j_pitch_deg: Option<f64>,
    /// Residual lean on the straight after a maneuver [deg] (see the module docs); `None` if
    /// the run never settles straight.
    pub residual_lean_deg: Option<f64>,
    /// Largest kick at an opening [N].
    pub max_kick_n: f64,
    /// J_z at the CoG [m/s²].
    pub j_z_mps2: Option<f64>,
    /// J_z above the front axle [m/s²].
    pub j_z_front_mps2: Option<f64>,
    /// J_z above the rear axle [m/s²].
    pub j_z_rear_mps2: Option<f64>,
    /// Wk-weighted rms of a_z [m/s²].
    pub wk_rms_mps2: Option<f64>,
    /// Valve switches per second of the busiest corner [1/s].
    pub switches_per_s: f64,
    /// Openings into INV_OPEN (a maneuver inversion), all corners.
    pub inversion_openings: usize,
    /// Every other opening, all corners.
    pub other_openings: usize,
}

/// One row of a suite's summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SuiteRow {
    /// The scenario file.
    pub scenario: String,
    /// The scenario's name.
    pub name: String,
    /// The strategy.
    pub strategy: String,
    /// `ok`, or the error.
    pub status: String,
    /// The figures (defaults when the run failed).
    pub metrics: SuiteMetrics,
}

/// One column of a suite run: `strategy` run under `label` with `overrides` of its own (after
/// the run's common ones). Without sweeps the label is the strategy's name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The name the rows carry (`multichamber`, `multichamber[controller.kick_cap_n=650]`).
    pub label: String,
    /// The strategy's registered name.
    pub strategy: String,
    /// The swept settings of this column.
    pub overrides: Vec<(String, String)>,
}

impl Plan {
    /// The overrides of one run of this column: the run's `common` ones, then its own.
    pub fn overrides_after(&self, common: &[(String, String)]) -> Vec<(String, String)> {
        common.iter().chain(&self.overrides).cloned().collect()
    }
}

/// The strategies that every other one is normalized by; a sweep never applies to them.
pub const REFERENCES: [&str; 2] = ["hard", "basic"];

/// The columns of a suite run. Without sweeps, one per strategy. With sweeps, the references
/// (`hard`, `basic`) once each, first and unswept, then every other strategy with its defaults
/// and with every combination of the sweeps' values.
pub fn plans(strategies: &[String], sweeps: &[crate::batch::Sweep]) -> Vec<Plan> {
    let plain = |s: &str| Plan {
        label: s.to_owned(),
        strategy: s.to_owned(),
        overrides: Vec::new(),
    };
    if sweeps.is_empty() {
        return strategies.iter().map(|s| plain(s)).collect();
    }
    let mut out: Vec<Plan> = REFERENCES.iter().map(|s| plain(s)).collect();
    let settings = crate::batch::combinations(&[PathBuf::new()], &[], sweeps);
    for s in strategies
        .iter()
        .filter(|s| !REFERENCES.contains(&s.as_str()))
    {
        out.push(plain(s));
        for c in &settings {
            let text: Vec<String> = c.settings.iter().map(|(k, v)| format!("{k}={v}")).collect();
            out.push(Plan {
                label: format!("{s}[{}]", text.join(",")),
                strategy: s.clone(),
                overrides: c.settings.clone(),
            });
        }
    }
    out
}

/// Runs every scenario of `suite` with every strategy of `strategies` (registered in
/// `registry`) on `jobs` threads, each with the `key=value` `overrides` (as `run --set`); rows
/// in scenario-then-strategy order, whatever `jobs`. `progress(done, total)` is called after
/// each run.
pub fn run(
    suite: &Suite,
    strategies: &[String],
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<SuiteRow> {
    run_plans(
        suite,
        &plans(strategies, &[]),
        overrides,
        registry,
        jobs,
        progress,
    )
}

/// [`run`] for columns of [`plans`]: each run gets `overrides`, then its column's own.
pub fn run_plans(
    suite: &Suite,
    plans: &[Plan],
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<SuiteRow> {
    let whole = crate::batch::Shard { index: 1, count: 1 };
    let mut slots: Vec<Option<SuiteRow>> = vec![None; suite.scenarios.len() * plans.len()];
    for (i, row) in run_shard(suite, plans, overrides, registry, jobs, whole, progress) {
        slots[i] = Some(row);
    }
    slots
        .into_iter()
        .zip(combinations(suite, plans))
        .map(|(row, (scenario, plan))| {
            row.unwrap_or_else(|| SuiteRow {
                scenario: scenario.display().to_string(),
                name: String::new(),
                strategy: plan.label.clone(),
                status: "interrupted".to_owned(),
                metrics: SuiteMetrics::default(),
            })
        })
        .collect()
}

/// The (scenario, column) runs of `plans` on `suite`, scenario then column: the order of the
/// rows, and what `--shard` slices.
fn combinations<'a>(suite: &'a Suite, plans: &'a [Plan]) -> Vec<(&'a Path, &'a Plan)> {
    suite
        .scenarios
        .iter()
        .flat_map(|(p, _)| plans.iter().map(move |plan| (p.as_path(), plan)))
        .collect()
}

/// One run of column `plan` on `scenario`; the row carries the column's label.
fn run_column(
    scenario: &Path,
    plan: &Plan,
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
) -> SuiteRow {
    let all = plan.overrides_after(overrides);
    let mut row = run_one(scenario, &plan.strategy, &all, registry);
    row.strategy.clone_from(&plan.label);
    row
}

/// What one shard of a suite run (`airride suite … --shard K/N`) writes to `OUT/suite-shard.json`:
/// the whole run's description (the suite with its tags, the columns, the common overrides and
/// the number of runs) and this shard's rows with their positions in the whole run. `airride
/// merge` joins the shards of one run into the outputs the unsharded run writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SuiteShard {
    /// The airride version that ran it: shards of two versions do not merge.
    pub airride_version: String,
    /// The suite, its scenarios resolved as when it ran.
    pub suite: Suite,
    /// The columns of the run ([`plans`]).
    pub plans: Vec<Plan>,
    /// The overrides every run got.
    pub overrides: Vec<(String, String)>,
    /// This shard, `K/N`.
    pub shard: String,
    /// Runs in the whole run (scenarios × columns).
    pub total: usize,
    /// This shard's rows, each with its position in the whole run.
    pub rows: Vec<(usize, SuiteRow)>,
}

/// The file a shard writes in its output directory.
pub const SHARD_FILE: &str = "suite-shard.json";

/// [`run_plans`] for one `shard` of the run: every `N`-th of its (scenario, column) runs from
/// the `K`-th, in scenario-then-column order; each row with its position in the whole run.
/// Runs an interrupt left undone are not returned: check `interrupt::requested` before writing.
pub fn run_shard(
    suite: &Suite,
    plans: &[Plan],
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
    jobs: usize,
    shard: crate::batch::Shard,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<(usize, SuiteRow)> {
    let combos: Vec<(usize, &Path, &Plan)> = combinations(suite, plans)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| shard.holds(*i))
        .map(|(i, (p, plan))| (i, p, plan))
        .collect();
    let total = combos.len();
    let slots = crate::batch::run_indexed(
        &combos,
        jobs,
        |&(_, scenario, plan)| run_column(scenario, plan, overrides, registry),
        &|done| progress(done, total),
    );
    slots
        .into_iter()
        .zip(&combos)
        .filter_map(|(row, &(i, _, _))| row.map(|r| (i, r)))
        .collect()
}

/// Writes `OUT/suite-shard.json` (and nothing else: a shard's own summary would judge a
/// strategy on part of the suite).
pub fn write_shard(out: &Path, shard: &SuiteShard) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(shard).map_err(|e| e.to_string())? + "\n";
    let written = crate::batch::write_files(out, &[(SHARD_FILE, json)], Vec::new())?;
    Ok(written
        .into_iter()
        .next()
        .unwrap_or_else(|| out.join(SHARD_FILE)))
}

/// Whether `dir` holds a suite shard (rather than a batch's).
pub fn is_shard_dir(dir: &Path) -> bool {
    dir.join(SHARD_FILE).is_file()
}

/// Joins the shards in `dirs` into the whole run: its suite, columns and rows in the unsharded
/// order. Errors name the directory and the rule: a directory without a shard file; shards of
/// different runs (suite, columns, overrides, version) or shard counts; a shard given twice or
/// missing (named); a row out of its shard. (An interrupted shard writes no file.)
pub fn merge_shards(dirs: &[PathBuf]) -> Result<(Suite, Vec<Plan>, Vec<SuiteRow>), String> {
    let mut shards: Vec<(PathBuf, SuiteShard, crate::batch::Shard)> = Vec::new();
    for dir in dirs {
        let path = dir.join(SHARD_FILE);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let s: SuiteShard =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let k = crate::batch::Shard::parse(&s.shard)
            .map_err(|e| format!("{}: field `shard`: {e}", path.display()))?;
        if let Some((first_dir, first, k0)) = shards.first() {
            let same_run = first.airride_version == s.airride_version
                && first.suite == s.suite
                && first.plans == s.plans
                && first.overrides == s.overrides
                && first.total == s.total;
            if !same_run {
                return Err(format!(
                    "{} is a shard of another suite run than {} (its suite, strategies, \
                     sweeps, --set or airride version differ): merge joins the shards of one run",
                    dir.display(),
                    first_dir.display()
                ));
            }
            if k.count != k0.count {
                return Err(format!(
                    "{} is shard {} but {} is shard {}: the shards of one merge are K/N with \
                     the same N",
                    dir.display(),
                    s.shard,
                    first_dir.display(),
                    first.shard
                ));
            }
        }
        if let Some((other, _, _)) = shards.iter().find(|(_, _, o)| o.index == k.index) {
            return Err(format!(
                "shard {} is given twice: {} and {}",
                s.shard,
                other.display(),
                dir.display()
            ));
        }
        shards.push((dir.clone(), s, k));
    }
    let Some((_, first, k0)) = shards.first() else {
        return Err("merge needs at least one shard directory".to_owned());
    };
    let missing: Vec<String> = (1..=k0.count)
        .filter(|i| !shards.iter().any(|(_, _, k)| k.index == *i))
        .map(|i| format!("{i}/{}", k0.count))
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing shards: {}", missing.join(", ")));
    }
    let (suite, plans, total) = (first.suite.clone(), first.plans.clone(), first.total);
    let mut slots: Vec<Option<SuiteRow>> = vec![None; total];
    for (dir, s, k) in shards {
        for (i, row) in s.rows {
            if i >= total || !k.holds(i) || slots[i].is_some() {
                return Err(format!(
                    "{}: row {i} does not belong to shard {}",
                    dir.display(),
                    s.shard
                ));
            }
            slots[i] = Some(row);
        }
    }
    let rows = slots
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.ok_or_else(|| format!("run {i} of {total} is in no shard")))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((suite, plans, rows))
}

/// One column of a sweep on the handling–comfort front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontRow {
    /// The column's label.
    pub label: String,
    /// Its swept settings, `key=value` joined by `;` (empty for the defaults).
    pub settings: String,
    /// J_roll / hard's, geometric mean over the scenarios tagged for a gain
    /// ([`crate::targets::TAG_PAPER_GAIN`], [`crate::targets::TAG_REVERSAL_GAIN`]), or over
    /// every scenario with held phases if none is tagged.
    pub j_roll_by_hard: Option<f64>,
    /// The largest kick over the suite [N].
    pub max_kick_n: f64,
    /// The largest Wk rms / basic's over the suite.
    pub max_wk_by_basic: Option<f64>,
    /// Comfort and safety targets missed (every target but the gains; `targets`).
    pub comfort_missed: usize,
    /// Gain targets missed (`gain_paper`, `gain_reversal`).
    pub gains_missed: usize,
}

/// The front of every column of `plans` but the references.
pub fn front(suite: &Suite, plans: &[Plan], rows: &[SuiteRow]) -> Vec<FrontRow> {
    plans
        .iter()
        .filter(|p| !REFERENCES.contains(&p.label.as_str()))
        .map(|plan| {
            let mine: Vec<&SuiteRow> = rows
                .iter()
                .filter(|r| r.strategy == plan.label && r.status == "ok")
                .collect();
            let gain_tags = [
                crate::targets::TAG_PAPER_GAIN,
                crate::targets::TAG_REVERSAL_GAIN,
            ];
            let tagged = |r: &SuiteRow| {
                suite
                    .tags_of(&r.scenario)
                    .iter()
                    .any(|t| gain_tags.contains(&t.as_str()))
            };
            let any_tagged = mine.iter().any(|r| tagged(r));
            let (mut log_sum, mut n) = (0.0, 0usize);
            let mut wk: Option<f64> = None;
            for r in &mine {
                if let Some(x) = ratio(
                    r.metrics.j_roll_deg,
                    reference(rows, r, "hard").and_then(|h| h.metrics.j_roll_deg),
                ) && (!any_tagged || tagged(r))
                {
                    log_sum += x.ln();
                    n += 1;
                }
                if let Some(x) = ratio(
                    r.metrics.wk_rms_mps2,
                    reference(rows, r, "basic").and_then(|h| h.metrics.wk_rms_mps2),
                ) {
                    wk = Some(wk.map_or(x, |w: f64| w.max(x)));
                }
            }
            let checks = crate::targets::check(rows, &plan.label, &|s| suite.tags_of(s));
            let missed = |gain: bool| {
                checks
                    .iter()
                    .filter(|c| c.target.starts_with("gain_") == gain && !c.met())
                    .count()
            };
            FrontRow {
                label: plan.label.clone(),
                settings: crate::batch::settings_text(&plan.overrides),
                j_roll_by_hard: (n > 0).then(|| (log_sum / n as f64).exp()),
                max_kick_n: mine
                    .iter()
                    .map(|r| r.metrics.max_kick_n)
                    .fold(0.0, f64::max),
                max_wk_by_basic: wk,
                comfort_missed: missed(false),
                gains_missed: missed(true),
            }
        })
        .collect()
}

/// The front as CSV, one row per column.
pub fn front_csv(front: &[FrontRow]) -> String {
    let header = [
        "label",
        "settings",
        "j_roll_by_hard",
        "max_kick_n",
        "max_wk_by_basic",
        "comfort_missed",
        "gains_missed",
    ];
    crate::batch::csv_text(
        &header,
        front.iter().map(|f| {
            vec![
                f.label.clone(),
                f.settings.clone(),
                num(f.j_roll_by_hard),
                format!("{}", f.max_kick_n),
                num(f.max_wk_by_basic),
                f.comfort_missed.to_string(),
                f.gains_missed.to_string(),
            ]
        }),
    )
}

/// One scenario with one strategy and the `overrides`.
pub fn run_one(
    scenario: &Path,
    strategy: &str,
    overrides: &[(String, String)],
    registry: &Arc<Registry>,
) -> SuiteRow {
    let mut row = SuiteRow {
        scenario: scenario.display().to_string(),
        name: String::new(),
        strategy: strategy.to_owned(),
        status: "ok".to_owned(),
        metrics: SuiteMetrics::default(),
    };
    let model = RunModel::load_in(scenario, overrides, Arc::clone(registry))
        .and_then(|m| m.with_valves(strategy));
    let model = match model {
        Ok(m) => Arc::new(m),
        Err(e) => {
            row.status = e.to_string();
            return row;
        }
    };
    row.name = model.name.clone();
    match measure(&model) {
        Ok(m) => row.metrics = m,
        Err(e) => row.status = e,
    }
    row
}

/// Runs `model` and measures it.
pub fn measure(model: &Arc<RunModel>) -> Result<SuiteMetrics, String> {
    let mut lean = ResidualLean::default();
    let mut openings = (0usize, 0usize);
    let mut last: Option<[(bool, u8); 4]> = None;
    let streamed = stream::run(model, |_, record: &StepRecord, _| {
        lean.sample(record);
        let now = Corner::ALL.map(|c| {
            let r = &record.corners[c];
            (r.valve_open, r.controller_state)
        });
        if let Some(before) = last {
            for (b, n) in before.iter().zip(now) {
                if !b.0 && n.0 {
                    if n.1 == CornerMode::InvOpen.code() {
                        openings.0 += 1;
                    } else {
                        openings.1 += 1;
                    }
                }
            }
        }
        last = Some(now);
        Ok::<_, std::convert::Infallible>(Flow::Continue(()))
    })
    .map_err(|e| match e {
        StreamError::Sim(e) => e.to_string(),
        StreamError::Observer(e) => match e {},
    })?;
    let ix: &RunIndexes = &streamed.indexes;
    let s = &streamed.summary;
    let duration = s.duration_secs.max(f64::MIN_POSITIVE);
    let busiest = Corner::ALL
        .iter()
        .map(|&c| ix.switches[c].openings + ix.switches[c].closings)
        .max()
        .unwrap_or(0);
    Ok(SuiteMetrics {
        peak_roll_deg: s.peak_roll_rad.to_degrees(),
        peak_pitch_deg: s.peak_pitch_rad.to_degrees(),
        j_roll_deg: ix.j_roll_rad.map(f64::to_degrees),
        j_pitch_deg: ix.j_pitch_rad.map(f64::to_degrees),
        residual_lean_deg: lean.max_rad.map(f64::to_degrees),
        max_kick_n: ix.max_kick_n,
        j_z_mps2: ix.j_z_mps2,
        j_z_front_mps2: ix.j_z_front_mps2,
        j_z_rear_mps2: ix.j_z_rear_mps2,
        wk_rms_mps2: ix.weighted_rms_az_mps2,
        switches_per_s: busiest as f64 / duration,
        inversion_openings: openings.0,
        other_openings: openings.1,
    })
}

/// The largest |low-passed roll| at instants the car has been straight for [`SETTLE_SECS`].
#[derive(Debug, Default)]
struct ResidualLean {
    straight_since_secs: Option<f64>,
    max_rad: Option<f64>,
    /// The roll through a first-order low-pass of [`LEAN_FILTER_SECS`], and its last time.
    filtered: Option<(f64, f64)>,
}

impl ResidualLean {
    fn sample(&mut self, r: &StepRecord) {
        let roll = match self.filtered {
            None => r.roll_rad,
            Some((y, t)) => {
                let alpha = 1.0 - (-(r.time_secs - t) / LEAN_FILTER_SECS).exp();
                y + alpha * (r.roll_rad - y)
            }
        };
        self.filtered = Some((roll, r.time_secs));
        let straight = r.steering_wheel_rad.abs() <= CENTRED_WHEEL_DEG.to_radians()
            && r.ay_mps2.abs() < STRAIGHT_AY_MPS2;
        if !straight {
            self.straight_since_secs = None;
            return;
        }
        let since = *self.straight_since_secs.get_or_insert(r.time_secs);
        if r.time_secs - since >= SETTLE_SECS - 1e-9 {
            let lean = roll.abs();
            self.max_rad = Some(self.max_rad.map_or(lean, |m: f64| m.max(lean)));
        }
    }
}

/// The figures that are normalized, with how to read each off a row.
type Metric = (&'static str, fn(&SuiteMetrics) -> Option<f64>);

/// Normalized figures: (column name, value).
const NORMALIZED: [Metric; 6] = [
    ("peak_roll", |m| Some(m.peak_roll_deg)),
    ("j_roll", |m| m.j_roll_deg),
    ("peak_pitch", |m| Some(m.peak_pitch_deg)),
    ("wk_rms", |m| m.wk_rms_mps2),
    ("j_z", |m| m.j_z_mps2),
    ("max_kick", |m| Some(m.max_kick_n)),
];

/// `value / reference`, where both exist and the reference is not 0.
fn ratio(value: Option<f64>, reference: Option<f64>) -> Option<f64> {
    match (value, reference) {
        (Some(v), Some(r)) if r.abs() > 1e-12 && v.is_finite() => Some(v / r),
        _ => None,
    }
}

/// The row of `strategy` on the scenario of `row`.
fn reference<'a>(rows: &'a [SuiteRow], row: &SuiteRow, strategy: &str) -> Option<&'a SuiteRow> {
    reference_row(rows, &row.scenario, strategy)
}

fn num(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| format!("{v}"))
}

/// The summary as CSV: one row per run, its figures, then each normalized figure by hard
/// (`_by_hard`) and by basic (`_by_basic`), empty where either is missing.
pub fn to_csv(rows: &[SuiteRow]) -> String {
    let mut header: Vec<String> = [
        "scenario",
        "name",
        "strategy",
        "status",
        "peak_roll_deg",
        "peak_pitch_deg",
        "j_roll_deg",
        "j_pitch_deg",
        "residual_lean_deg",
        "max_kick_n",
        "j_z_mps2",
        "j_z_front_mps2",
        "j_z_rear_mps2",
        "wk_rms_mps2",
        "switches_per_s",
        "inversion_openings",
        "other_openings",
    ]
    .map(str::to_owned)
    .to_vec();
    for reference in ["hard", "basic"] {
        for (name, _) in NORMALIZED {
            header.push(format!("{name}_by_{reference}"));
        }
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let records = rows.iter().map(|r| {
        let m = &r.metrics;
        let ok = r.status == "ok";
        let v = |x: f64| if ok { format!("{x}") } else { String::new() };
        let o = |x: Option<f64>| if ok { num(x) } else { String::new() };
        let n = |x: usize| if ok { x.to_string() } else { String::new() };
        let mut fields = vec![
            r.scenario.clone(),
            r.name.clone(),
            r.strategy.clone(),
            r.status.clone(),
            v(m.peak_roll_deg),
            v(m.peak_pitch_deg),
            o(m.j_roll_deg),
            o(m.j_pitch_deg),
            o(m.residual_lean_deg),
            v(m.max_kick_n),
            o(m.j_z_mps2),
            o(m.j_z_front_mps2),
            o(m.j_z_rear_mps2),
            o(m.wk_rms_mps2),
            v(m.switches_per_s),
            n(m.inversion_openings),
            n(m.other_openings),
        ];
        for strategy in ["hard", "basic"] {
            let reference = reference(rows, r, strategy);
            for (_, get) in NORMALIZED {
                let x = if ok {
                    ratio(get(m), reference.and_then(|h| get(&h.metrics)))
                } else {
                    None
                };
                fields.push(num(x));
            }
        }
        fields
    });
    crate::batch::csv_text(&header, records)
}

/// The summary as a Markdown table: the figures most read, normalized by hard and basic.
pub fn to_markdown(suite: &Suite, rows: &[SuiteRow]) -> String {
    let mut s = format!(
        "# Suite `{}`\n\n{}\n\n",
        suite.name,
        suite.description.trim()
    );
    s.push_str(
        "| scenario | strategy | peak roll [°] | /hard | /basic | J_roll /hard | residual lean [°] | max kick [N] | Wk rms /basic | J_z /basic | switches/s |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let f = |x: Option<f64>, digits: usize| {
        x.map_or_else(|| "–".to_owned(), |v| format!("{v:.digits$}"))
    };
    for r in rows {
        if r.status != "ok" {
            s.push_str(&format!(
                "| {} | {} | {} |\n",
                r.name_or_path(),
                r.strategy,
                r.status.replace('|', "\\|")
            ));
            continue;
        }
        let m = &r.metrics;
        let hard = reference(rows, r, "hard").map(|h| h.metrics);
        let basic = reference(rows, r, "basic").map(|h| h.metrics);
        s.push_str(&format!(
            "| {} | {} | {:.2} | {} | {} | {} | {} | {:.0} | {} | {} | {:.2} |\n",
            r.name_or_path(),
            r.strategy,
            m.peak_roll_deg,
            f(
                ratio(Some(m.peak_roll_deg), hard.map(|h| h.peak_roll_deg)),
                3
            ),
            f(
                ratio(Some(m.peak_roll_deg), basic.map(|h| h.peak_roll_deg)),
                3
            ),
            f(ratio(m.j_roll_deg, hard.and_then(|h| h.j_roll_deg)), 3),
            f(m.residual_lean_deg, 2),
            m.max_kick_n,
            f(ratio(m.wk_rms_mps2, basic.and_then(|h| h.wk_rms_mps2)), 3),
            f(ratio(m.j_z_mps2, basic.and_then(|h| h.j_z_mps2)), 3),
            m.switches_per_s,
        ));
    }
    let has = |name: &str| rows.iter().any(|r| r.strategy == name && r.status == "ok");
    if REFERENCES.iter().all(|r| has(r)) {
        let mut judged: Vec<&str> = Vec::new();
        for r in rows {
            if !REFERENCES.contains(&r.strategy.as_str()) && !judged.contains(&&*r.strategy) {
                judged.push(&r.strategy);
            }
        }
        for strategy in judged {
            let checks = crate::targets::check(rows, strategy, &|scenario| suite.tags_of(scenario));
            s.push('\n');
            s.push_str(&crate::targets::to_markdown(strategy, &checks));
        }
    }
    s
}

impl Suite {
    /// The tags of the scenario whose file is `scenario` (as the rows name it), none if it is
    /// not in the suite.
    pub fn tags_of(&self, scenario: &str) -> Vec<String> {
        self.scenarios
            .iter()
            .find(|(p, _)| p.display().to_string() == scenario)
            .map(|(_, tags)| tags.clone())
            .unwrap_or_default()
    }
}

impl SuiteRow {
    fn name_or_path(&self) -> &str {
        if self.name.is_empty() {
            &self.scenario
        } else {
            &self.name
        }
    }
}

/// The heatmap of one figure normalized by `reference`: scenarios × strategies.
fn heatmap_values(
    rows: &[SuiteRow],
    strategies: &[String],
    scenarios: &[String],
    get: fn(&SuiteMetrics) -> Option<f64>,
    reference: &str,
) -> Vec<Vec<Option<f64>>> {
    scenarios
        .iter()
        .map(|scenario| {
            strategies
                .iter()
                .map(|strategy| {
                    let row = reference_row(rows, scenario, strategy)?;
                    let base = reference_row(rows, scenario, reference)?;
                    ratio(get(&row.metrics), get(&base.metrics))
                })
                .collect()
        })
        .collect()
}

/// The successful row of `strategy` on `scenario`.
fn reference_row<'a>(rows: &'a [SuiteRow], scenario: &str, strategy: &str) -> Option<&'a SuiteRow> {
    rows.iter()
        .find(|r| r.scenario == scenario && r.strategy == strategy && r.status == "ok")
}

/// Writes `summary.csv`, `summary.json`, `summary.md`, `heatmap-roll.{png,svg}` (peak |roll|
/// by hard) and `heatmap-comfort.{png,svg}` (Wk rms by basic) into `out`, all moved into
/// place together (or none). Returns the files written.
pub fn write(
    out: &Path,
    suite: &Suite,
    strategies: &[String],
    rows: &[SuiteRow],
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(rows).map_err(|e| e.to_string())? + "\n";
    let files = vec![
        ("summary.csv", to_csv(rows)),
        ("summary.json", json),
        ("summary.md", to_markdown(suite, rows)),
    ];
    let mut written = crate::batch::write_files(out, &files, Vec::new())?;
    let scenarios: Vec<String> = suite
        .scenarios
        .iter()
        .map(|(p, _)| p.display().to_string())
        .collect();
    let labels: Vec<String> = scenarios
        .iter()
        .map(|s| {
            rows.iter()
                .find(|r| &r.scenario == s && !r.name.is_empty())
                .map_or_else(|| s.clone(), |r| r.name.clone())
        })
        .collect();
    // (file stem, what the cells hold, the figure, the reference strategy)
    type Map = (
        &'static str,
        &'static str,
        fn(&SuiteMetrics) -> Option<f64>,
        &'static str,
    );
    let maps: [Map; 2] = [
        (
            "heatmap-roll",
            "peak |roll| / hard",
            |m| Some(m.peak_roll_deg),
            "hard",
        ),
        (
            "heatmap-comfort",
            "Wk rms of a_z / basic",
            |m| m.wk_rms_mps2,
            "basic",
        ),
    ];
    for (stem, metric, get, reference) in maps {
        let values = heatmap_values(rows, strategies, &scenarios, get, reference);
        let png = out.join(format!("{stem}.png"));
        let svg = out.join(format!("{stem}.svg"));
        let title = format!("{}: {metric}", suite.name);
        airride_report::heatmap::write_heatmap(
            &airride_report::heatmap::Heatmap {
                title: &title,
                metric,
                rows: &labels,
                columns: strategies,
                values: &values,
            },
            &png,
            &svg,
        )
        .map_err(|e| e.to_string())?;
        written.push(png);
        written.push(svg);
    }
    Ok(written)
}

/// Writes the front of a sweep into `out`: `front.csv` and the figures `front-kick.{png,svg}`
/// and `front-wk.{png,svg}` (each setting's J_roll / hard against its largest kick and its
/// largest Wk rms / basic; the defaults marked). Returns the files written.
pub fn write_front(out: &Path, suite: &Suite, front: &[FrontRow]) -> Result<Vec<PathBuf>, String> {
    let mut written =
        crate::batch::write_files(out, &[("front.csv", front_csv(front))], Vec::new())?;
    let points: Vec<airride_report::front::FrontPoint> = front
        .iter()
        .map(|f| airride_report::front::FrontPoint {
            label: f.label.clone(),
            j_roll_by_hard: f.j_roll_by_hard.unwrap_or(f64::NAN),
            max_kick_n: f.max_kick_n,
            max_wk_by_basic: f.max_wk_by_basic.unwrap_or(f64::NAN),
            comfort_missed: f.comfort_missed,
            is_default: f.settings.is_empty(),
        })
        .collect();
    let title = format!(
        "suite {}: J_roll against comfort, one point per setting",
        suite.name
    );
    written.extend(
        airride_report::front::write_front(&title, &points, out).map_err(|e| e.to_string())?,
    );
    Ok(written)
}
