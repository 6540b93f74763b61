//! Controller (b): the multichamber-oriented logic (paper §V-B; `docs/model/controllers.md`,
//! section "The paper's multichamber logic, as reconstructed"). Its transition table is in the
//! crate docs; the proposals are described on [`MultichamberParams`].

use crate::basic::check_thresholds;
use crate::corner::{
    CloseReason, Closing, CornerMode, CornerSignals, CornerState, OpenReason, TIME_SLACK_SECS,
    ValveEvent,
};
use crate::error::{ControlError, non_negative, positive};
use crate::estimate::{DEFAULT_FAST_CUTOFF_HZ, DEFAULT_SLOW_CUTOFF_HZ, check_cutoffs};

/// Parameters of the multichamber logic. Defaults ([`Self::paper`]) are the paper's values
/// where it gives them and airride's reconstruction otherwise (`docs/model/controllers.md`,
/// section "Switches and defaults"); the refinements are off.
///
/// # Proposals (off in [`Self::paper`])
///
/// **Early inversion detection** (`early_inversion`). In HARD or WAIT_OPEN with closing side
/// s_c, an inversion is also declared, as if inv_evt were true, when all of these hold:
///
/// ```text
/// −s_c·dF_fast/dt > inversion_min_rate_n_per_s           // heading to the other side, fast
/// s_c·F_fast < inversion_horizon_secs·(−s_c·dF_fast/dt)  // predicted zero crossing:
///                                                        // t_zc = −F/(dF/dt) < horizon
///                                                        // (or already crossed)
/// s_c·F_raw < −inversion_confirm_n                       // the unfiltered estimate is
///                                                        // already on the other side
/// ```
///
/// The first two are the predicted zero crossing of the fast estimate. They alone cannot tell
/// an inversion from a brisk turn exit: a 5 m/s² turn released in 0.5 s unloads at 3.7 kN/s
/// and reaches t_zc = 0.12 s at F_fast ≈ 440 N, exactly like a reversal, because the two share
/// their past until the load reaches zero. The third condition is the difference: after an
/// exit the unfiltered load stays at zero, in a reversal it goes through. F_raw leads F_fast by
/// the fast filter's ~40 ms, so on a 0.5 Hz, 5 m/s² slalom the event comes 27 ms after the
/// zero crossing of Ay instead of the paper test's 92 ms (tests/improvements.rs). F_raw is unfiltered: a noisy IMU
/// calls for a larger `inversion_confirm_n`.
///
/// **Steering lead** (`steering_lead`). The steering-wheel rate δ̇ [rad/s] (positive turning
/// left, ISO 8855) is mapped to each corner's lateral load sign: a left turn, δ̇ > 0, builds
/// Ay > 0 and loads the right corners, so the lead of a corner is `lateral_sign·δ̇` (+δ̇ for FR
/// and RR, −δ̇ for FL and RL). In HARD or WAIT_OPEN, `s_c·lead < −steering_lead_min_rate_radps`
/// (the driver is moving the wheel, fast, towards unloading the side that closed the valve)
/// declares an inversion. Edge-triggered: it fires once and re-arms when the condition is
/// false, and a closing made while it holds does not fire it. It cannot tell a quick
/// release of the wheel from a counter-steer, and it ignores longitudinal closings; it is a
/// hook for full-car tuning, not a tuned detector.
///
/// Every detector feeds the same #2/#4 path: open now if dwell_ok, otherwise inv_pending.
/// When several hold at once the reason reported is the paper's, then early, then lead.
///
/// **Stroke-timed re-close** (`stroke_timed_reclose`). Replaces #7 and #8. With s_c the side
/// that closed the valve before the inversion, "new side" meaning `sign F = −s_c && |F| > T1`,
/// at the first step with dwell_ok and every step after it:
///
/// | # | guard (with dwell_ok)                               | to       | action |
/// |---|-----------------------------------------------------|----------|--------|
/// | 7s | new side && s_c·z > 0 (stroke still on the old side) | HARD   | close; z_c = z; s_c = sign F |
/// | 8s | new side && s_c·z ≤ 0 (stroke already crossed)       | SOFT   | flag "late"; #1 closes at once, reported as [`CloseReason::LateReclose`] |
/// | 8w | not new side && s_c·z > 0 && s_c·F < 0               | INV_OPEN | wait, valve open |
/// | 8e | otherwise                                            | SOFT   | none (as #8) |
///
/// Closing while the stroke is still on the old side traps the air of that side, and the
/// shifted equilibrium (z_eq ≈ 0.55 z_c) then leans against the new manoeuvre. The closing
/// instants are those of #7/#1 (up to one step in case 8s); what changes is that the re-close
/// only follows a load on the new side and that late re-closes are visible in the events.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultichamberParams {
    /// T1, the closing threshold on |F_fast| \[N\]. Default 300 N (paper).
    pub t1_n: f64,
    /// T2, the threshold on |F_fast| below which the opening is prepared \[N\], < T1. Default
    /// 150 N (proposal; see [`crate::BasicParams::t2_n`]).
    pub t2_n: f64,
    /// T3, the minimum |F_fast| of an inversion \[N\]. Default 300 N (proposal, = T1: an
    /// inversion matters only if the new manoeuvre would itself ask for HARD). Raise to
    /// 400–500 N against false triggers on small oscillations.
    pub t3_n: f64,
    /// Cut-off of F_fast \[Hz\]. Default 4 Hz (proposal).
    pub fast_cutoff_hz: f64,
    /// Cut-off of F_slow \[Hz\], < the fast one. Default 0.4 Hz (proposal).
    pub slow_cutoff_hz: f64,
    /// t_min, the minimum time between two valve changes \[s\], both ways. Default 0.1 s
    /// (paper). It also sets how long INV_OPEN holds the valve open (the 8 mm valve
    /// equalises in ~28 ms).
    pub min_switch_interval_secs: f64,
    /// tol, the kick-free stroke tolerance \[m\], ≥ 0. Default 2 mm (proposal): residual kick
    /// ≤ ~90 N at the paper's spring (45 N/mm), about 4× a plausible stroke-sensor noise;
    /// `multichamber` uses 1.3 mm, the same kick at the sedan's 70 N/mm.
    pub kick_tolerance_m: f64,
    /// T_backup, the longest wait in WAIT_OPEN for a kick-free stroke \[s\]. Default 0.5 s
    /// (proposal: about one period of the ~2 Hz closed-valve corner mode). Range 0.3–1 s.
    pub backup_secs: f64,
    /// Kick-force avoidance (paper, cycle (i)). Default on.
    pub kick_avoidance: bool,
    /// Manoeuvre-inversion management (paper, cycle (ii)). Default on.
    pub inversion_management: bool,
    /// Early inversion detection by the predicted zero crossing of F_fast (proposal).
    /// Default off. Needs `inversion_management`.
    pub early_inversion: bool,
    /// Horizon of the predicted zero crossing \[s\]. Default 0.12 s.
    pub inversion_horizon_secs: f64,
    /// Minimum |dF_fast/dt| towards the other side [N/s]. Default 2000 N/s: a slow turn exit
    /// is not an inversion.
    pub inversion_min_rate_n_per_s: f64,
    /// How far the unfiltered estimate must already be on the other side \[N\], ≥ 0. Default
    /// 150 N (= T2).
    pub inversion_confirm_n: f64,
    /// Steering-wheel-rate lead signal (proposal). Default off. Needs `inversion_management`.
    pub steering_lead: bool,
    /// Minimum steering-wheel rate of the lead [rad/s]. Default 4 rad/s (≈ 230°/s, a brisk
    /// lane change; ordinary driving stays below ~2 rad/s); `multichamber` uses 1.2 rad/s.
    pub steering_lead_min_rate_radps: f64,
    /// The steering lead also needs the wheel already turned past the centre towards the new
    /// side by this angle \[rad\], ≥ 0 (0: the rate alone). Default 0 (the rate alone). With a
    /// positive angle, a turn exit (the wheel returning to centre) is not taken for an
    /// inversion.
    pub steering_lead_min_angle_rad: f64,
    /// Committed re-close (proposal): an inversion opened by the steering lead re-closes at the
    /// first step with dwell_ok, on the stroke it then has, with s_c set to the side the lead
    /// predicts (−s_c). The stroke is still on the side being left, so the trapped air shifts
    /// the equilibrium against the new manoeuvre. Default off.
    pub lead_reclose: bool,
    /// Stroke-timed re-close after an inversion opening (proposal) instead of #7/#8.
    /// Default off.
    pub stroke_timed_reclose: bool,
    /// Two-sided kick-free test (proposal): WAIT_OPEN opens only at `|z − z_c| ≤ tol`, not at
    /// any stroke past z_c (`s_c·(z − z_c) ≤ tol`), which accepts an overshoot of any size and
    /// its kick. Default off.
    pub kick_free_two_sided: bool,
    /// The ECU's calibration of the kick: the spring-force jump per metre between the stroke
    /// and z_c at an opening, ≈ k_hard − k_soft [N/m]. Default 45 000 N/m (the bundled
    /// spring). Read only with a finite `kick_cap_n`.
    pub kick_rate_n_per_m: f64,
    /// Largest predicted kick `kick_rate·|z − z_c|` of an inversion opening or of a backup
    /// opening \[N\] (proposal): a detected inversion waits (pending) until the stroke makes it
    /// so small, for at most `backup_secs`, else the corner stays closed; the backup timer
    /// opens only under it. Default ∞ (no cap).
    pub kick_cap_n: f64,
    /// After an inversion re-close, the steering lead is deaf this long \[s\] (proposal): a
    /// slalom faster than the car's response does not switch at every reversal. Default 0.
    pub lead_refractory_secs: f64,
    /// Shortest closed phase an inversion ends \[s\] (proposal): an inversion seen sooner than
    /// this after the closing, or after the previous inversion let pass, is a fast alternation
    /// (a 2 Hz slalom), not the start of a new manoeuvre; the corner stays closed through it
    /// and does not re-reference. Default 0 (every inversion counts).
    pub inversion_min_phase_secs: f64,
    /// In an alternation (an inversion let pass by `inversion_min_phase_secs`), how long
    /// |F_fast| must stay below T2 before HARD gives way to WAIT_OPEN \[s\] (proposal): a load
    /// that only crosses zero between two phases does not end the manoeuvre. Default 0 (the
    /// paper's #3).
    pub release_dwell_secs: f64,
    /// How long INV_OPEN holds the valve open before an inversion re-close \[s\] (proposal);
    /// 0: t_min, as in the paper. The 8 mm valve equalises the chambers in ~28 ms, so 40 ms
    /// re-closes while the stroke is still on the side being left, 60 ms sooner than t_min
    /// would. Every other valve change keeps t_min. Default 0.
    pub inversion_open_secs: f64,
    /// The steering lead also needs the car's answer (proposal): the fast load estimate
    /// already moving towards the new side faster than `inversion_min_rate_n_per_s`, so that a
    /// wheel turned without the car following (a kick-back, a wheel let go on a low-grip road)
    /// opens nothing; and the unfiltered estimate still beyond T2 on the side being left: once
    /// the car's load has fallen below T2 (a reversal slow against the car's response) the
    /// stroke is back near its closing stroke, closing again there re-references nothing, and
    /// the corner opens kick-free as the basic logic would. Default off.
    pub lead_confirm: bool,
    /// Released together (proposal): when a corner opens by the backup timer (it waited
    /// `backup_secs` in WAIT_OPEN without finding its kick-free stroke), every other corner
    /// waiting in WAIT_OPEN opens at the same step, where its dwell is over and its predicted
    /// kick is within `kick_cap_n` ([`OpenReason::ReleasedTogether`]). After a re-referenced
    /// reversal no corner's stroke comes back to its closing stroke, each opens with a kick,
    /// and the kicks of corners held on opposite sides have opposite signs: opened together
    /// they cancel in heave and largely in pitch, and are left as a roll moment on a body that
    /// is levelling anyway; opened a tenth of a second apart, each moves the body up or down on
    /// its own. A kick-free opening releases nothing: the corners still waiting may find their
    /// own kick-free stroke. Default off.
    pub release_together: bool,
    /// Inversion openings together (proposal): an inversion opening within the kick cap waits,
    /// for at most this long after its own detection \[s\], while another corner's inversion
    /// opening waits for its stroke to come within the cap. The four corners of a reversal then
    /// open within a step of each other, and their kicks (of opposite signs left and right)
    /// cancel in heave and pitch instead of following each other over tens of milliseconds.
    /// Default 0 (each corner opens as soon as its own cap allows).
    pub inversion_sync_secs: f64,
    /// Re-reference only after a held phase (proposal): an inversion is re-referenced only if,
    /// since the corner closed (or since the last inversion it let pass), the steering wheel
    /// was held, turning slower than `inversion_hold_rate_radps`, for at least this long \[s\].
    /// Otherwise the inversion is let pass: the corner stays closed and opens, as the basic
    /// logic does, when the load falls below T2, at its kick-free stroke. The trapped air pays
    /// off where the new side's load is then held too (a chicane, a turn taken and left);
    /// through a transient where the wheel never rests (a lane change, a slalom, the first
    /// lobe of a sine with dwell) re-referencing only adds openings and kicks in the middle of
    /// the manoeuvre's own heave. Braking with the wheel held is a held phase. Default 0 (every
    /// inversion is re-referenced, as in the paper).
    pub inversion_hold_secs: f64,
    /// The steering-wheel rate below which the wheel counts as held for
    /// `inversion_hold_secs` \[rad/s\]. Default 0.1 rad/s (≈ 6°/s).
    pub inversion_hold_rate_radps: f64,
}

