//! One run with its outputs: the simulation loop that `run` and `batch` share, feeding every
//! requested recorder (CSV, Rerun file or viewer, MCAP) after each step. A run that fails
//! leaves none of its files behind.

use std::path::PathBuf;
use std::sync::Arc;

use airride_mcap::McapRecorder;
use airride_record::{CsvWriter, RecordError};
use airride_rerun::RerunRecorder;
use airride_sim::indexes::{self, RunIndexes};
use airride_sim::{RunModel, RunSummary, SimError, Simulation, StepRecord, Summarizer};

/// What a run writes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    /// One CSV row per recorded step.
    pub csv: Option<PathBuf>,
    /// A Rerun recording file.
    pub rrd: Option<PathBuf>,
    /// A running Rerun viewer to stream to (`rerun+http://HOST:PORT/proxy`).
    pub connect: Option<String>,
    /// An MCAP file.
    pub mcap: Option<PathBuf>,
    /// Pose the car in 3D at this rate [Hz] (default: every recorded step).
    pub pose_rate_hz: Option<f64>,
}

impl Outputs {
    /// The files this run writes, in a fixed order.
    pub fn files(&self) -> Vec<&PathBuf> {
        [&self.csv, &self.rrd, &self.mcap]
            .into_iter()
            .flatten()
            .collect()
    }
}

/// Why a run produced no result.
#[derive(Debug)]
pub enum RunError {
    /// The simulation failed (diverged, or the model could not be built).
    Sim(SimError),
    /// An output could not be written.
    Record(RecordError),
    /// An option is out of range.
    Option(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => e.fmt(f),
            RunError::Record(e) => e.fmt(f),
            RunError::Option(e) => f.write_str(e),
        }
    }
}

impl From<RecordError> for RunError {
    fn from(e: RecordError) -> Self {
        RunError::Record(e)
    }
}

/// A finished run.
#[derive(Debug)]
pub struct Outcome {
    /// Its summary.
    pub summary: RunSummary,
    /// The paper's indexes.
    pub indexes: RunIndexes,
    /// The files written.
    pub written: Vec<PathBuf>,
}

/// Turns `--connect` input into a gRPC URL: `HOST:PORT` becomes
/// `rerun+http://HOST:PORT/proxy`; a full `rerun+http(s)://` URL is kept; nothing gives
/// the viewer's default address.
pub fn connect_url(addr: Option<&str>) -> Result<String, String> {
    let Some(addr) = addr.map(str::trim).filter(|a| !a.is_empty()) else {
        return Ok(airride_rerun::DEFAULT_CONNECT_URL.to_owned());
    };
    if addr.starts_with("rerun+http://") || addr.starts_with("rerun+https://") {
        return Ok(addr.to_owned());
    }
    let valid = addr
        .rsplit_once(':')
        .is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok());
    if valid {
        Ok(format!("rerun+http://{addr}/proxy"))
    } else {
        Err(format!(
            "--connect `{addr}`: expected HOST:PORT (e.g. 127.0.0.1:9876) or a rerun+http://HOST:PORT/proxy URL"
        ))
    }
}

/// Every n-th recorded sample that is posed for `rate_hz`.
fn pose_every_samples(model: &RunModel, rate_hz: Option<f64>) -> Result<u32, RunError> {
    let Some(rate_hz) = rate_hz else {
        return Ok(1);
    };
    let sample_hz = 1.0 / (model.step_secs * f64::from(model.record_every_steps.max(1)));
    if !(rate_hz > 0.0 && rate_hz.is_finite()) {
        return Err(RunError::Option(format!(
            "--pose-rate-hz {rate_hz}: must be a positive number of poses per second"
        )));
    }
    Ok((sample_hz / rate_hz)
        .round()
        .clamp(1.0, f64::from(u32::MAX)) as u32)
}

struct Recorders {
    csv: Option<CsvWriter>,
    rerun: Vec<RerunRecorder>,
    mcap: Option<McapRecorder>,
    every: u64,
}

impl Recorders {
    fn open(model: &RunModel, outputs: &Outputs) -> Result<Self, RunError> {
        let pose_every_samples = pose_every_samples(model, outputs.pose_rate_hz)?;
        let csv = outputs.csv.as_deref().map(CsvWriter::create).transpose()?;
        let rerun_options = airride_rerun::Options { pose_every_samples };
        let mut rerun = Vec::new();
        if let Some(path) = &outputs.rrd {
            rerun.push(RerunRecorder::create(
                airride_rerun::Target::File(path.clone()),
                model,
                rerun_options,
            )?);
        }
        if let Some(url) = &outputs.connect {
            rerun.push(RerunRecorder::create(
                airride_rerun::Target::Connect(url.clone()),
                model,
                rerun_options,
            )?);
        }
        let mcap = outputs
            .mcap
            .as_deref()
            .map(|p| McapRecorder::create(p, model, airride_mcap::Options { pose_every_samples }))
            .transpose()?;
        Ok(Self {
            csv,
            rerun,
            mcap,
            every: u64::from(model.record_every_steps.max(1)),
        })
    }

    fn step(&mut self, step: u64, record: &StepRecord, sim: &Simulation) -> Result<(), RunError> {
        if let Some(w) = self.csv.as_mut()
            && step.is_multiple_of(self.every)
        {
            w.write(record)?;
        }
        for r in &mut self.rerun {
            r.record(record, sim.kinematics())?;
        }
        if let Some(m) = self.mcap.as_mut() {
            m.record(record, sim.kinematics())?;
        }
        Ok(())
    }

    fn finish(self) -> Result<Vec<PathBuf>, RunError> {
        let mut written = Vec::new();
        if let Some(w) = self.csv {
            written.push(w.finish()?);
        }
        for r in self.rerun {
            written.extend(r.finish()?);
        }
        if let Some(m) = self.mcap {
            written.push(m.finish()?);
        }
        Ok(written)
    }
}

/// Runs `model` to its end, writing `outputs`. `progress(step, time_s)` is called every 200
/// steps.
pub fn simulate(
    model: &Arc<RunModel>,
    outputs: &Outputs,
    mut progress: impl FnMut(u64, f64),
) -> Result<Outcome, RunError> {
    let mut sim = Simulation::new(Arc::clone(model)).map_err(RunError::Sim)?;
    let mut recorders = Recorders::open(model, outputs)?;
    let mut summary = Summarizer::new(model.duration_secs);
    let (_, total) = sim.progress();
    let mut records: Vec<StepRecord> = Vec::with_capacity(total as usize);
    let mut step = 0_u64;
    while !sim.is_finished() {
        let record = *sim.step().map_err(RunError::Sim)?;
        step += 1;
        if step.is_multiple_of(200) {
            progress(step, record.time_s);
        }
        summary.add(&record);
        records.push(record);
        recorders.step(step, &record, &sim)?;
    }
    let written = recorders.finish()?;
    Ok(Outcome {
        summary: summary.finish(),
        indexes: indexes::compute(&records, model.step_secs),
        written,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connect_addresses() {
        assert_eq!(
            connect_url(None).unwrap(),
            airride_rerun::DEFAULT_CONNECT_URL
        );
        assert_eq!(
            connect_url(Some("127.0.0.1:9000")).unwrap(),
            "rerun+http://127.0.0.1:9000/proxy"
        );
        assert_eq!(
            connect_url(Some("rerun+http://localhost:9877/proxy")).unwrap(),
            "rerun+http://localhost:9877/proxy"
        );
        for bad in ["localhost", ":9000", "host:port", "127.0.0.1:99999"] {
            assert!(connect_url(Some(bad)).is_err(), "{bad}");
        }
    }
}
