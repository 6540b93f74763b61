//! The paper's performance indexes of a run, computed from its step records with the
//! definitions of `airride-metrics`.
//!
//! * **Held phases** come from the driver's own inputs: intervals of at least
//!   [`MIN_HELD_PHASE_SECS`] in which the steering-wheel angle (for roll) or the brake pedal (for
//!   pitch) stays constant and non-zero. A chicane gives one phase per step steer, a single brake
//!   one phase.
//! * **J_φ, J_θ** (paper eq. 4): per held phase, |mean| of roll or pitch over the steady window
//!   (the last half of the phase, at least 0.5 s); the index is the mean over the phases, with the
//!   first phase left out when there are several (the paper compares the phases that follow the
//!   first maneuver).
//! * **J_z** (paper eq. 5): max |A_z| at the CoG over 0.5 s after each valve opening; for a car
//!   whose valves never open, after the instant the driver's input ends. Reported beside it: the
//!   same over the body points above the front and rear axles, and the largest kick force.
//! * **a_w**: ISO 2631-1 Wk-weighted rms of A_z over the whole run.
//! * Valve switches per corner and the shortest interval between two switches.

use airride_metrics::{
    DEFAULT_POST_OPENING_WINDOW_SECS, Phase, SteadyOptions, input_end_time, peak_after_events,
    steady_state_index, valve_switches, weighted_rms,
};

use crate::corner::{Corner, PerCorner};
use crate::record::StepRecord;

/// Shortest interval that counts as a held phase [s].
pub const MIN_HELD_PHASE_SECS: f64 = 1.0;

/// One corner's valve activity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerSwitches {
    /// Valve openings.
    pub openings: usize,
    /// Valve closings.
    pub closings: usize,
    /// Shortest interval between two successive switches [s], if there were two.
    pub min_interval_secs: Option<f64>,
    /// Largest |kick force| at an opening [N].
    pub max_kick_n: f64,
}

/// The indexes of one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunIndexes {
    /// J_φ [rad], if the run has held steering phases.
    pub j_roll_rad: Option<f64>,
    /// Number of steering phases averaged in J_φ.
    pub roll_phases: usize,
    /// J_θ [rad], if the run has held braking phases.
    pub j_pitch_rad: Option<f64>,
    /// J_z at the CoG [m/s²], if there was an opening or an end of the driver's input.
    pub j_z_mps2: Option<f64>,
    /// The same above the front axle [m/s²].
    pub j_z_front_mps2: Option<f64>,
    /// The same above the rear axle [m/s²].
    pub j_z_rear_mps2: Option<f64>,
    /// Wk-weighted rms of A_z [m/s²].
    pub weighted_rms_az_mps2: Option<f64>,
    /// Per corner.
    pub switches: PerCorner<CornerSwitches>,
    /// Largest |kick force| over all corners [N].
    pub max_kick_n: f64,
}

/// Intervals (start, end) [s, record time] of at least `min_secs` in which `signal` stays within
/// `tolerance` of a non-zero value.
pub fn held_phases(
    times: &[f64],
    signal: &[f64],
    tolerance: f64,
    min_secs: f64,
) -> Vec<(f64, f64)> {
    let mut phases = Vec::new();
    let mut start = 0;
    for i in 1..=signal.len() {
        let ends = i == signal.len() || (signal[i] - signal[start]).abs() > tolerance;
        if ends {
            let (t0, t1) = (times[start], times[i - 1]);
            if signal[start].abs() > tolerance && t1 - t0 >= min_secs {
                phases.push((t0, t1));
            }
            start = i;
        }
    }
    phases
}

fn steady(
    records: &[StepRecord],
    dt: f64,
    phases: &[(f64, f64)],
    f: impl Fn(&StepRecord) -> f64,
) -> Option<(f64, usize)> {
    if phases.is_empty() {
        return None;
    }
    let signal: Vec<f64> = records.iter().map(&f).collect();
    let phases: Vec<Phase> = phases.iter().map(|&(a, b)| Phase::new(a, b)).collect();
    let options = SteadyOptions {
        exclude_first_phase: phases.len() > 1,
        ..SteadyOptions::default()
    };
    let index = steady_state_index(&signal, dt, &phases, options).ok()?;
    Some((index.mean_abs, index.phases_averaged))
}