impl Default for MultichamberParams {
    /// Today the same as [`Self::paper`]. The default may later become a set tuned on the
    /// full car; use `paper()` when the paper's logic is meant.
    fn default() -> Self {
        Self::paper()
    }
}

impl MultichamberParams {
    /// The paper's logic as reconstructed in `docs/model/controllers.md`, with its defaults:
    /// T1 300 N, T2 150 N, T3 300 N, 4 Hz / 0.4 Hz, t_min 100 ms, tol 2 mm, T_backup 0.5 s,
    /// both features on, every refinement off.
    pub const fn paper() -> Self {
        Self {
            t1_n: 300.0,
            t2_n: 150.0,
            t3_n: 300.0,
            fast_cutoff_hz: DEFAULT_FAST_CUTOFF_HZ,
            slow_cutoff_hz: DEFAULT_SLOW_CUTOFF_HZ,
            min_switch_interval_secs: 0.1,
            kick_tolerance_m: 0.002,
            backup_secs: 0.5,
            kick_avoidance: true,
            inversion_management: true,
            early_inversion: false,
            inversion_horizon_secs: 0.12,
            inversion_min_rate_n_per_s: 2000.0,
            inversion_confirm_n: 150.0,
            steering_lead: false,
            steering_lead_min_rate_radps: 4.0,
            steering_lead_min_angle_rad: 0.0,
            lead_reclose: false,
            stroke_timed_reclose: false,
            kick_free_two_sided: false,
            kick_rate_n_per_m: 45_000.0,
            kick_cap_n: f64::INFINITY,
            lead_refractory_secs: 0.0,
            inversion_min_phase_secs: 0.0,
            release_dwell_secs: 0.0,
            inversion_open_secs: 0.0,
            lead_confirm: false,
            release_together: false,
            inversion_sync_secs: 0.0,
            inversion_hold_secs: 0.0,
            inversion_hold_rate_radps: 0.1,
        }
    }

