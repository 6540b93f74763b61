//! airride's own strategies as [`StrategyFactory`]s: `soft`, `hard`, `basic`, `paper` and
//! `multichamber`. Each declares its `[controller]` keys once, in a field table that gives the
//! key, unit, meaning, default (read off the preset) and where the value goes; the key is also
//! the parameter struct's field name, so a rule broken in `validate` names the key as is.

use std::sync::Arc;

use crate::basic::BasicParams;
use crate::controller::{ControllerKind, ValveController};
use crate::error::ControlError;
use crate::geometry::EcuGeometry;
use crate::multichamber::MultichamberParams;
use crate::strategy::{DynStrategy, ParamSpec, Params, StrategyFactory, StrategyInfo};

/// Every bundled factory, in the order of tables and comparisons.
pub(crate) fn factories() -> Vec<Arc<dyn StrategyFactory>> {
    vec![
        Arc::new(Passive { open: true }),
        Arc::new(Passive { open: false }),
        Arc::new(Basic),
        Arc::new(Multichamber {
            name: "paper",
            summary: "the paper's multichamber logic as reconstructed: kick-free opening, \
                      re-referencing at maneuver inversions",
            preset: MultichamberParams::paper(),
        }),
        Arc::new(Multichamber {
            name: "multichamber",
            summary: "the paper's logic with airride's refinements, calibrated for the \
                      bundled sedan: early inversion, a steering lead confirmed by the load, \
                      committed and stroke-timed re-close, a kick cap, slaloms held closed, \
                      corners opened together, held phases only re-referenced",
            preset: MultichamberParams::airride(),
        }),
    ]
}

/// One `[controller]` key of a parameter struct `P`.
struct Field<P> {
    key: &'static str,
    unit: &'static str,
    doc: &'static str,
    kind: FieldKind<P>,
}

enum FieldKind<P> {
    Number {
        get: fn(&P) -> f64,
        set: fn(&mut P, f64),
    },
    Flag {
        get: fn(&P) -> bool,
        set: fn(&mut P, bool),
    },
}

fn specs<P>(fields: &[Field<P>], preset: &P) -> Vec<ParamSpec> {
    fields
        .iter()
        .map(|f| match f.kind {
            FieldKind::Number { get, .. } => ParamSpec::number(f.key, get(preset), f.unit, f.doc),
            FieldKind::Flag { get, .. } => ParamSpec::flag(f.key, get(preset), f.doc),
        })
        .collect()
}

/// The preset with every key `params` sets (an unset key keeps the preset's value exactly).
fn read<P: Copy>(fields: &[Field<P>], preset: &P, params: &Params) -> Result<P, ControlError> {
    let mut p = *preset;
    for f in fields.iter().filter(|f| params.get(f.key).is_some()) {
        match f.kind {
            FieldKind::Number { get, set } => set(&mut p, params.number(f.key, get(preset))?),
            FieldKind::Flag { get, set } => set(&mut p, params.flag(f.key, get(preset))?),
        }
    }
    Ok(p)
}

macro_rules! number {
    ($key:ident, $unit:expr, $doc:expr) => {
        Field {
            key: stringify!($key),
            unit: $unit,
            doc: $doc,
            kind: FieldKind::Number {
                get: |p| p.$key,
                set: |p, v| p.$key = v,
            },
        }
    };
}

macro_rules! flag {
    ($key:ident, $doc:expr) => {
        Field {
            key: stringify!($key),
            unit: "",
            doc: $doc,
            kind: FieldKind::Flag {
                get: |p| p.$key,
                set: |p, v| p.$key = v,
            },
        }
    };
}

const T1_DOC: &str = "T1, closing threshold on |F_fast|";
const T2_DOC: &str = "T2, opening threshold on |F_fast|, < T1";
const FAST_DOC: &str = "cut-off of the fast load-transfer estimate";
const DWELL_DOC: &str = "t_min, shortest time between two valve changes";

const BASIC_FIELDS: &[Field<BasicParams>] = &[
    number!(t1_n, "N", T1_DOC),
    number!(t2_n, "N", T2_DOC),
    number!(fast_cutoff_hz, "Hz", FAST_DOC),
    number!(min_switch_interval_secs, "s", DWELL_DOC),
];