/// Computes the indexes of a run recorded at every step of `dt`.
pub fn compute(records: &[StepRecord], dt: f64) -> RunIndexes {
    let mut out = RunIndexes::default();
    if records.is_empty() {
        return out;
    }
    // Every time below is counted from the first record, as airride-metrics counts them.
    let times: Vec<f64> = records
        .iter()
        .map(|r| r.time_s - records[0].time_s)
        .collect();
    let steering: Vec<f64> = records.iter().map(|r| r.steering_wheel_rad).collect();
    let brake: Vec<f64> = records.iter().map(|r| r.brake).collect();

    let steer_phases = held_phases(&times, &steering, 1e-4, MIN_HELD_PHASE_SECS);
    if let Some((j, n)) = steady(records, dt, &steer_phases, |r| r.roll_rad) {
        out.j_roll_rad = Some(j);
        out.roll_phases = n;
    }
    let brake_phases = held_phases(&times, &brake, 1e-4, MIN_HELD_PHASE_SECS);
    out.j_pitch_rad = steady(records, dt, &brake_phases, |r| r.pitch_rad).map(|(j, _)| j);

    // Openings of any corner (record time of the first open sample), else the input's end.
    let mut openings = Vec::new();
    for c in Corner::ALL {
        let open: Vec<bool> = records.iter().map(|r| r.corners[c].valve_open).collect();
        if let Ok(stats) = valve_switches(&open, dt) {
            openings.extend(stats.opening_times_s.iter().copied());
            out.switches[c] = CornerSwitches {
                openings: stats.openings,
                closings: stats.closings,
                min_interval_secs: stats.min_interval_s,
                max_kick_n: records
                    .iter()
                    .map(|r| r.corners[c].kick_force_n.abs())
                    .fold(0.0, f64::max),
            };
        }
        out.max_kick_n = out.max_kick_n.max(out.switches[c].max_kick_n);
    }
    if openings.is_empty() {
        let end_of = |s: &[f64]| input_end_time(s, dt, 1e-4).ok().flatten();
        if let Some(t) = [end_of(&steering), end_of(&brake)]
            .into_iter()
            .flatten()
            .reduce(f64::max)
        {
            openings.push(t);
        }
    }
    openings.sort_by(f64::total_cmp);
    let after = |f: fn(&StepRecord) -> f64| {
        let signal: Vec<f64> = records.iter().map(f).collect();
        peak_after_events(&signal, dt, &openings, DEFAULT_POST_OPENING_WINDOW_SECS)
            .ok()
            .map(|p| p.max_abs)
    };
    if !openings.is_empty() {
        out.j_z_mps2 = after(|r| r.az_mps2);
        out.j_z_front_mps2 = after(|r| r.az_front_mps2);
        out.j_z_rear_mps2 = after(|r| r.az_rear_mps2);
    }
    let az: Vec<f64> = records.iter().map(|r| r.az_mps2).collect();
    out.weighted_rms_az_mps2 = weighted_rms(&az, dt).ok();
    out
}

/// A run's indexes divided by the passive-hard car's on the same maneuver (`None` where either
/// run lacks the index or the reference is zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NormalizedIndexes {
    /// J_φ / J_φ,hard.
    pub j_roll: Option<f64>,
    /// J_θ / J_θ,hard.
    pub j_pitch: Option<f64>,
    /// J_z / J_z,hard at the CoG.
    pub j_z: Option<f64>,
    /// The same above the front axle.
    pub j_z_front: Option<f64>,
    /// The same above the rear axle.
    pub j_z_rear: Option<f64>,
    /// Wk-weighted rms / the hard car's.
    pub weighted_rms_az: Option<f64>,
}

impl RunIndexes {
    /// These indexes normalized by `hard`'s, the passive-hard car on the same maneuver.
    pub fn normalized_by(&self, hard: &RunIndexes) -> NormalizedIndexes {
        let ratio = |a: Option<f64>, b: Option<f64>| {
            a.zip(b)
                .and_then(|(a, b)| airride_metrics::normalized(a, b))
        };
        NormalizedIndexes {
            j_roll: ratio(self.j_roll_rad, hard.j_roll_rad),
            j_pitch: ratio(self.j_pitch_rad, hard.j_pitch_rad),
            j_z: ratio(self.j_z_mps2, hard.j_z_mps2),
            j_z_front: ratio(self.j_z_front_mps2, hard.j_z_front_mps2),
            j_z_rear: ratio(self.j_z_rear_mps2, hard.j_z_rear_mps2),
            weighted_rms_az: ratio(self.weighted_rms_az_mps2, hard.weighted_rms_az_mps2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_phases_are_found_in_a_chicane_like_input() {
        let dt = 0.01;
        let times: Vec<f64> = (0..1000).map(|i| f64::from(i) * dt).collect();
        // 0 until 1 s, +1 from 1 to 4 s, a ramp, −1 from 4.5 to 8 s, then 0.
        let signal: Vec<f64> = times
            .iter()
            .map(|&t| match t {
                t if t < 1.0 => 0.0,
                t if t < 4.0 => 1.0,
                t if t < 4.5 => 1.0 - 4.0 * (t - 4.0),
                t if t < 8.0 => -1.0,
                _ => 0.0,
            })
            .collect();
        let phases = held_phases(&times, &signal, 1e-6, 1.0);
        assert_eq!(phases.len(), 2, "{phases:?}");
        // The ramp starts at 1.0 itself, so the first phase ends on its first sample, 4.00 s.
        assert!((phases[0].0 - 1.0).abs() < 1e-9 && (phases[0].1 - 4.0).abs() < 1e-9);
        assert!((phases[1].0 - 4.5).abs() < 1e-9 && (phases[1].1 - 7.99).abs() < 1e-9);
    }

    #[test]
    fn normalization_divides_by_the_hard_car() {
        let hard = RunIndexes {
            j_roll_rad: Some(0.04),
            j_z_mps2: Some(0.0),
            ..RunIndexes::default()
        };
        let other = RunIndexes {
            j_roll_rad: Some(0.03),
            j_z_mps2: Some(0.1),
            ..RunIndexes::default()
        };
        let n = other.normalized_by(&hard);
        assert!((n.j_roll.unwrap() - 0.75).abs() < 1e-12);
        assert_eq!(n.j_z, None, "a zero reference gives no ratio");
        assert_eq!(n.j_pitch, None);
    }
}