    /// `paper()` with early inversion detection and the stroke-timed re-close on (the
    /// steering lead stays off: it needs tuning on the full car). A proposal, not yet
    /// assessed on the full car.
    pub const fn improved() -> Self {
        let mut p = Self::paper();
        p.early_inversion = true;
        p.stroke_timed_reclose = true;
        p
    }

    /// airride's multichamber logic, the `multichamber` strategy: [`Self::improved`] plus the
    /// steering lead with the car's confirmation and the committed re-close. On the car the
    /// load estimate lags the steering by ~0.3 s and the stroke crosses zero with the lateral
    /// acceleration, so an inversion detected from the load comes when the stroke has already
    /// crossed: re-closing there traps the wrong air (worse than hard). The lead opens while
    /// the stroke is still on the side being left, and the committed re-close closes there,
    /// 40 ms later, referenced to the new side.
    ///
    /// The lead needs the wheel 10.5° past the centre, so a turn exit that overshoots by up to
    /// 10° is never taken for a reversal, at 1.2 rad/s or faster (a chicane reversal at
    /// 1.5–2 rad/s qualifies), with the car's load already moving to the new side and still
    /// beyond T2 on the old one (`lead_confirm`). An opening whose predicted kick exceeds
    /// 650 N (at the sedan's 70 N/mm) waits for the stroke, or lets the inversion pass.
    ///
    /// The kick-free tolerance is the paper's residual kick (~90 N) at the sedan's 70 N/mm:
    /// 1.3 mm. When a backup opening ends a re-referenced manoeuvre, every corner still waiting
    /// opens with it (`release_together`); at a reversal, a corner ready to open waits up to
    /// 30 ms for the corners the kick cap holds back (`inversion_sync_secs`).
    ///
    /// An alternation faster than the car's response (inversions less than 0.45 s apart, a
    /// slalom above ~1.1 Hz) is held closed: re-referencing at every reversal would switch and
    /// kick at every reversal for a car that never reaches either side's steady state, and the
    /// hard car does better there.
    ///
    /// Only a phase in which the wheel was held for 0.3 s (turning slower than 0.1 rad/s) is
    /// re-referenced at its inversion (`inversion_hold_secs`): a lane change, a slalom or a
    /// sine with dwell's first lobe lets its reversals pass, closed, and opens as the basic
    /// logic does when the load falls below T2.
    pub fn airride() -> Self {
        Self {
            steering_lead: true,
            steering_lead_min_rate_radps: 1.2,
            steering_lead_min_angle_rad: 10.5f64.to_radians(),
            lead_reclose: true,
            lead_confirm: true,
            inversion_open_secs: 0.04,
            kick_rate_n_per_m: 70_000.0,
            kick_cap_n: 650.0,
            inversion_min_phase_secs: 0.45,
            release_dwell_secs: 0.05,
            release_together: true,
            inversion_sync_secs: 0.03,
            inversion_hold_secs: 0.3,
            kick_tolerance_m: 0.0013,
            ..Self::improved()
        }
    }

    /// Checks every field, switched on or not; the error names the first that breaks its
    /// rule. The Nyquist rule on the cut-offs needs the step and is checked by the controller.
    pub fn validate(&self) -> Result<(), ControlError> {
        check_thresholds(self.t1_n, self.t2_n)?;
        positive("t3_n", self.t3_n)?;
        check_cutoffs(self.fast_cutoff_hz, self.slow_cutoff_hz)?;
        positive("min_switch_interval_secs", self.min_switch_interval_secs)?;
        non_negative("kick_tolerance_m", self.kick_tolerance_m)?;
        positive("backup_secs", self.backup_secs)?;
        positive("inversion_horizon_secs", self.inversion_horizon_secs)?;
        positive(
            "inversion_min_rate_n_per_s",
            self.inversion_min_rate_n_per_s,
        )?;
        non_negative("inversion_confirm_n", self.inversion_confirm_n)?;
        positive(
            "steering_lead_min_rate_radps",
            self.steering_lead_min_rate_radps,
        )?;
        positive("kick_rate_n_per_m", self.kick_rate_n_per_m)?;
        if !(self.kick_cap_n > 0.0) {
            return Err(ControlError::parameter(
                "kick_cap_n",
                self.kick_cap_n,
                "> 0 (inf: no cap)",
            ));
        }
        non_negative("lead_refractory_secs", self.lead_refractory_secs)?;
        non_negative("inversion_min_phase_secs", self.inversion_min_phase_secs)?;
        non_negative("release_dwell_secs", self.release_dwell_secs)?;
        non_negative("inversion_open_secs", self.inversion_open_secs)?;
        non_negative("inversion_sync_secs", self.inversion_sync_secs)?;
        non_negative("inversion_hold_secs", self.inversion_hold_secs)?;
        positive("inversion_hold_rate_radps", self.inversion_hold_rate_radps)?;
        // Named and valued as in `[controller]`, in degrees.
        non_negative(
            "steering_lead_min_angle_deg",
            self.steering_lead_min_angle_rad.to_degrees(),
        )?;
        Ok(())
    }

    /// The early-inversion condition for a corner closed on side `sign` (see module docs).
    fn early_inversion_seen(&self, sign: f64, s: &CornerSignals) -> bool {
        let towards = -sign * s.fast_rate_n_per_s;
        self.early_inversion
            && towards > self.inversion_min_rate_n_per_s
            && sign * s.fast_n < self.inversion_horizon_secs * towards
            && sign * s.raw_n < -self.inversion_confirm_n
    }

    /// The steering lead condition for a corner closed on side `sign`, latch not applied.
    fn lead_seen(&self, sign: Option<f64>, s: &CornerSignals) -> bool {
        self.steering_lead
            && sign.is_some_and(|sc| {
                sc * s.lead_radps < -self.steering_lead_min_rate_radps
                    && (!self.lead_confirm
                        || (-sc * s.fast_rate_n_per_s > self.inversion_min_rate_n_per_s
                            && sc * s.raw_n > self.t2_n))
                    && (self.steering_lead_min_angle_rad == 0.0
                        || sc * s.lead_angle_rad < -self.steering_lead_min_angle_rad)
            })
    }
}

impl MultichamberParams {
    /// Whether opening at `stroke_m` after closing at `k` keeps the predicted kick under the cap.
    fn kick_within_cap(&self, k: &Closing, stroke_m: f64) -> bool {
        self.kick_cap_n.is_infinite()
            || self.kick_rate_n_per_m * (stroke_m - k.stroke_m).abs() <= self.kick_cap_n
    }
}

