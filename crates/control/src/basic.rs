//! Controller (a): the basic hardening logic (paper §V-A; `docs/model/controllers.md`, section
//! "The basic hardening logic"). Its transition table is in the crate docs.

use crate::corner::{CloseReason, CornerMode, CornerSignals, CornerState, OpenReason, ValveEvent};
use crate::error::{ControlError, positive};
use crate::estimate::DEFAULT_FAST_CUTOFF_HZ;

/// Parameters of the basic hardening logic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasicParams {
    /// T1, the closing threshold on |F_fast| \[N\]. Default 300 N (paper: ≈ 1 m/s² lateral,
    /// 2 m/s² longitudinal on its car).
    pub t1_n: f64,
    /// T2, the opening threshold on |F_fast| \[N\], < T1. Default 150 N (proposal): the 2:1
    /// band is several times the estimate noise; a larger T2 gives a smaller kick but more
    /// toggling. Useful range 100–200 N.
    pub t2_n: f64,
    /// Cut-off of the fast estimate \[Hz\]. Default 4 Hz (proposal).
    pub fast_cutoff_hz: f64,
    /// t_min, the minimum time between two valve changes \[s\], both ways. Default 0.1 s
    /// (paper).
    pub min_switch_interval_secs: f64,
}

impl Default for BasicParams {
    fn default() -> Self {
        Self::paper()
    }
}

impl BasicParams {
    /// The paper's logic with the reconstructed defaults: T1 300 N, T2 150 N, 4 Hz, 100 ms.
    pub const fn paper() -> Self {
        Self {
            t1_n: 300.0,
            t2_n: 150.0,
            fast_cutoff_hz: DEFAULT_FAST_CUTOFF_HZ,
            min_switch_interval_secs: 0.1,
        }
    }

    /// Checks every field; the error names the first that breaks its rule. The Nyquist rule
    /// on the cut-off needs the step and is checked by the controller.
    pub fn validate(&self) -> Result<(), ControlError> {
        check_thresholds(self.t1_n, self.t2_n)?;
        positive("fast_cutoff_hz", self.fast_cutoff_hz)?;
        positive("min_switch_interval_secs", self.min_switch_interval_secs)?;
        Ok(())
    }
}

/// T1 finite and > 0, T2 finite, > 0 and < T1.
pub(crate) fn check_thresholds(close_n: f64, open_n: f64) -> Result<(), ControlError> {
    positive("t1_n", close_n)?;
    positive("t2_n", open_n)?;
    if open_n < close_n {
        Ok(())
    } else {
        Err(ControlError::parameter(
            "t2_n",
            open_n,
            format!("< t1_n = {close_n} (T2 < T1)"),
        ))
    }
}

/// One step of one corner.
pub(crate) fn step(p: &BasicParams, c: &mut CornerState, s: &CornerSignals) -> Option<ValveEvent> {
    let load = s.fast_n.abs();
    if !c.dwell_ok(s.time_secs, p.min_switch_interval_secs) {
        return None;
    }
    match c.mode {
        CornerMode::Soft if load > p.t1_n => {
            c.close(s.time_secs, s.stroke_m, s.fast_n);
            Some(ValveEvent::Closed(CloseReason::LoadAboveThreshold))
        }
        CornerMode::Hard if load < p.t2_n => {
            c.open(s.time_secs, CornerMode::Soft);
            Some(ValveEvent::Opened(OpenReason::LoadBelowThreshold))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signals(time_secs: f64, fast_n: f64) -> CornerSignals {
        CornerSignals {
            time_secs,
            raw_n: fast_n,
            fast_n,
            slow_n: fast_n,
            fast_rate_n_per_s: 0.0,
            stroke_m: 0.004,
            lead_radps: 0.0,
            lead_angle_rad: 0.0,
            others_capped: false,
        }
    }

    #[test]
    fn hysteresis_and_dwell() {
        let p = BasicParams::paper();
        let mut c = CornerState::new(CornerMode::Soft);
        // 300 N is not beyond T1.
        assert_eq!(step(&p, &mut c, &signals(0.0, 300.0)), None);
        assert_eq!(
            step(&p, &mut c, &signals(0.001, -300.5)),
            Some(ValveEvent::Closed(CloseReason::LoadAboveThreshold))
        );
        assert_eq!(c.closing().unwrap().stroke_m, 0.004);
        assert_eq!(c.closing().unwrap().sign, -1.0);
        // Below T2 but inside the dwell: stays HARD, nothing latched.
        assert_eq!(step(&p, &mut c, &signals(0.05, 10.0)), None);
        assert_eq!(c.mode(), CornerMode::Hard);
        // Dwell over but back above T2: stays HARD.
        assert_eq!(step(&p, &mut c, &signals(0.2, 160.0)), None);
        // 150 N is not below T2.
        assert_eq!(step(&p, &mut c, &signals(0.21, -150.0)), None);
        assert_eq!(
            step(&p, &mut c, &signals(0.22, -149.0)),
            Some(ValveEvent::Opened(OpenReason::LoadBelowThreshold))
        );
        assert_eq!(c.mode(), CornerMode::Soft);
        assert_eq!(c.last_switch_secs(), Some(0.22));
    }

    #[test]
    fn validation_names_the_rule() {
        let mut p = BasicParams::paper();
        assert!(p.validate().is_ok());
        p.t2_n = 300.0;
        match p.validate() {
            Err(ControlError::Parameter(e)) => {
                assert_eq!(e.field, "t2_n");
                assert!(e.rule.contains("T2 < T1"), "{}", e.rule);
            }
            other => panic!("{other:?}"),
        }
        p = BasicParams::paper();
        p.min_switch_interval_secs = 0.0;
        assert!(p.validate().is_err());
    }
}
