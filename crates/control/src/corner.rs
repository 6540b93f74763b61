//! One corner's controller memory, its mode and the events a step can produce.

/// Slack on time comparisons \[s\]. Times are sums of steps in floating point, so "100 steps
/// of 1 ms after the switch" can come out as 0.099 999 999 999 999 87 s; a nanosecond of slack
/// makes the dwell and the backup timer fire at the step they are meant to.
pub(crate) const TIME_SLACK_SECS: f64 = 1e-9;

/// The state of one corner's valve logic.
///
/// [`CornerMode::code`] is a stable small integer for the CSV column `controller_state_c`;
/// [`CornerMode::name`] a stable lower-case name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CornerMode {
    /// Valve open: no significant load transfer (code 0).
    Soft,
    /// Valve closed: load transfer beyond T1, closed at (z_c, s_c) (code 1).
    Hard,
    /// Valve closed: the load transfer has fallen below T2, waiting for a kick-free stroke
    /// or the backup timer (code 2). Multichamber logic only.
    WaitOpen,
    /// Valve open because of a manoeuvre inversion; waits t_min, then re-closes if still
    /// loaded (code 3). Multichamber logic only.
    InvOpen,
}

impl CornerMode {
    /// Every mode, in code order.
    pub const ALL: [CornerMode; 4] = [
        CornerMode::Soft,
        CornerMode::Hard,
        CornerMode::WaitOpen,
        CornerMode::InvOpen,
    ];

    /// The stable code: Soft 0, Hard 1, WaitOpen 2, InvOpen 3.
    pub const fn code(self) -> u8 {
        match self {
            CornerMode::Soft => 0,
            CornerMode::Hard => 1,
            CornerMode::WaitOpen => 2,
            CornerMode::InvOpen => 3,
        }
    }

    /// The stable name: `soft`, `hard`, `wait_open`, `inv_open`.
    pub const fn name(self) -> &'static str {
        match self {
            CornerMode::Soft => "soft",
            CornerMode::Hard => "hard",
            CornerMode::WaitOpen => "wait_open",
            CornerMode::InvOpen => "inv_open",
        }
    }

    /// The valve command of the mode: true for open (soft).
    pub const fn valve_open(self) -> bool {
        matches!(self, CornerMode::Soft | CornerMode::InvOpen)
    }
}

/// Why a valve opened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OpenReason {
    /// |F_fast| < T2 with the dwell over (basic logic; multichamber with kick avoidance off).
    LoadBelowThreshold,
    /// WAIT_OPEN and the stroke is back at the closing stroke: s_c·(z − z_c) ≤ tol (#6).
    KickFree,
    /// WAIT_OPEN for T_backup without reaching a kick-free stroke (#6).
    BackupTimer,
    /// The paper's inversion test: sign(F_fast·F_slow) = −1 and |F_fast| > T3 (#2, #4).
    Inversion,
    /// The predicted zero crossing of F_fast (proposal; see `MultichamberParams`).
    EarlyInversion,
    /// The steering-wheel rate lead signal (proposal; see `MultichamberParams`).
    SteeringLead,
    /// Another corner opened by the backup timer and this one was waiting in WAIT_OPEN too
    /// (proposal; see `MultichamberParams::release_together`).
    ReleasedTogether,
    /// A strategy's own rule (strategies outside this crate; see [`CornerReport::commanded`]).
    Strategy,
}

impl OpenReason {
    /// A stable lower-case name.
    pub const fn name(self) -> &'static str {
        match self {
            OpenReason::LoadBelowThreshold => "load_below_threshold",
            OpenReason::KickFree => "kick_free",
            OpenReason::BackupTimer => "backup_timer",
            OpenReason::Inversion => "inversion",
            OpenReason::EarlyInversion => "early_inversion",
            OpenReason::SteeringLead => "steering_lead",
            OpenReason::ReleasedTogether => "released_together",
            OpenReason::Strategy => "strategy",
        }
    }
}

/// Why a valve closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CloseReason {
    /// SOFT and |F_fast| > T1 with the dwell over (#1, and the basic logic).
    LoadAboveThreshold,
    /// INV_OPEN re-closing on the new manoeuvre (#7, or its stroke-timed variant).
    InversionReclose,
    /// Rule #1 closing right after a stroke-timed INV_OPEN found the stroke had already
    /// crossed to the new side: the re-close came late.
    LateReclose,
    /// A strategy's own rule (strategies outside this crate; see [`CornerReport::commanded`]).
    Strategy,
}