const MULTICHAMBER_FIELDS: &[Field<MultichamberParams>] = &[
    number!(t1_n, "N", T1_DOC),
    number!(t2_n, "N", T2_DOC),
    number!(t3_n, "N", "T3, smallest |F_fast| of a maneuver inversion"),
    number!(fast_cutoff_hz, "Hz", FAST_DOC),
    number!(
        slow_cutoff_hz,
        "Hz",
        "cut-off of the slow estimate (inversion test)"
    ),
    number!(min_switch_interval_secs, "s", DWELL_DOC),
    number!(kick_tolerance_m, "m", "kick-free stroke tolerance"),
    number!(
        backup_secs,
        "s",
        "longest wait for a kick-free stroke before opening"
    ),
    flag!(
        kick_avoidance,
        "open only at a kick-free stroke (paper, cycle i)"
    ),
    flag!(
        inversion_management,
        "re-reference at maneuver inversions (paper, cycle ii)"
    ),
    flag!(
        early_inversion,
        "detect an inversion by the predicted zero crossing of F_fast"
    ),
    number!(
        inversion_horizon_secs,
        "s",
        "horizon of the predicted zero crossing"
    ),
    number!(
        inversion_min_rate_n_per_s,
        "N/s",
        "smallest |dF_fast/dt| of an early inversion"
    ),
    number!(
        inversion_confirm_n,
        "N",
        "how far the raw estimate must be on the other side"
    ),
    flag!(
        steering_lead,
        "open on a fast counter-steer (steering-wheel rate lead)"
    ),
    number!(
        steering_lead_min_rate_radps,
        "rad/s",
        "smallest steering-wheel rate of the lead"
    ),
    Field {
        key: "steering_lead_min_angle_deg",
        unit: "deg",
        doc: "the lead also needs the wheel this far past the centre",
        kind: FieldKind::Number {
            // Degrees shown to 1e-9, so 3° reads back as 3, not 3.0000000000000004.
            get: |p| (p.steering_lead_min_angle_rad.to_degrees() * 1e9).round() / 1e9,
            set: |p, v| p.steering_lead_min_angle_rad = v.to_radians(),
        },
    },
    flag!(
        lead_reclose,
        "a lead opening re-closes after the dwell, on the new side"
    ),
    flag!(
        stroke_timed_reclose,
        "an inversion opening re-closes by the stroke, not the dwell"
    ),
    flag!(
        kick_free_two_sided,
        "open only at |z − z_c| ≤ tol, not at any stroke past z_c"
    ),
    number!(
        kick_rate_n_per_m,
        "N/m",
        "the ECU's kick per metre of |z − z_c| (k_hard − k_soft)"
    ),
    number!(
        kick_cap_n,
        "N",
        "largest predicted kick of an inversion or backup opening"
    ),
    number!(
        lead_refractory_secs,
        "s",
        "the steering lead is deaf this long after a re-close"
    ),
    number!(
        inversion_min_phase_secs,
        "s",
        "an inversion sooner than this after the last one is an alternation: stay closed"
    ),
    number!(
        release_dwell_secs,
        "s",
        "|F_fast| stays below T2 this long before a closed corner waits to open"
    ),
    number!(
        inversion_open_secs,
        "s",
        "how long an inversion opening stays open before re-closing (0: t_min)"
    ),
    flag!(
        lead_confirm,
        "the steering lead also needs F_fast moving to the new side (inversion_min_rate)"
    ),
    number!(
        inversion_sync_secs,
        "s",
        "an inversion opening waits this long at most for the corners held back by the kick cap"
    ),
    flag!(
        release_together,
        "a backup opening opens every corner waiting in WAIT_OPEN with it"
    ),
    number!(
        inversion_hold_secs,
        "s",
        "an inversion is re-referenced only after the wheel was held this long in the phase"
    ),
    number!(
        inversion_hold_rate_radps,
        "rad/s",
        "the wheel counts as held below this steering-wheel rate"
    ),
];

/// `soft` (every valve open) or `hard` (every valve closed), whatever the car does.
#[derive(Debug)]
struct Passive {
    open: bool,
}

impl StrategyFactory for Passive {
    fn info(&self) -> StrategyInfo {
        StrategyInfo {
            name: if self.open { "soft" } else { "hard" },
            summary: if self.open {
                "passive: every valve always open (big volume, soft spring)"
            } else {
                "passive: every valve always closed (main chamber only, hard spring)"
            },
            params: Vec::new(),
        }
    }

    fn build(
        &self,
        _params: &Params,
        geometry: EcuGeometry,
    ) -> Result<Arc<dyn DynStrategy>, ControlError> {
        let kind = if self.open {
            ControllerKind::PassiveSoft
        } else {
            ControllerKind::PassiveHard
        };
        Ok(Arc::new(ValveController::new(geometry, kind)?))
    }
}

/// `basic`: the basic hardening logic, controller (a).
#[derive(Debug)]
struct Basic;

impl StrategyFactory for Basic {
    fn info(&self) -> StrategyInfo {
        StrategyInfo {
            name: "basic",
            summary: "the paper's basic hardening logic: close above T1, open below T2",
            params: specs(BASIC_FIELDS, &BasicParams::paper()),
        }
    }

    fn build(
        &self,
        params: &Params,
        geometry: EcuGeometry,
    ) -> Result<Arc<dyn DynStrategy>, ControlError> {
        let p = read(BASIC_FIELDS, &BasicParams::paper(), params)?;
        Ok(Arc::new(ValveController::new(
            geometry,
            ControllerKind::Basic(p),
        )?))
    }
}

