//! The valve controller of the four corners: the closed set of policies, the immutable
//! controller, its state and the per-step update.

use crate::Corner;
use crate::basic::{self, BasicParams};
use crate::corner::{CornerMode, CornerReport, CornerSignals, CornerState, ValveEvent};
use crate::error::ControlError;
use crate::estimate::{
    DEFAULT_FAST_CUTOFF_HZ, DEFAULT_SLOW_CUTOFF_HZ, EstimateState, LoadTransferEstimate,
    LoadTransferEstimator,
};
use crate::geometry::EcuGeometry;
use crate::multichamber::{self, MultichamberParams};

/// What the ECU measures at one step: all the controller ever sees.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EcuInputs {
    /// The time of this sample \[s\]. It should advance by the `dt_secs` given to
    /// [`ValveController::update`]; the dwell and backup timers run on it.
    pub time_secs: f64,
    /// Longitudinal CoG acceleration [m/s²], > 0 accelerating (ISO 8855 x forward).
    pub ax_mps2: f64,
    /// Lateral CoG acceleration [m/s²], > 0 in a left turn (ISO 8855 y left).
    pub ay_mps2: f64,
    /// Suspension strokes FL, FR, RL, RR \[m\], positive in compression.
    pub stroke_m: [f64; 4],
    /// Steering-wheel rate [rad/s], positive turning left. Read only by the optional
    /// steering lead of the multichamber logic; 0 when not measured.
    pub steering_wheel_rate_radps: f64,
    /// Steering-wheel angle \[rad\], positive to the left (for the steering lead).
    pub steering_wheel_rad: f64,
}

impl EcuInputs {
    /// The first input that is NaN or infinite.
    fn check_finite(&self) -> Result<(), ControlError> {
        const STROKE: [&str; 4] = ["stroke_m[0]", "stroke_m[1]", "stroke_m[2]", "stroke_m[3]"];
        let scalars = [
            ("time_secs", self.time_secs),
            ("ax_mps2", self.ax_mps2),
            ("ay_mps2", self.ay_mps2),
            ("steering_wheel_rate_radps", self.steering_wheel_rate_radps),
            ("steering_wheel_rad", self.steering_wheel_rad),
        ];
        let strokes = STROKE.into_iter().zip(self.stroke_m);
        for (quantity, value) in scalars.into_iter().chain(strokes) {
            if !value.is_finite() {
                return Err(ControlError::NonFiniteInput {
                    quantity,
                    value,
                    time_secs: self.time_secs,
                });
            }
        }
        Ok(())
    }
}

/// The valve policy of every corner: a closed set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerKind {
    /// Every valve always open.
    PassiveSoft,
    /// Every valve always closed.
    PassiveHard,
    /// The basic hardening logic, controller (a).
    Basic(BasicParams),
    /// The multichamber-oriented logic, controller (b), with its optional refinements.
    Multichamber(MultichamberParams),
}

impl ControllerKind {
    /// A short name: `passive_soft`, `passive_hard`, `basic`, `multichamber`.
    pub const fn name(&self) -> &'static str {
        match self {
            ControllerKind::PassiveSoft => "passive_soft",
            ControllerKind::PassiveHard => "passive_hard",
            ControllerKind::Basic(_) => "basic",
            ControllerKind::Multichamber(_) => "multichamber",
        }
    }

    /// Fast and slow cut-offs of the estimate. The passive policies use neither estimate and
    /// the basic one not F_slow; they still compute them for the report: at the defaults,
    /// and for the basic logic its own fast cut-off with the default slow one (or a tenth of
    /// the fast one, if that is lower).
    fn cutoffs_hz(&self) -> (f64, f64) {
        match self {
            ControllerKind::PassiveSoft | ControllerKind::PassiveHard => {
                (DEFAULT_FAST_CUTOFF_HZ, DEFAULT_SLOW_CUTOFF_HZ)
            }
            ControllerKind::Basic(p) => (
                p.fast_cutoff_hz,
                DEFAULT_SLOW_CUTOFF_HZ.min(0.1 * p.fast_cutoff_hz),
            ),
            ControllerKind::Multichamber(p) => (p.fast_cutoff_hz, p.slow_cutoff_hz),
        }
    }

    fn validate(&self) -> Result<(), ControlError> {
        match self {
            ControllerKind::PassiveSoft | ControllerKind::PassiveHard => Ok(()),
            ControllerKind::Basic(p) => p.validate(),
            ControllerKind::Multichamber(p) => p.validate(),
        }
    }

    fn initial_mode(&self) -> CornerMode {
        match self {
            ControllerKind::PassiveHard => CornerMode::Hard,
            _ => CornerMode::Soft,
        }
    }
}

/// One valve controller per corner, all four with the same policy. Immutable: the geometry,
/// the policy and its parameters; everything that advances is in [`ControllerState`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValveController {
    estimator: LoadTransferEstimator,
    kind: ControllerKind,
}

/// Everything the controller remembers between steps: the estimate's filters and each
/// corner's memory. Copy; part of the simulation state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    estimate: EstimateState,
    corners: [CornerState; 4],
}

impl ControllerState {
    /// The corners' memory, FL, FR, RL, RR.
    pub fn corners(&self) -> &[CornerState; 4] {
        &self.corners
    }

    /// One corner's memory.
    pub fn corner(&self, corner: Corner) -> &CornerState {
        &self.corners[corner.index()]
    }

    /// The valve commands, FL, FR, RL, RR: true for open (soft).
    pub fn valve_open(&self) -> [bool; 4] {
        self.corners.map(|c| c.valve_open())
    }

    /// The estimate's filter memory.
    pub fn estimate(&self) -> &EstimateState {
        &self.estimate
    }
}