impl CloseReason {
    /// A stable lower-case name.
    pub const fn name(self) -> &'static str {
        match self {
            CloseReason::LoadAboveThreshold => "load_above_threshold",
            CloseReason::InversionReclose => "inversion_reclose",
            CloseReason::LateReclose => "late_reclose",
            CloseReason::Strategy => "strategy",
        }
    }
}

/// A valve change in this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ValveEvent {
    /// The valve opened (soft).
    Opened(OpenReason),
    /// The valve closed (hard).
    Closed(CloseReason),
}

impl ValveEvent {
    /// A stable lower-case name: the reason's, with `open:` or `close:` before it.
    pub const fn name(self) -> &'static str {
        match self {
            ValveEvent::Opened(r) => match r {
                OpenReason::LoadBelowThreshold => "open:load_below_threshold",
                OpenReason::KickFree => "open:kick_free",
                OpenReason::BackupTimer => "open:backup_timer",
                OpenReason::Inversion => "open:inversion",
                OpenReason::EarlyInversion => "open:early_inversion",
                OpenReason::SteeringLead => "open:steering_lead",
                OpenReason::ReleasedTogether => "open:released_together",
                OpenReason::Strategy => "open:strategy",
            },
            ValveEvent::Closed(r) => match r {
                CloseReason::LoadAboveThreshold => "close:load_above_threshold",
                CloseReason::InversionReclose => "close:inversion_reclose",
                CloseReason::LateReclose => "close:late_reclose",
                CloseReason::Strategy => "close:strategy",
            },
        }
    }
}

/// Where the valve last closed: the stroke z_c and the side s_c of the load that closed it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closing {
    /// z_c, the stroke at the closing \[m\], positive in compression.
    pub stroke_m: f64,
    /// s_c = sign(F_fast) at the closing: +1 if the corner was being loaded, −1 unloaded.
    pub sign: f64,
}

impl Closing {
    /// The kick-free test `s_c·(z − z_c) ≤ tol`: the stroke has come back to the closing
    /// stroke, or gone past it, from the side the load pushed it to.
    ///
    /// With the valve closed at z_c, opening at z gives a force jump of about
    /// (k_soft − k_hard)(z − z_c) ≈ −45 N/mm·(z − z_c), zero only at z = z_c. The signed form
    /// is the paper's "|stroke| ≤ |stroke at closing| within a tolerance" on the closing side,
    /// and it does not accept the mirrored stroke −z_c after an inversion (a ~580 N kick).
    pub fn kick_free(&self, stroke_m: f64, tolerance_m: f64) -> bool {
        self.sign * (stroke_m - self.stroke_m) <= tolerance_m
    }
}

/// One corner's controller memory (`docs/model/controllers.md`, section "Memory per corner").
/// Copy; part of the simulation state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerState {
    pub(crate) mode: CornerMode,
    /// z_c and s_c of the last closing; kept after the valve reopens.
    pub(crate) closing: Option<Closing>,
    /// t_sw, the time of the last valve change; `None` before the first one.
    pub(crate) last_switch_secs: Option<f64>,
    /// t_w, the time WAIT_OPEN was entered.
    pub(crate) wait_since_secs: Option<f64>,
    /// The edge-trigger latch of the paper's inversion test.
    pub(crate) inversion_armed: bool,
    /// An inversion seen while the dwell was running (inv_pending), with its source.
    pub(crate) inversion_pending: Option<OpenReason>,
    /// When the pending inversion was first seen (its kick-capped wait expires).
    pub(crate) pending_since_secs: Option<f64>,
    /// Why the valve is open in INV_OPEN.
    pub(crate) inversion_reason: Option<OpenReason>,
    /// Time of a committed re-close whose new manoeuvre has not arrived yet (the load has not
    /// yet passed T1 on the side s_c predicts).
    pub(crate) committed_since_secs: Option<f64>,
    /// The edge-trigger latch of the steering lead.
    pub(crate) lead_armed: bool,
    /// Set by a stroke-timed INV_OPEN that found the stroke already on the new side;
    /// consumed at the next step.
    pub(crate) late_reclose: bool,
    /// Start of the current closed phase: the closing, or the last inversion let pass while
    /// closed (`inversion_min_phase_secs`).
    pub(crate) phase_start_secs: Option<f64>,
    /// Since when |F_fast| has been below T2 while HARD (`release_dwell_secs`).
    pub(crate) released_since_secs: Option<f64>,
    /// Whether the corner let an inversion pass as an alternation since it closed.
    pub(crate) alternating: bool,
    /// Since when a pending inversion opening has been within the kick cap while another
    /// corner's waits on it (`inversion_sync_secs`); cleared with the pending inversion.
    pub(crate) sync_since_secs: Option<f64>,
    /// Since when the steering wheel has been held while closed (`inversion_hold_secs`).
    pub(crate) held_since_secs: Option<f64>,
    /// Whether the wheel was held long enough in the current closed phase for its inversion
    /// to be re-referenced (`inversion_hold_secs`).
    pub(crate) phase_held: bool,
}