fn sign_of(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// One step of one corner.
pub(crate) fn step(
    p: &MultichamberParams,
    c: &mut CornerState,
    s: &CornerSignals,
) -> Option<ValveEvent> {
    let t = s.time_secs;
    let f = s.fast_n;
    let load = f.abs();
    let agreement = f * s.slow_n;
    let closing_sign = c.closing.map(|k| k.sign);

    // Signals (`docs/model/controllers.md`, section "Signals, each step after the filters").
    let inv_raw = agreement < 0.0 && load > p.t3_n;
    let inv_evt = inv_raw && c.inversion_armed && closing_sign.is_some_and(|sc| sign_of(f) != sc);
    if agreement > 0.0 {
        c.inversion_armed = true;
    }
    let refractory = p.lead_refractory_secs > 0.0
        && c.mode == CornerMode::Hard
        && c.last_switch_secs
            .is_some_and(|ts| t - ts < p.lead_refractory_secs - TIME_SLACK_SECS);
    let lead = p.lead_seen(closing_sign, s) && !refractory;
    if !lead {
        c.lead_armed = true;
    }
    let dwell_ok = c.dwell_ok(t, p.min_switch_interval_secs);
    let late = std::mem::take(&mut c.late_reclose);
    if p.inversion_hold_secs > 0.0 && !c.mode.valve_open() {
        if s.lead_radps.abs() < p.inversion_hold_rate_radps {
            let since = *c.held_since_secs.get_or_insert(t);
            c.phase_held |= t - since >= p.inversion_hold_secs - TIME_SLACK_SECS;
        } else {
            c.held_since_secs = None;
        }
    }

    match c.mode {
        CornerMode::Soft => {
            // #1
            if load > p.t1_n && dwell_ok {
                close(p, c, s, agreement < 0.0);
                let reason = if late {
                    CloseReason::LateReclose
                } else {
                    CloseReason::LoadAboveThreshold
                };
                return Some(ValveEvent::Closed(reason));
            }
            None
        }
        CornerMode::Hard | CornerMode::WaitOpen => {
            let Some(k) = c.closing else {
                // Closed modes are entered only by a closing, which records z_c and s_c.
                return None;
            };
            // #2, #4
            if p.inversion_management {
                let detected = c.inversion_pending.or_else(|| {
                    if inv_evt {
                        Some(OpenReason::Inversion)
                    } else if p.early_inversion_seen(k.sign, s) {
                        Some(OpenReason::EarlyInversion)
                    } else if lead && c.lead_armed {
                        Some(OpenReason::SteeringLead)
                    } else {
                        None
                    }
                });
                let alternation = p.inversion_min_phase_secs > 0.0
                    && c.mode == CornerMode::Hard
                    && c.phase_start_secs
                        .is_some_and(|t0| t - t0 < p.inversion_min_phase_secs - TIME_SLACK_SECS);
                if detected.is_some() && alternation {
                    // A fast alternation: stay closed through it, as a hard corner; the next
                    // phase starts now.
                    c.let_inversion_pass(t);
                    c.released_since_secs = None;
                    c.alternating = true;
                    return None;
                }
                let unheld = p.inversion_hold_secs > 0.0 && !c.phase_held;
                if detected.is_some() && unheld {
                    // No held phase to re-reference: let the inversion pass, closed; the next
                    // phase starts now and must be held for its own inversion to count.
                    c.let_inversion_pass(t);
                } else if let Some(reason) = detected {
                    let since = *c.pending_since_secs.get_or_insert(t);
                    let ready = dwell_ok && p.kick_within_cap(&k, s.stroke_m);
                    // Ready, but another corner of the reversal still waits on the cap: wait
                    // for it, at most inversion_sync_secs from now.
                    let sync = ready
                        && s.others_capped
                        && p.inversion_sync_secs > 0.0
                        && t - *c.sync_since_secs.get_or_insert(t)
                            < p.inversion_sync_secs - TIME_SLACK_SECS;
                    if !ready || sync {
                        if t - since >= p.backup_secs - TIME_SLACK_SECS && dwell_ok {
                            // The stroke never came within the kick cap: no re-referencing
                            // for this inversion; the corner stays closed, as a hard one.
                            c.clear_pending();
                            c.inversion_armed = false;
                            c.lead_armed = false;
                            return None;
                        }
                        c.inversion_pending = Some(reason);
                        return None;
                    }
                    c.clear_pending();
                    c.open(t, CornerMode::InvOpen);
                    c.inversion_reason = Some(reason);
                    c.inversion_armed = false;
                    if reason == OpenReason::SteeringLead {
                        c.lead_armed = false;
                    }
                    return Some(ValveEvent::Opened(reason));
                }
            }
            // A committed re-close waits for its new manoeuvre: while the load crosses zero on
            // its way to the predicted side, |F| < T2 is not the end of a manoeuvre (#3 waits),
            // until the load passes T1 on that side or the backup time passes without it.
            if let Some(since) = c.committed_since_secs {
                let arrived = k.sign * f > p.t1_n;
                let expired = t - since >= p.backup_secs - TIME_SLACK_SECS;
                if arrived || expired {
                    c.committed_since_secs = None;
                } else if c.mode == CornerMode::Hard {
                    return None;
                }
            }
            if c.mode == CornerMode::Hard {
                if !p.kick_avoidance {
                    // #3 + #6 without the wait: the basic opening.
                    if load < p.t2_n && dwell_ok {
                        c.open(t, CornerMode::Soft);
                        return Some(ValveEvent::Opened(OpenReason::LoadBelowThreshold));
                    }
                } else if load < p.t2_n {
                    // #3; in an alternation, once the load has stayed below T2 for the
                    // release dwell.
                    let since = *c.released_since_secs.get_or_insert(t);
                    let dwell = if c.alternating {
                        p.release_dwell_secs
                    } else {
                        0.0
                    };
                    if t - since >= dwell - TIME_SLACK_SECS {
                        c.mode = CornerMode::WaitOpen;
                        c.wait_since_secs = Some(t);
                        c.released_since_secs = None;
                    }
                } else {
                    c.released_since_secs = None;
                }
                return None;
            }
            // #5
            if load > p.t1_n && sign_of(f) == k.sign {
                c.mode = CornerMode::Hard;
                return None;
            }
            // #6
            let kick_ok = !p.kick_avoidance
                || if p.kick_free_two_sided {
                    (s.stroke_m - k.stroke_m).abs() <= p.kick_tolerance_m
                } else {
                    k.kick_free(s.stroke_m, p.kick_tolerance_m)
                };
            let backup = c
                .wait_since_secs
                .is_none_or(|t_w| t - t_w >= p.backup_secs - TIME_SLACK_SECS)
                && p.kick_within_cap(&k, s.stroke_m);
            if dwell_ok && (kick_ok || backup) {
                c.open(t, CornerMode::Soft);
                let reason = if kick_ok {
                    OpenReason::KickFree
                } else {
                    OpenReason::BackupTimer
                };
                return Some(ValveEvent::Opened(reason));
            }
            None
        }
        CornerMode::InvOpen => {
            let open_secs = if p.inversion_open_secs > 0.0 {
                p.inversion_open_secs
            } else {
                p.min_switch_interval_secs
            };
            if !c.dwell_ok(t, open_secs) {
                return None;
            }
            let old_sign = c.closing.map_or(sign_of(f), |k| k.sign);
            if p.lead_reclose && c.inversion_reason == Some(OpenReason::SteeringLead) {
                // Committed re-close: the lead predicted the new side; close on the stroke of
                // the side being left, referenced to the new manoeuvre.
                c.close(t, s.stroke_m, -old_sign);
                c.inversion_armed = false;
                c.clear_pending();
                c.inversion_reason = None;
                c.lead_armed = false;
                c.committed_since_secs = Some(t);
                return Some(ValveEvent::Closed(CloseReason::InversionReclose));
            }
            if !p.stroke_timed_reclose {
                // #7, #8
                if load > p.t1_n {
                    close(p, c, s, agreement < 0.0);
                    return Some(ValveEvent::Closed(CloseReason::InversionReclose));
                }
                c.mode = CornerMode::Soft;
                return None;
            }
            let new_side = load > p.t1_n && sign_of(f) == -old_sign;
            let stroke_on_old_side = old_sign * s.stroke_m > 0.0;
            match (new_side, stroke_on_old_side) {
                // 7s
                (true, true) => {
                    close(p, c, s, agreement < 0.0);
                    Some(ValveEvent::Closed(CloseReason::InversionReclose))
                }
                // 8s
                (true, false) => {
                    c.mode = CornerMode::Soft;
                    c.late_reclose = true;
                    None
                }
                // 8w: the new load is building while the stroke is still on the old side.
                (false, true) if old_sign * f < 0.0 => None,
                // 8e
                _ => {
                    c.mode = CornerMode::Soft;
                    None
                }
            }
        }
    }
}

/// Whether `c`'s inversion opening waits for its stroke to come within the kick cap (at
/// `stroke_m`): the input of the other corners' [`CornerSignals::others_capped`].
pub(crate) fn waits_on_cap(p: &MultichamberParams, c: &CornerState, stroke_m: f64) -> bool {
    c.inversion_pending.is_some() && c.closing.is_some_and(|k| !p.kick_within_cap(&k, stroke_m))
}

/// The release together ([`MultichamberParams::release_together`]), after every corner's
/// step: when a corner opened by the backup timer this step, every corner still waiting in
/// WAIT_OPEN opens with it. Corners FL, FR, RL, RR.
pub(crate) fn release_together(
    p: &MultichamberParams,
    corners: &mut [CornerState; 4],
    signals: &[CornerSignals; 4],
    events: &mut [Option<ValveEvent>; 4],
) {
    let released =
        |e: &Option<ValveEvent>| matches!(e, Some(ValveEvent::Opened(OpenReason::BackupTimer)));
    if !p.release_together || !events.iter().any(released) {
        return;
    }
    for ((c, s), event) in corners.iter_mut().zip(signals).zip(events.iter_mut()) {
        let ready = event.is_none()
            && c.mode == CornerMode::WaitOpen
            && c.dwell_ok(s.time_secs, p.min_switch_interval_secs)
            && c.closing.is_some_and(|k| p.kick_within_cap(&k, s.stroke_m));
        if ready {
            c.open(s.time_secs, CornerMode::Soft);
            *event = Some(ValveEvent::Opened(OpenReason::ReleasedTogether));
        }
    }
}

/// Closes the valve on this step's stroke and load and sets the latches for the new side:
/// inv_armed false if the filters disagree (a closing during an inversion must not trigger
/// #2 at once), the lead disarmed if it already holds for the new side.
fn close(p: &MultichamberParams, c: &mut CornerState, s: &CornerSignals, disagree: bool) {
    let k: Closing = c.close(s.time_secs, s.stroke_m, s.fast_n);
    c.inversion_armed = !disagree;
    c.clear_pending();
    c.lead_armed = !p.lead_seen(Some(k.sign), s);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signals(time_secs: f64, fast_n: f64, slow_n: f64, stroke_m: f64) -> CornerSignals {
        CornerSignals {
            time_secs,
            raw_n: fast_n,
            fast_n,
            slow_n,
            fast_rate_n_per_s: 0.0,
            stroke_m,
            lead_radps: 0.0,
            lead_angle_rad: 0.0,
            others_capped: false,
        }
    }

    fn closed_at(stroke_m: f64, load_n: f64) -> CornerState {
        let mut c = CornerState::new(CornerMode::Soft);
        let p = MultichamberParams::paper();
        let ev = step(&p, &mut c, &signals(0.0, load_n, load_n, stroke_m));
        assert_eq!(
            ev,
            Some(ValveEvent::Closed(CloseReason::LoadAboveThreshold))
        );
        c
    }

    #[test]
    fn the_two_sided_kick_free_test_refuses_an_overshoot() {
        // Closed at +7 mm by a compressing load; the release overshoots to −10 mm: 17 mm from
        // z_c, a ~770 N kick. The one-sided test opens there, the two-sided one waits.
        for (two_sided, expected) in [(false, Some(OpenReason::KickFree)), (true, None)] {
            let p = MultichamberParams {
                kick_free_two_sided: two_sided,
                ..MultichamberParams::paper()
            };
            let mut c = closed_at(0.007, 400.0);
            assert_eq!(step(&p, &mut c, &signals(1.0, 100.0, 300.0, 0.012)), None);
            let ev = step(&p, &mut c, &signals(1.001, 100.0, 300.0, -0.010));
            assert_eq!(
                ev,
                expected.map(ValveEvent::Opened),
                "two-sided {two_sided}"
            );
            if two_sided {
                // Back within tol = 2 mm of z_c: kick-free.
                let ev = step(&p, &mut c, &signals(1.002, 100.0, 300.0, 0.0085));
                assert_eq!(ev, Some(ValveEvent::Opened(OpenReason::KickFree)));
            }
        }
    }

    #[test]
    fn the_kick_cap_postpones_an_inversion_opening_until_the_stroke_allows_it() {
        // Cap 450 N at 45 N/mm: |z − z_c| ≤ 10 mm.
        let p = MultichamberParams {
            kick_cap_n: 450.0,
            ..MultichamberParams::paper()
        };
        let mut c = closed_at(0.0, 400.0);
        // The paper's inversion (F_fast −400 N against F_slow +300 N) at 20 mm: 900 N, waits.
        assert_eq!(step(&p, &mut c, &signals(1.0, -400.0, 300.0, 0.020)), None);
        assert_eq!(c.mode(), CornerMode::Hard);
        assert_eq!(step(&p, &mut c, &signals(1.1, -400.0, 300.0, 0.011)), None);
        // 8 mm: 360 N, opens, still as the inversion.
        assert_eq!(
            step(&p, &mut c, &signals(1.2, -400.0, 300.0, 0.008)),
            Some(ValveEvent::Opened(OpenReason::Inversion))
        );
        // Without coming within the cap for backup_secs (0.5 s), the corner stays closed.
        let mut c = closed_at(0.0, 400.0);
        for i in 0..=6 {
            let t = 1.0 + 0.1 * f64::from(i);
            assert_eq!(step(&p, &mut c, &signals(t, -400.0, 300.0, 0.020)), None);
        }
        assert_eq!(step(&p, &mut c, &signals(1.7, -400.0, 300.0, 0.005)), None);
        assert_eq!(c.mode(), CornerMode::Hard);
    }

    #[test]
    fn a_fast_alternation_is_held_closed_and_a_slow_one_re_referenced() {
        let p = MultichamberParams {
            inversion_min_phase_secs: 0.45,
            release_dwell_secs: 0.05,
            ..MultichamberParams::paper()
        };
        let mut c = closed_at(0.0, 400.0);
        let inversion = |t: f64| signals(t, -400.0, 300.0, 0.0);
        let back = |t: f64| signals(t, 400.0, 300.0, 0.0);
        // 0.25 s after the closing: a 2 Hz alternation; the corner stays closed.
        assert_eq!(step(&p, &mut c, &inversion(0.25)), None);
        assert_eq!(c.mode(), CornerMode::Hard);
        assert_eq!(step(&p, &mut c, &back(0.35)), None);
        // The load crosses zero for 20 ms, shorter than the release dwell: still closed.
        for t in [0.40, 0.41, 0.42] {
            assert_eq!(step(&p, &mut c, &signals(t, 50.0, 300.0, 0.0)), None);
            assert_eq!(c.mode(), CornerMode::Hard);
        }
        assert_eq!(step(&p, &mut c, &back(0.45)), None);
        // 0.25 s after the last inversion let pass: again an alternation.
        assert_eq!(step(&p, &mut c, &inversion(0.50)), None);
        assert_eq!(c.mode(), CornerMode::Hard);
        assert_eq!(step(&p, &mut c, &back(0.60)), None);
        // 0.7 s after it: a new manoeuvre, re-referenced as the paper's logic does.
        assert_eq!(
            step(&p, &mut c, &inversion(1.20)),
            Some(ValveEvent::Opened(OpenReason::Inversion))
        );
        // After an alternation a load that stays below T2 past the dwell ends the manoeuvre.
        let mut c = closed_at(0.0, 400.0);
        assert_eq!(step(&p, &mut c, &inversion(0.25)), None);
        for (t, mode) in [
            (0.30, CornerMode::Hard),
            (0.34, CornerMode::Hard),
            (0.36, CornerMode::WaitOpen),
        ] {
            step(&p, &mut c, &signals(t, 50.0, 300.0, 0.01));
            assert_eq!(c.mode(), mode, "at {t} s");
        }
    }

    #[test]
    fn a_confirmed_lead_needs_the_load_moving_and_the_old_side_still_loaded() {
        // Closed at 0 mm by a +400 N load; the wheel counter-steers at 5 rad/s, 12° past the
        // centre, at 0.5 s.
        let p = MultichamberParams {
            steering_lead: true,
            steering_lead_min_angle_rad: 10.5f64.to_radians(),
            lead_confirm: true,
            ..MultichamberParams::paper()
        };
        let counter = |t: f64, raw_n: f64, rate_n_per_s: f64| CornerSignals {
            raw_n,
            fast_rate_n_per_s: rate_n_per_s,
            lead_radps: -5.0,
            lead_angle_rad: -12f64.to_radians(),
            others_capped: false,
            ..signals(t, 400.0, 400.0, 0.005)
        };
        // The car does not follow (the load steady): nothing.
        let mut c = closed_at(0.0, 400.0);
        assert_eq!(step(&p, &mut c, &counter(0.5, 400.0, 0.0)), None);
        // The load falls at 3 kN/s but has already dropped below T2: left to the kick-free path.
        let mut c = closed_at(0.0, 400.0);
        assert_eq!(step(&p, &mut c, &counter(0.5, 100.0, -3000.0)), None);
        // Falling at 3 kN/s with 250 N still on the old side: an inversion.
        let mut c = closed_at(0.0, 400.0);
        assert_eq!(
            step(&p, &mut c, &counter(0.5, 250.0, -3000.0)),
            Some(ValveEvent::Opened(OpenReason::SteeringLead))
        );
        // Not under 10.5° past the centre, however fast the load falls.
        let mut c = closed_at(0.0, 400.0);
        let early = CornerSignals {
            lead_angle_rad: -10f64.to_radians(),
            others_capped: false,
            ..counter(0.5, 250.0, -3000.0)
        };
        assert_eq!(step(&p, &mut c, &early), None);
    }

    #[test]
    fn only_an_inversion_after_a_held_phase_is_re_referenced() {
        // Closed at 0 s by a +400 N load; the paper's inversion (F_fast −400 N against F_slow
        // +300 N) at 1 s. The wheel turns at 0.5 rad/s until `held_from`, then rests.
        let p = MultichamberParams {
            inversion_hold_secs: 0.3,
            ..MultichamberParams::paper()
        };
        let wheel = |t: f64, held_from: f64, fast_n: f64| CornerSignals {
            lead_radps: if t < held_from { 0.5 } else { 0.02 },
            ..signals(t, fast_n, 300.0, 0.0)
        };
        for (held_from, expected) in [
            // Held 0.5 s before the inversion: re-referenced.
            (0.5, Some(ValveEvent::Opened(OpenReason::Inversion))),
            // Held 0.29 s: let pass, the corner stays closed.
            (0.71, None),
            // Never held.
            (2.0, None),
        ] {
            let mut c = closed_at(0.0, 400.0);
            for i in 1..100 {
                let t = 0.01 * f64::from(i);
                assert_eq!(step(&p, &mut c, &wheel(t, held_from, 400.0)), None);
            }
            let ev = step(&p, &mut c, &wheel(1.0, held_from, -400.0));
            assert_eq!(ev, expected, "held from {held_from} s");
            if expected.is_none() {
                assert_eq!(c.mode(), CornerMode::Hard);
                // The load then falls below T2 on the new side: it opens kick-free, as #3
                // and #6 do (z = z_c).
                step(&p, &mut c, &wheel(1.2, held_from, -100.0));
                let ev = step(&p, &mut c, &wheel(1.201, held_from, -100.0));
                assert_eq!(ev, Some(ValveEvent::Opened(OpenReason::KickFree)));
            }
        }
        // Off (the paper's logic): every inversion is re-referenced, held or not.
        let mut c = closed_at(0.0, 400.0);
        let ev = step(
            &MultichamberParams::paper(),
            &mut c,
            &wheel(1.0, 2.0, -400.0),
        );
        assert_eq!(ev, Some(ValveEvent::Opened(OpenReason::Inversion)));
    }

    #[test]
    fn an_inversion_opening_re_closes_after_its_own_time() {
        // A lead opening at 0.5 s with the committed re-close: after t_min (100 ms) in the
        // paper, after `inversion_open_secs` when it is set; the next change waits t_min again.
        for (open_secs, reclose_at) in [(0.0, 0.6), (0.04, 0.54)] {
            let p = MultichamberParams {
                steering_lead: true,
                lead_reclose: true,
                inversion_open_secs: open_secs,
                ..MultichamberParams::paper()
            };
            let mut c = closed_at(0.0, 400.0);
            let lead = |t: f64| CornerSignals {
                lead_radps: -5.0,
                ..signals(t, 400.0, 400.0, 0.008)
            };
            assert_eq!(
                step(&p, &mut c, &lead(0.5)),
                Some(ValveEvent::Opened(OpenReason::SteeringLead))
            );
            let mut t = 0.5;
            let closed_at_secs = loop {
                t += 0.001;
                let ev = step(&p, &mut c, &signals(t, 400.0, 400.0, 0.008));
                if ev == Some(ValveEvent::Closed(CloseReason::InversionReclose)) {
                    break t;
                }
                assert!(t < 1.0, "never re-closed");
            };
            assert!(
                (closed_at_secs - reclose_at).abs() < 1.5e-3,
                "{open_secs}: {closed_at_secs}"
            );
            // Referenced to the side the lead predicts, on the stroke of the side being left.
            assert_eq!(
                c.closing().map(|k| (k.sign, k.stroke_m)),
                Some((-1.0, 0.008))
            );
        }
    }

    #[test]
    fn the_lead_is_deaf_for_its_refractory_time_after_a_switch() {
        let p = MultichamberParams {
            steering_lead: true,
            lead_refractory_secs: 0.4,
            ..MultichamberParams::paper()
        };
        let mut c = closed_at(0.0, 400.0);
        let lead = |t: f64| CornerSignals {
            lead_radps: -5.0,
            ..signals(t, 400.0, 400.0, 0.0)
        };
        assert_eq!(step(&p, &mut c, &lead(0.2)), None);
        assert_eq!(
            step(&p, &mut c, &lead(0.45)),
            Some(ValveEvent::Opened(OpenReason::SteeringLead))
        );
    }

    #[test]
    fn wait_open_opens_at_the_kick_free_stroke() {
        let p = MultichamberParams::paper();
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p, &mut c, &signals(1.0, 100.0, 300.0, 0.012)), None);
        assert_eq!(c.mode(), CornerMode::WaitOpen);
        assert_eq!(
            step(&p, &mut c, &signals(1.001, 100.0, 300.0, 0.00901)),
            None
        );
        assert_eq!(
            step(&p, &mut c, &signals(1.002, 100.0, 300.0, 0.00899)),
            Some(ValveEvent::Opened(OpenReason::KickFree))
        );
    }

    #[test]
    fn a_backup_opening_releases_the_corners_waiting_with_it() {
        // FL and RR closed loaded at +7 mm, FR and RL unloaded at −7 mm. At 1 s the loads of FL
        // and FR fall below T2, RL's at 1.2 s; RR stays loaded (HARD). Strokes: FL 3 mm short of
        // z_c (210 N), FR 10 mm short (700 N, beyond the cap), RL 3 mm short.
        let p = MultichamberParams {
            release_together: true,
            kick_rate_n_per_m: 70_000.0,
            kick_cap_n: 650.0,
            ..MultichamberParams::paper()
        };
        let closed = || {
            [
                closed_at(0.007, 400.0),
                closed_at(-0.007, -400.0),
                closed_at(-0.007, -400.0),
                closed_at(0.007, 400.0),
            ]
        };
        let strokes = [0.010, -0.017, -0.010, 0.007];
        let at = |t: f64, loads: [f64; 4], strokes: [f64; 4]| -> [CornerSignals; 4] {
            std::array::from_fn(|i| signals(t, loads[i], loads[i].signum() * 300.0, strokes[i]))
        };
        let step_all =
            |p: &MultichamberParams, corners: &mut [CornerState; 4], s: [CornerSignals; 4]| {
                let mut events: [Option<ValveEvent>; 4] =
                    std::array::from_fn(|i| step(p, &mut corners[i], &s[i]));
                release_together(p, corners, &s, &mut events);
                events
            };
        let mut corners = closed();
        let loaded = [100.0, -100.0, -400.0, 400.0];
        let released = [100.0, -100.0, -100.0, 400.0];
        assert_eq!(
            step_all(&p, &mut corners, at(1.0, loaded, strokes)),
            [None; 4]
        );
        assert_eq!(
            step_all(&p, &mut corners, at(1.2, released, strokes)),
            [None; 4]
        );
        assert_eq!(
            corners.map(|c| c.mode()),
            [
                CornerMode::WaitOpen,
                CornerMode::WaitOpen,
                CornerMode::WaitOpen,
                CornerMode::Hard
            ]
        );
        // T_backup after FL began to wait: FL opens by the backup timer, RL (waiting since
        // 1.2 s, within the cap) with it; FR (a 700 N kick) and RR (in HARD) do not.
        assert_eq!(
            step_all(&p, &mut corners, at(1.5, released, strokes)),
            [
                Some(ValveEvent::Opened(OpenReason::BackupTimer)),
                None,
                Some(ValveEvent::Opened(OpenReason::ReleasedTogether)),
                None
            ]
        );
        assert_eq!(corners[2].mode(), CornerMode::Soft);
        assert_eq!(corners[2].last_switch_secs, Some(1.5));
        assert_eq!(corners[1].mode(), CornerMode::WaitOpen);
        assert_eq!(corners[3].mode(), CornerMode::Hard);

        // A kick-free opening releases nothing: FL reaches z_c at 1.3 s, RL keeps waiting.
        let mut corners = closed();
        step_all(&p, &mut corners, at(1.0, loaded, strokes));
        step_all(&p, &mut corners, at(1.2, released, strokes));
        assert_eq!(
            step_all(
                &p,
                &mut corners,
                at(1.3, released, [0.00699, -0.017, -0.010, 0.007])
            ),
            [
                Some(ValveEvent::Opened(OpenReason::KickFree)),
                None,
                None,
                None
            ]
        );

        // Off, the backup opening is FL's alone.
        let p_off = MultichamberParams {
            release_together: false,
            ..p
        };
        let mut corners = closed();
        step_all(&p_off, &mut corners, at(1.0, loaded, strokes));
        step_all(&p_off, &mut corners, at(1.2, released, strokes));
        assert_eq!(
            step_all(&p_off, &mut corners, at(1.5, released, strokes)),
            [
                Some(ValveEvent::Opened(OpenReason::BackupTimer)),
                None,
                None,
                None
            ]
        );
    }

    #[test]
    fn an_inversion_opening_waits_for_the_corners_held_back_by_the_kick_cap() {
        // Closed at +7 mm by a +400 N load; at 1 s the load is −400 N against a slow +300 N:
        // the paper's inversion. The stroke, 2 mm, is 5 mm from z_c (350 N, within the cap).
        let p = MultichamberParams {
            kick_rate_n_per_m: 70_000.0,
            kick_cap_n: 650.0,
            inversion_sync_secs: 0.03,
            ..MultichamberParams::paper()
        };
        let at = |t: f64, stroke_m: f64, others_capped: bool| CornerSignals {
            others_capped,
            ..signals(t, -400.0, 300.0, stroke_m)
        };
        let opened = Some(ValveEvent::Opened(OpenReason::Inversion));
        // Alone, it opens at once.
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p, &mut c, &at(1.0, 0.002, false)), opened);
        // While another corner waits on the cap it waits too, 30 ms at most…
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p, &mut c, &at(1.0, 0.002, true)), None);
        assert_eq!(step(&p, &mut c, &at(1.029, 0.002, true)), None);
        assert_eq!(step(&p, &mut c, &at(1.030, 0.002, true)), opened);
        // …and opens as soon as the other is within the cap.
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p, &mut c, &at(1.0, 0.002, true)), None);
        assert_eq!(step(&p, &mut c, &at(1.012, 0.002, false)), opened);
        // Without the sync the signal changes nothing.
        let p0 = MultichamberParams {
            inversion_sync_secs: 0.0,
            ..p
        };
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p0, &mut c, &at(1.0, 0.002, true)), opened);
        // What the other corners see: a corner whose inversion waits on the cap (a 10 mm
        // swing, 700 N), and no longer once its stroke comes within it.
        let mut c = closed_at(0.007, 400.0);
        assert_eq!(step(&p, &mut c, &at(1.0, -0.003, false)), None);
        assert!(waits_on_cap(&p, &c, -0.003));
        assert!(!waits_on_cap(&p, &c, 0.0));
        assert!(!waits_on_cap(&p, &closed_at(0.007, 400.0), -0.003));
    }

    #[test]
    fn wait_open_resumes_hard_on_the_same_side_only() {
        let p = MultichamberParams::paper();
        let mut c = closed_at(0.0, 400.0);
        step(&p, &mut c, &signals(1.0, 100.0, 300.0, 0.01));
        assert_eq!(c.mode(), CornerMode::WaitOpen);
        step(&p, &mut c, &signals(1.001, 350.0, 300.0, 0.01));
        assert_eq!(c.mode(), CornerMode::Hard);
        assert_eq!(c.closing().unwrap().stroke_m, 0.0, "z_c is kept");
    }

    #[test]
    fn inversion_inside_the_dwell_is_pending() {
        let p = MultichamberParams::paper();
        let mut c = closed_at(0.0, 400.0);
        // Filters agree: armed.
        step(&p, &mut c, &signals(0.01, 400.0, 200.0, 0.0));
        // Disagree, opposite side, beyond T3, but only 50 ms after the closing.
        assert_eq!(step(&p, &mut c, &signals(0.05, -350.0, 100.0, 0.0)), None);
        assert_eq!(c.inversion_pending, Some(OpenReason::Inversion));
        // Still pending when the inversion test no longer holds; opens at the dwell.
        assert_eq!(step(&p, &mut c, &signals(0.099, -100.0, -100.0, 0.0)), None);
        assert_eq!(
            step(&p, &mut c, &signals(0.1, -100.0, -100.0, 0.0)),
            Some(ValveEvent::Opened(OpenReason::Inversion))
        );
        assert_eq!(c.mode(), CornerMode::InvOpen);
        assert!(!c.inversion_armed);
    }

    #[test]
    fn closing_during_an_inversion_starts_disarmed() {
        let p = MultichamberParams::paper();
        let mut c = CornerState::new(CornerMode::Soft);
        step(&p, &mut c, &signals(0.0, -400.0, 300.0, 0.0));
        assert_eq!(c.mode(), CornerMode::Hard);
        // Closed with s_c = −1 while F_slow > 0. The load flips to the other side with the
        // filters still disagreeing: inv_raw holds, but the latch is not armed until the
        // filters have agreed once, so #2 does not fire.
        step(&p, &mut c, &signals(0.5, 400.0, -300.0, 0.0));
        assert_eq!(c.mode(), CornerMode::Hard);
    }

    #[test]
    fn inv_open_recloses_or_goes_soft_after_the_dwell() {
        let p = MultichamberParams::paper();
        let mut c = closed_at(0.0, 400.0);
        step(&p, &mut c, &signals(0.2, 400.0, 200.0, 0.0));
        step(&p, &mut c, &signals(0.3, -310.0, 100.0, 0.004));
        assert_eq!(c.mode(), CornerMode::InvOpen);
        assert_eq!(step(&p, &mut c, &signals(0.399, -800.0, 50.0, 0.0)), None);
        assert_eq!(
            step(&p, &mut c, &signals(0.4, -800.0, 50.0, -0.003)),
            Some(ValveEvent::Closed(CloseReason::InversionReclose))
        );
        let k = c.closing().unwrap();
        assert_eq!((k.stroke_m, k.sign), (-0.003, -1.0));

        let mut c = closed_at(0.0, 400.0);
        step(&p, &mut c, &signals(0.2, 400.0, 200.0, 0.0));
        step(&p, &mut c, &signals(0.3, -310.0, 100.0, 0.004));
        assert_eq!(step(&p, &mut c, &signals(0.4, -250.0, 50.0, 0.0)), None);
        assert_eq!(c.mode(), CornerMode::Soft);
    }

    #[test]
    fn stroke_timed_reclose_cases() {
        let mut p = MultichamberParams::paper();
        p.stroke_timed_reclose = true;
        let inv_open = || {
            let mut c = closed_at(0.0, 400.0);
            step(&p, &mut c, &signals(0.2, 400.0, 200.0, 0.0));
            step(&p, &mut c, &signals(0.3, -310.0, 100.0, 0.004));
            assert_eq!(c.mode(), CornerMode::InvOpen);
            c
        };
        // 7s: new side, stroke still compressed (old side).
        let mut c = inv_open();
        assert_eq!(
            step(&p, &mut c, &signals(0.4, -800.0, 50.0, 0.001)),
            Some(ValveEvent::Closed(CloseReason::InversionReclose))
        );
        // 8s: new side, stroke already extended: SOFT, then #1 closes late at the next step.
        let mut c = inv_open();
        assert_eq!(step(&p, &mut c, &signals(0.4, -800.0, 50.0, -0.001)), None);
        assert_eq!(c.mode(), CornerMode::Soft);
        assert_eq!(
            step(&p, &mut c, &signals(0.401, -805.0, 50.0, -0.0011)),
            Some(ValveEvent::Closed(CloseReason::LateReclose))
        );
        // 8w: new load building (below T1), stroke on the old side: wait open; then 7s.
        let mut c = inv_open();
        assert_eq!(step(&p, &mut c, &signals(0.4, -200.0, 50.0, 0.002)), None);
        assert_eq!(c.mode(), CornerMode::InvOpen);
        assert_eq!(
            step(&p, &mut c, &signals(0.41, -320.0, 50.0, 0.001)),
            Some(ValveEvent::Closed(CloseReason::InversionReclose))
        );
        // 8e: load back on the old side: SOFT as #8; a later #1 is an ordinary closing.
        let mut c = inv_open();
        assert_eq!(step(&p, &mut c, &signals(0.4, 200.0, 50.0, 0.002)), None);
        assert_eq!(c.mode(), CornerMode::Soft);
        assert_eq!(
            step(&p, &mut c, &signals(0.5, 350.0, 50.0, 0.002)),
            Some(ValveEvent::Closed(CloseReason::LoadAboveThreshold))
        );
    }

    #[test]
    fn early_inversion_condition() {
        let mut p = MultichamberParams::paper();
        p.early_inversion = true;
        let s = |fast_n: f64, rate: f64, raw_n: f64| CornerSignals {
            time_secs: 1.0,
            raw_n,
            fast_n,
            slow_n: 500.0,
            fast_rate_n_per_s: rate,
            stroke_m: 0.0,
            lead_radps: 0.0,
            lead_angle_rad: 0.0,
            others_capped: false,
        };
        // s_c = +1: F 500 N falling at 5000 N/s: t_zc = 0.1 s < 0.12 s; raw at −200 N.
        assert!(p.early_inversion_seen(1.0, &s(500.0, -5000.0, -200.0)));
        // t_zc = 0.13 s.
        assert!(!p.early_inversion_seen(1.0, &s(650.0, -5000.0, -200.0)));
        // Too slow.
        assert!(!p.early_inversion_seen(1.0, &s(100.0, -1900.0, -200.0)));
        // The unfiltered load has not gone through: a turn exit.
        assert!(!p.early_inversion_seen(1.0, &s(300.0, -5000.0, -100.0)));
        // Already crossed counts.
        assert!(p.early_inversion_seen(1.0, &s(-50.0, -5000.0, -400.0)));
        // Mirrored for s_c = −1.
        assert!(p.early_inversion_seen(-1.0, &s(-500.0, 5000.0, 200.0)));
        p.early_inversion = false;
        assert!(!p.early_inversion_seen(1.0, &s(500.0, -5000.0, -200.0)));
    }

    #[test]
    fn validation_names_parameter_and_rule() {
        assert!(MultichamberParams::paper().validate().is_ok());
        assert!(MultichamberParams::improved().validate().is_ok());
        type Breaks = fn(&mut MultichamberParams);
        let cases: [(Breaks, &str); 6] = [
            (|p| p.t2_n = 400.0, "t2_n"),
            (|p| p.t3_n = 0.0, "t3_n"),
            (|p| p.slow_cutoff_hz = 5.0, "slow_cutoff_hz"),
            (|p| p.backup_secs = -1.0, "backup_secs"),
            (|p| p.kick_tolerance_m = f64::NAN, "kick_tolerance_m"),
            (|p| p.inversion_horizon_secs = 0.0, "inversion_horizon_secs"),
        ];
        for (breaks, name) in cases {
            let mut p = MultichamberParams::paper();
            breaks(&mut p);
            match p.validate() {
                Err(ControlError::Parameter(e)) => assert_eq!(e.field, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