impl ValveController {
    /// Validates the geometry and the policy's parameters.
    pub fn new(geometry: EcuGeometry, kind: ControllerKind) -> Result<Self, ControlError> {
        kind.validate()?;
        let (fast_hz, slow_hz) = kind.cutoffs_hz();
        let estimator = LoadTransferEstimator::new(geometry, fast_hz, slow_hz)?;
        Ok(Self { estimator, kind })
    }

    /// The policy and its parameters.
    pub fn kind(&self) -> &ControllerKind {
        &self.kind
    }

    /// The load-transfer estimate's configuration.
    pub fn estimator(&self) -> &LoadTransferEstimator {
        &self.estimator
    }

    /// Checks a step: finite, > 0, and both cut-offs below its Nyquist rate. `update` makes
    /// the same check at every step.
    pub fn validate_for_dt(&self, dt_secs: f64) -> Result<(), ControlError> {
        self.estimator.validate_for_dt(dt_secs)
    }

    /// Filters at rest (every estimate 0); every corner SOFT (HARD for `PassiveHard`), no
    /// switch yet, so the first closing needs no dwell.
    pub fn initial_state(&self) -> ControllerState {
        ControllerState {
            estimate: self.estimator.initial_state(),
            corners: [CornerState::new(self.kind.initial_mode()); 4],
        }
    }

    /// As [`Self::initial_state`], but with the filters settled on this sample's Ax and Ay.
    /// The corners still start SOFT: with a steady load beyond T1 the first `update` closes
    /// them, recording that step's stroke as z_c.
    pub fn initial_state_at(&self, inputs: &EcuInputs) -> Result<ControllerState, ControlError> {
        inputs.check_finite()?;
        Ok(ControllerState {
            estimate: self
                .estimator
                .initial_state_at(inputs.ax_mps2, inputs.ay_mps2),
            corners: [CornerState::new(self.kind.initial_mode()); 4],
        })
    }

    /// One control step of length `dt_secs` ending at `inputs.time_secs`: the filters take the
    /// sample, then each corner's guards are evaluated once. Returns what each corner did,
    /// FL, FR, RL, RR. Allocation-free.
    ///
    /// Errors, leaving `state` untouched: a step that is not finite and > 0 or puts a
    /// cut-off at or above the Nyquist rate; a non-finite input.
    pub fn update(
        &self,
        state: &mut ControllerState,
        inputs: &EcuInputs,
        dt_secs: f64,
    ) -> Result<[CornerReport; 4], ControlError> {
        self.validate_for_dt(dt_secs)?;
        inputs.check_finite()?;
        let estimate: LoadTransferEstimate =
            self.estimator
                .update(&mut state.estimate, inputs.ax_mps2, inputs.ay_mps2, dt_secs);
        // Which corners' inversion openings wait on the kick cap, from the state the step
        // starts with (the inversion sync of `multichamber`).
        let capped: [bool; 4] = std::array::from_fn(|i| match &self.kind {
            ControllerKind::Multichamber(p) if p.inversion_sync_secs > 0.0 => {
                multichamber::waits_on_cap(p, &state.corners[i], inputs.stroke_m[i])
            }
            _ => false,
        });
        let signals: [CornerSignals; 4] = std::array::from_fn(|i| CornerSignals {
            time_secs: inputs.time_secs,
            raw_n: estimate.raw_n[i],
            fast_n: estimate.fast_n[i],
            slow_n: estimate.slow_n[i],
            fast_rate_n_per_s: estimate.fast_rate_n_per_s[i],
            stroke_m: inputs.stroke_m[i],
            lead_radps: Corner::ALL[i].lateral_sign() * inputs.steering_wheel_rate_radps,
            lead_angle_rad: Corner::ALL[i].lateral_sign() * inputs.steering_wheel_rad,
            others_capped: (0..4).any(|j| j != i && capped[j]),
        });
        let mut events: [Option<ValveEvent>; 4] = std::array::from_fn(|i| {
            let corner = &mut state.corners[i];
            match &self.kind {
                ControllerKind::PassiveSoft | ControllerKind::PassiveHard => None,
                ControllerKind::Basic(p) => basic::step(p, corner, &signals[i]),
                ControllerKind::Multichamber(p) => multichamber::step(p, corner, &signals[i]),
            }
        });
        if let ControllerKind::Multichamber(p) = &self.kind {
            multichamber::release_together(p, &mut state.corners, &signals, &mut events);
        }
        Ok(std::array::from_fn(|i| {
            let corner = &state.corners[i];
            CornerReport {
                load_transfer_fast_n: signals[i].fast_n,
                load_transfer_slow_n: signals[i].slow_n,
                load_transfer_rate_n_per_s: signals[i].fast_rate_n_per_s,
                state: corner.mode,
                valve_open: corner.valve_open(),
                closing_stroke_m: corner.closing.map(|k| k.stroke_m),
                last_switch_secs: corner.last_switch_secs,
                event: events[i],
            }
        }))
    }
}

/// The bundled strategies (`soft`, `hard`, `basic`, `paper`, `multichamber`) are this
/// controller with their policy.
impl crate::strategy::Strategy for ValveController {
    type State = ControllerState;

    fn initial_state(&self) -> ControllerState {
        ValveController::initial_state(self)
    }

    fn valve_open(&self, state: &ControllerState) -> [bool; 4] {
        state.valve_open()
    }

    fn check_step(&self, dt_secs: f64) -> Result<(), ControlError> {
        self.validate_for_dt(dt_secs)
    }

    fn decide(
        &self,
        state: &mut ControllerState,
        inputs: &EcuInputs,
        dt_secs: f64,
    ) -> Result<[CornerReport; 4], ControlError> {
        self.update(state, inputs, dt_secs)
    }
}