impl CornerState {
    pub(crate) const fn new(mode: CornerMode) -> Self {
        Self {
            mode,
            closing: None,
            last_switch_secs: None,
            wait_since_secs: None,
            inversion_armed: false,
            inversion_pending: None,
            pending_since_secs: None,
            inversion_reason: None,
            committed_since_secs: None,
            lead_armed: false,
            late_reclose: false,
            phase_start_secs: None,
            released_since_secs: None,
            alternating: false,
            sync_since_secs: None,
            held_since_secs: None,
            phase_held: false,
        }
    }

    /// The mode.
    pub fn mode(&self) -> CornerMode {
        self.mode
    }

    /// The valve command: true for open (soft).
    pub fn valve_open(&self) -> bool {
        self.mode.valve_open()
    }

    /// z_c and s_c of the last closing, if the valve ever closed under control.
    pub fn closing(&self) -> Option<Closing> {
        self.closing
    }

    /// t_sw, the time of the last valve change \[s\].
    pub fn last_switch_secs(&self) -> Option<f64> {
        self.last_switch_secs
    }

    /// t − t_sw ≥ t_min, true before the first change.
    pub(crate) fn dwell_ok(&self, time_secs: f64, min_interval_secs: f64) -> bool {
        match self.last_switch_secs {
            None => true,
            Some(t_sw) => time_secs - t_sw >= min_interval_secs - TIME_SLACK_SECS,
        }
    }

    /// Closes the valve: HARD, z_c = z, s_c = sign(F), t_sw = t.
    pub(crate) fn close(&mut self, time_secs: f64, stroke_m: f64, load_n: f64) -> Closing {
        let closing = Closing {
            stroke_m,
            sign: if load_n >= 0.0 { 1.0 } else { -1.0 },
        };
        self.mode = CornerMode::Hard;
        self.closing = Some(closing);
        self.last_switch_secs = Some(time_secs);
        self.committed_since_secs = None;
        self.phase_start_secs = Some(time_secs);
        self.released_since_secs = None;
        self.alternating = false;
        self.held_since_secs = None;
        self.phase_held = false;
        closing
    }

    /// Forgets a pending inversion opening: its source, when it was seen, and the inversion
    /// sync's wait.
    pub(crate) fn clear_pending(&mut self) {
        self.inversion_pending = None;
        self.pending_since_secs = None;
        self.sync_since_secs = None;
    }

    /// Lets a detected inversion pass without re-referencing it, the valve closed: forgets it,
    /// disarms the detectors, and starts the next closed phase at `time_secs`, which must be
    /// held for its own inversion to count (`inversion_hold_secs`).
    pub(crate) fn let_inversion_pass(&mut self, time_secs: f64) {
        self.phase_start_secs = Some(time_secs);
        self.clear_pending();
        self.inversion_armed = false;
        self.lead_armed = false;
        self.held_since_secs = None;
        self.phase_held = false;
    }

    /// Opens the valve into `mode` (SOFT or INV_OPEN): t_sw = t.
    pub(crate) fn open(&mut self, time_secs: f64, mode: CornerMode) {
        debug_assert!(mode.valve_open());
        self.mode = mode;
        self.last_switch_secs = Some(time_secs);
        self.committed_since_secs = None;
    }
}