/// `paper` and `multichamber`: the multichamber logic from a preset.
#[derive(Debug)]
struct Multichamber {
    name: &'static str,
    summary: &'static str,
    preset: MultichamberParams,
}

impl StrategyFactory for Multichamber {
    fn info(&self) -> StrategyInfo {
        StrategyInfo {
            name: self.name,
            summary: self.summary,
            params: specs(MULTICHAMBER_FIELDS, &self.preset),
        }
    }

    fn build(
        &self,
        params: &Params,
        geometry: EcuGeometry,
    ) -> Result<Arc<dyn DynStrategy>, ControlError> {
        let p = read(MULTICHAMBER_FIELDS, &self.preset, params)?;
        Ok(Arc::new(ValveController::new(
            geometry,
            ControllerKind::Multichamber(p),
        )?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::{ParamValue, Registry};

    const GEOMETRY: EcuGeometry = EcuGeometry {
        mass_kg: 2100.0,
        cog_height_m: 0.56,
        wheelbase_m: 3.3,
        track_m: 1.6,
    };

    #[test]
    fn the_bundled_names_in_order() {
        assert_eq!(
            Registry::bundled().names(),
            ["soft", "hard", "basic", "paper", "multichamber"]
        );
    }

    #[test]
    fn defaults_are_read_off_the_presets_and_round_trip() {
        let r = Registry::bundled();
        let mc = r.get("multichamber").unwrap();
        let angle = mc
            .params
            .iter()
            .find(|p| p.key == "steering_lead_min_angle_deg")
            .unwrap();
        let ParamValue::Number(deg) = angle.default else {
            panic!("{angle:?}")
        };
        assert!((deg - 10.5).abs() < 1e-12, "{deg}");
        // Every default set explicitly builds the preset: exactly, but for the angle's
        // degree round trip (one ulp).
        let mut params = Params::new();
        for p in &mc.params {
            params.set(p.key, p.default);
        }
        let preset = MultichamberParams::airride();
        let read = read(MULTICHAMBER_FIELDS, &preset, &params).unwrap();
        assert!(
            (read.steering_lead_min_angle_rad - preset.steering_lead_min_angle_rad).abs() < 1e-15
        );
        let same_angle = MultichamberParams {
            steering_lead_min_angle_rad: preset.steering_lead_min_angle_rad,
            ..read
        };
        assert_eq!(same_angle, preset);
        let paper = r.get("paper").unwrap();
        let t3 = paper.params.iter().find(|p| p.key == "t3_n").unwrap();
        assert_eq!(t3.default, ParamValue::Number(300.0));
    }

    #[test]
    fn a_broken_rule_names_the_controller_key() {
        let r = Registry::bundled();
        let mut params = Params::new();
        params.set("t2_n", ParamValue::Number(400.0));
        match r.build("basic", &params, GEOMETRY) {
            Err(ControlError::Parameter(e)) => {
                assert_eq!((e.field.as_str(), e.value), ("t2_n", 400.0));
            }
            other => panic!("{other:?}"),
        }
        let mut params = Params::new();
        params.set("steering_lead_min_angle_deg", ParamValue::Number(-2.0));
        match r.build("multichamber", &params, GEOMETRY) {
            Err(ControlError::Parameter(e)) => {
                assert_eq!(e.field, "steering_lead_min_angle_deg");
                assert!((e.value + 2.0).abs() < 1e-12, "{}", e.value);
            }
            other => panic!("{other:?}"),
        }
        let mut params = Params::new();
        params.set("kick_avoidance", ParamValue::Number(1.0));
        assert!(matches!(
            r.build("paper", &params, GEOMETRY),
            Err(ControlError::ParameterType {
                parameter: "kick_avoidance",
                ..
            })
        ));
    }

    #[test]
    fn unknown_keys_and_names_are_refused() {
        let r = Registry::bundled();
        let mut params = Params::new();
        params.set("t9_n", ParamValue::Number(1.0));
        let e = r.check_keys(&params).unwrap_err();
        assert!(e.to_string().contains("`t9_n`"), "{e}");
        assert!(e.to_string().contains("t1_n"), "{e}");
        let e = r.build("fast", &Params::new(), GEOMETRY).unwrap_err();
        assert!(
            e.to_string()
                .contains("soft, hard, basic, paper, multichamber")
        );
        assert_eq!(r.require("paper").map(|i| i.name), Ok("paper"));
        assert_eq!(
            r.require("fast").unwrap_err().to_string(),
            "no valve strategy is called `fast` (there are: soft, hard, basic, paper, multichamber)"
        );
        let mut r2 = Registry::bundled();
        assert!(r2.register(Basic).is_err());
    }
}
