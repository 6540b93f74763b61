//! Figures and comparison tables of airride runs.
//!
//! Two entry points, both behind commands of the `airride` binary:
//!
//! - [`compare`] runs one scenario with every valve mode (soft, hard, basic, paper,
//!   multichamber), computes the paper's indexes of each run and their ratios to the
//!   passive-hard car's, and writes `compare.md`, `compare.csv` and two figures: the roll of
//!   every mode against time and a bar chart of the normalized indexes.
//! - [`report`] regenerates the paper's figures from the simulator: the elastic maps of one
//!   corner, the braking (kick-force) experiment, the chicane (maneuver-inversion) experiment
//!   and the bar chart of the normalized indexes.
//!
//! Every figure is written twice, as SVG and as PNG. Text in the PNGs is drawn with the
//! DejaVu Sans font bundled in the crate (`assets/`), so rendering needs nothing installed on
//! the machine. Like every library crate of airride, this one never prints: it returns the
//! tables and the paths it wrote.
//!
//! ```no_run
//! use std::path::Path;
//! let cmp = airride_report::compare(
//!     Path::new("scenarios/paper-chicane.toml"),
//!     &[],
//!     Path::new("out/compare"),
//! )?;
//! println!("{}", cmp.comparison.markdown());
//! let figures = airride_report::report(Path::new("scenarios"), Path::new("out/report"))?;
//! # Ok::<(), airride_report::ReportError>(())
//! ```

mod compare;
pub mod front;
pub mod heatmap;
mod paper;
mod plot;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use airride_sim::indexes::RunIndexes;
use airride_sim::stream::{self, Flow, StreamError};
use airride_sim::{Corner, RunModel, SimError, StepRecord};

pub use compare::{CompareOutput, CompareRow, Comparison, compare};
pub use paper::{FIGURE_SIZES, report};

/// What can go wrong producing a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A scenario did not load or a run failed.
    #[error("{0}")]
    Sim(#[from] SimError),
    /// A file or directory could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A figure could not be drawn or written.
    #[error("{path}: cannot draw the figure: {message}")]
    Plot {
        /// The figure file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// The air-spring parameters were rejected.
    #[error("air spring: {0}")]
    Spring(String),
}

/// One simulated run: its indexes, and the records its figures need (at most
/// [`PLOT_RECORDS`] evenly spaced ones, plus those on either side of each valve switch).
#[derive(Debug)]
pub(crate) struct Run {
    pub mode: String,
    pub model: Arc<RunModel>,
    pub records: Vec<StepRecord>,
    pub indexes: RunIndexes,
}

/// Runs `scenario` (with `overrides`) once per mode in `modes`, in parallel; results in the
/// order of `modes`.
pub(crate) fn run_modes(
    scenario: &Path,
    overrides: &[(String, String)],
    modes: &[&str],
) -> Result<Vec<Run>, ReportError> {
    let base = RunModel::load(scenario, overrides)?;
    let models = modes
        .iter()
        .map(|&m| {
            base.with_valves(m)
                .map(|model| (m.to_owned(), Arc::new(model)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    run_models(models)
}

/// Runs every (mode, model) pair on its own thread.
pub(crate) fn run_models(models: Vec<(String, Arc<RunModel>)>) -> Result<Vec<Run>, ReportError> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = models
            .into_iter()
            .map(|(mode, model)| scope.spawn(move || simulate(mode, model)))
            .collect();
        handles
            .into_iter()
            .map(|h| match h.join() {
                Ok(result) => result,
                Err(panic) => std::panic::resume_unwind(panic),
            })
            .collect()
    })
}

/// Most records a run keeps for its figures (besides the ones around valve switches).
const PLOT_RECORDS: u64 = 20_000;

fn simulate(mode: String, model: Arc<RunModel>) -> Result<Run, ReportError> {
    let every = model.steps_total().div_ceil(PLOT_RECORDS).max(1);
    let mut records: Vec<StepRecord> = Vec::new();
    let mut previous: Option<StepRecord> = None;
    let streamed = stream::run(&model, |step, record, _| {
        // Every `every`-th record, and the two on either side of every valve switch, so that
        // the figures mark each switch at its step.
        let switched = previous.is_some_and(|p| {
            Corner::ALL
                .iter()
                .any(|&c| p.corners[c].valve_open != record.corners[c].valve_open)
        });
        if switched
            && let Some(p) = previous
            && records.last().is_none_or(|l| l.time_secs < p.time_secs)
        {
            records.push(p);
        }
        if switched || step % every == 0 || step == 1 {
            records.push(*record);
        }
        previous = Some(*record);
        Ok::<_, std::convert::Infallible>(Flow::Continue(()))
    })
    .map_err(|e| match e {
        StreamError::Sim(e) => ReportError::Sim(e),
        StreamError::Observer(never) => match never {},
    })?;
    if let Some(p) = previous
        && records.last().is_none_or(|l| l.time_secs < p.time_secs)
    {
        records.push(p);
    }
    Ok(Run {
        mode,
        model,
        records,
        indexes: streamed.indexes,
    })
}

/// Creates `dir` (and its parents).
pub(crate) fn create_dir(dir: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_owned(),
        source,
    })
}

/// Writes `text` to `path`.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Io {
        path: path.to_owned(),
        source,
    })
}

/// The plot colour of a valve strategy: fixed for the bundled ones, one of a few others (by
/// the name's bytes, so a strategy keeps its colour from figure to figure) for the rest.
pub(crate) fn mode_color(mode: &str) -> plotters::style::RGBColor {
    use plot::colors;
    match mode {
        "soft" => colors::SOFT,
        "hard" => colors::HARD,
        "basic" => colors::BASIC,
        "paper" => colors::PAPER,
        "multichamber" => colors::MULTICHAMBER,
        other => {
            const OTHERS: [plotters::style::RGBColor; 4] = [
                plotters::style::RGBColor(140, 86, 75),
                plotters::style::RGBColor(227, 119, 194),
                plotters::style::RGBColor(188, 189, 34),
                plotters::style::RGBColor(23, 190, 207),
            ];
            let h = other
                .bytes()
                .fold(0usize, |h, b| h.wrapping_mul(31).wrapping_add(b as usize));
            OTHERS[h % OTHERS.len()]
        }
    }
}