/// What a corner's logic sees in one step, after the filters were updated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CornerSignals {
    pub time_secs: f64,
    /// Eq. 3 on the unfiltered accelerations \[N\].
    pub raw_n: f64,
    /// F_fast \[N\].
    pub fast_n: f64,
    /// F_slow \[N\].
    pub slow_n: f64,
    /// dF_fast/dt [N/s].
    pub fast_rate_n_per_s: f64,
    /// The corner's stroke z \[m\], positive in compression.
    pub stroke_m: f64,
    /// The steering-wheel rate mapped to this corner's load: lateral sign × rate [rad/s];
    /// > 0 predicts more load on this corner.
    pub lead_radps: f64,
    /// The steering-wheel angle mapped the same way \[rad\]: > 0 steers towards loading this
    /// corner.
    pub lead_angle_rad: f64,
    /// Another corner's inversion opening waits for its stroke to come within the kick cap:
    /// its pending inversion as the step starts, at this step's stroke (see
    /// `MultichamberParams::inversion_sync_secs`).
    pub others_capped: bool,
}

/// What one corner's controller did in a step, for logging and for tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerReport {
    /// F_fast after this step's update \[N\].
    pub load_transfer_fast_n: f64,
    /// F_slow after this step's update \[N\].
    pub load_transfer_slow_n: f64,
    /// dF_fast/dt over this step [N/s].
    pub load_transfer_rate_n_per_s: f64,
    /// The mode after this step.
    pub state: CornerMode,
    /// The valve command after this step: true for open (soft).
    pub valve_open: bool,
    /// z_c, the stroke at the last closing \[m\].
    pub closing_stroke_m: Option<f64>,
    /// t_sw, the time of the last valve change \[s\].
    pub last_switch_secs: Option<f64>,
    /// The valve change made in this step, if any.
    pub event: Option<ValveEvent>,
}

impl CornerReport {
    /// The report of a strategy that only commands the valve: `open` now, `was_open` before
    /// this step. The mode is SOFT or HARD, a change is reported with reason
    /// [`OpenReason::Strategy`] or [`CloseReason::Strategy`] (and `last_switch_secs` is `time_secs`
    /// then, else `None`), and the load-transfer fields are NaN (not estimated).
    pub fn commanded(open: bool, was_open: bool, time_secs: f64) -> Self {
        let event = match (was_open, open) {
            (false, true) => Some(ValveEvent::Opened(OpenReason::Strategy)),
            (true, false) => Some(ValveEvent::Closed(CloseReason::Strategy)),
            _ => None,
        };
        Self {
            load_transfer_fast_n: f64::NAN,
            load_transfer_slow_n: f64::NAN,
            load_transfer_rate_n_per_s: f64::NAN,
            state: if open {
                CornerMode::Soft
            } else {
                CornerMode::Hard
            },
            valve_open: open,
            closing_stroke_m: None,
            last_switch_secs: event.map(|_| time_secs),
            event,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_codes_and_names_are_stable() {
        let codes: Vec<_> = CornerMode::ALL.iter().map(|m| m.code()).collect();
        assert_eq!(codes, [0, 1, 2, 3]);
        let names: Vec<_> = CornerMode::ALL.iter().map(|m| m.name()).collect();
        assert_eq!(names, ["soft", "hard", "wait_open", "inv_open"]);
        let open: Vec<_> = CornerMode::ALL.iter().map(|m| m.valve_open()).collect();
        assert_eq!(open, [true, false, false, true]);
    }

    #[test]
    fn dwell_has_a_nanosecond_of_slack() {
        let mut c = CornerState::new(CornerMode::Soft);
        assert!(c.dwell_ok(0.0, 0.1));
        c.close(1.092, 0.0, 400.0);
        // 1.192 − 1.092 = 0.099 999 999 999 999 87 in floating point.
        assert!(c.dwell_ok(1192.0 * 1e-3, 0.1));
        assert!(!c.dwell_ok(1191.0 * 1e-3, 0.1));
    }

    #[test]
    fn event_names() {
        assert_eq!(
            ValveEvent::Opened(OpenReason::KickFree).name(),
            "open:kick_free"
        );
        assert_eq!(
            ValveEvent::Closed(CloseReason::LateReclose).name(),
            "close:late_reclose"
        );
    }
}
