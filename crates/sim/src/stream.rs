//! The one run loop: a [`Simulation`] stepped to its end, each step's record handed to an
//! observer (a CSV writer, a recorder, a plot buffer, a test) as soon as it exists, with the
//! run's summary and indexes accumulated on the way. Nothing here keeps the records: memory
//! does not grow with simulated time.
//!
//! `airride run`, `batch`, `compare`, `report`, the benchmarks and the whole-car tests all run
//! through [`run`], so they see the same steps and compute the same indexes.

use std::ops::ControlFlow;
use std::sync::Arc;

use crate::error::SimError;
use crate::indexes::{IndexAccumulator, RunIndexes};
use crate::record::StepRecord;
use crate::run::RunModel;
use crate::simulation::Simulation;
use crate::summary::{RunSummary, Summarizer};

/// What a finished (or stopped) streaming run gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Streamed {
    /// Peaks and final-window means.
    pub summary: RunSummary,
    /// The paper's indexes.
    pub indexes: RunIndexes,
    /// Steps taken.
    pub steps: u64,
    /// Whether the observer stopped the run before its end (an interrupt).
    pub stopped_early: bool,
}

/// Why a streaming run gave no result.
#[derive(Debug)]
pub enum StreamError<E> {
    /// The simulation failed (it diverged, or a controller refused its input).
    Sim(SimError),
    /// The observer failed (an output could not be written).
    Observer(E),
}

impl<E: std::fmt::Display> std::fmt::Display for StreamError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StreamError::Sim(e) => e.fmt(f),
            StreamError::Observer(e) => e.fmt(f),
        }
    }
}

impl<E: std::fmt::Debug + std::fmt::Display> std::error::Error for StreamError<E> {}

/// What the observer says after a step: go on, or stop the run here (an interrupt: the
/// result is then marked [`Streamed::stopped_early`]).
pub type Flow = ControlFlow<()>;

/// Steps a new simulation of `model` to its end, calling `observe(step, record, sim)` after
/// every step (`step` counts from 1) with the state the record describes.
///
/// # Errors
/// [`StreamError::Sim`] when the simulation fails at a step;
/// [`StreamError::Observer`] when `observe` fails. Either way nothing of the run is returned.
pub fn run<E>(
    model: &Arc<RunModel>,
    observe: impl FnMut(u64, &StepRecord, &Simulation) -> Result<Flow, E>,
) -> Result<Streamed, StreamError<E>> {
    let sim = Simulation::new(Arc::clone(model));
    run_simulation(sim, observe)
}

/// [`run`] on a simulation already built (its remaining steps).
///
/// # Errors
/// As [`run`].
pub fn run_simulation<E>(
    mut sim: Simulation,
    mut observe: impl FnMut(u64, &StepRecord, &Simulation) -> Result<Flow, E>,
) -> Result<Streamed, StreamError<E>> {
    let model = Arc::clone(sim.run_model());
    let mut summary = Summarizer::new(model.duration_secs);
    let mut indexes = IndexAccumulator::new(model.step_secs);
    if model.path.is_some() {
        // A path-following driver steers in closed loop: no held steering phases.
        indexes = indexes.with_closed_loop_steering();
    }
    let mut steps = 0_u64;
    let mut stopped_early = false;
    while !sim.is_finished() {
        let record = *sim.step().map_err(StreamError::Sim)?;
        steps += 1;
        summary.add(&record);
        indexes.add(&record);
        if observe(steps, &record, &sim).map_err(StreamError::Observer)? == Flow::Break(()) {
            stopped_early = !sim.is_finished();
            break;
        }
    }
    Ok(Streamed {
        summary: summary.finish(),
        indexes: indexes.finish(),
        steps,
        stopped_early,
    })
}

/// Runs `model` to its end with no observer.
///
/// # Errors
/// As [`run`].
pub fn run_quiet(model: &Arc<RunModel>) -> Result<Streamed, SimError> {
    run(model, |_, _, _| {
        Ok::<_, std::convert::Infallible>(Flow::Continue(()))
    })
    .map_err(|e| match e {
        StreamError::Sim(e) => e,
        StreamError::Observer(never) => match never {},
    })
}
