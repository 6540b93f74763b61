//! The scenario's `[limits]` table: the physical sanity limits a run is held to.
//!
//! A run that leaves them has stopped describing a car on a road (it rolled over, a wheel spins
//! far faster than the road allows, the body is hit by a crash-test acceleration, the car is a
//! thousand kilometres away): it fails with the quantity, its value and the limit instead of
//! reporting nonsense as success. Each limit can be moved here, or lifted by name with
//! `allow = ["rollover", ...]` (the command line's `--allow NAME` does the same); a limit of
//! `inf` is lifted too.

use serde::Deserialize;

use crate::error::Checker;

/// Default roll and pitch limit [deg]: past the sedan's static tipping angle
/// (atan(T / 2H) ≈ 55° for its 1.6 m track and 0.56 m CoG height) the car is rolling over.
pub const DEFAULT_MAX_ANGLE_DEG: f64 = 60.0;
/// Default limit of the sprung CoG's acceleration [g] (gravity not included): a 50 km/h barrier
/// crash peaks at 30–60 g; on a road, with tires, springs and end stops, the body sees a few g.
pub const DEFAULT_MAX_BODY_ACCEL_G: f64 = 50.0;
/// Default limit of |x|, |y| and |z| of the CoG [m]: 1000 km, more than twice the longest
/// drive a scenario allows (3600 s at 400 km/h); f64 positions there still resolve 0.1 nm.
pub const DEFAULT_MAX_POSITION_M: f64 = 1e6;
/// Default `k` of the wheel-spin rule |ω|·r ≤ k·|v| + v₀: the tire surface may run at three
/// times the road speed (slip ratio 2, ten times past the Magic Formula's force peak).
pub const DEFAULT_WHEEL_SPIN_SPEED_RATIO: f64 = 3.0;
/// Default `v₀` of the wheel-spin rule [m/s]: 40 m/s (144 km/h) of tire surface speed at
/// standstill. The powertrain model has no gearbox and no rev limiter, so nothing but the tires
/// caps wheelspin; a real car's first gear caps it near 15–20 m/s. 40 m/s passes the sedan's
/// full-throttle launch on dry asphalt (its rear tires peak 31 m/s above 3·|v|, 0.6 s in) and
/// flags the same launch on a wet road (48 m/s at μ = 0.7), where the model's burnout has left
/// what a car with an engine can do.
pub const DEFAULT_WHEEL_SPIN_MARGIN_MPS: f64 = 40.0;

/// A limit lifted by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitName {
    /// `max_roll_deg` and `max_pitch_deg`.
    Rollover,
    /// `wheel_spin_speed_ratio` and `wheel_spin_margin_mps`.
    WheelSpin,
    /// `max_body_accel_g`.
    Acceleration,
    /// `max_position_m`.
    Position,
}

impl LimitName {
    /// Every name, in the order of the documentation.
    pub const ALL: [LimitName; 4] = [
        LimitName::Rollover,
        LimitName::WheelSpin,
        LimitName::Acceleration,
        LimitName::Position,
    ];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            LimitName::Rollover => "rollover",
            LimitName::WheelSpin => "wheel-spin",
            LimitName::Acceleration => "acceleration",
            LimitName::Position => "position",
        }
    }

    /// The `key=value` overrides that lift this limit (what `--allow NAME` applies): its fields
    /// set to `inf`, so that a scenario's own `allow` list is kept.
    pub fn lifting_overrides(self) -> &'static [(&'static str, &'static str)] {
        match self {
            LimitName::Rollover => &[
                ("limits.max_roll_deg", "inf"),
                ("limits.max_pitch_deg", "inf"),
            ],
            LimitName::WheelSpin => &[("limits.wheel_spin_margin_mps", "inf")],
            LimitName::Acceleration => &[("limits.max_body_accel_g", "inf")],
            LimitName::Position => &[("limits.max_position_m", "inf")],
        }
    }
}

/// The `[limits]` table. Every field is optional; `inf` lifts a limit.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitsSpec {
    /// Largest |roll| of the body [deg] (default 60: the car has rolled over).
    pub max_roll_deg: f64,
    /// Largest |pitch| of the body [deg] (default 60).
    pub max_pitch_deg: f64,
    /// Largest magnitude of the sprung CoG's acceleration, gravity not included [g]
    /// (default 50).
    pub max_body_accel_g: f64,
    /// Largest |x|, |y| or |z| of the CoG [m] (default 1e6); the start must lie within it.
    pub max_position_m: f64,
    /// `k` of the wheel-spin rule |ω|·r ≤ k·|v| + v₀, with r the tire's rolling radius under
    /// its static load and v the wheel centre's speed (default 3, at least 1).
    pub wheel_spin_speed_ratio: f64,
    /// `v₀` of the wheel-spin rule [m/s] (default 40): the spin allowed at standstill.
    pub wheel_spin_margin_mps: f64,
    /// Limits lifted by name: `rollover`, `wheel-spin`, `acceleration`, `position`.
    pub allow: Vec<LimitName>,
}

impl Default for LimitsSpec {
    fn default() -> Self {
        Self {
            max_roll_deg: DEFAULT_MAX_ANGLE_DEG,
            max_pitch_deg: DEFAULT_MAX_ANGLE_DEG,
            max_body_accel_g: DEFAULT_MAX_BODY_ACCEL_G,
            max_position_m: DEFAULT_MAX_POSITION_M,
            wheel_spin_speed_ratio: DEFAULT_WHEEL_SPIN_SPEED_RATIO,
            wheel_spin_margin_mps: DEFAULT_WHEEL_SPIN_MARGIN_MPS,
            allow: Vec::new(),
        }
    }
}

impl LimitsSpec {
    /// Whether `name` is lifted by the `allow` list.
    pub fn allows(&self, name: LimitName) -> bool {
        self.allow.contains(&name)
    }

    /// The position limit in force [m]: `max_position_m`, or infinity if `position` is allowed.
    pub fn effective_max_position_m(&self) -> f64 {
        if self.allows(LimitName::Position) {
            f64::INFINITY
        } else {
            self.max_position_m
        }
    }

    /// Checks every field: each limit a positive number (`inf` lifts it), the wheel-spin ratio
    /// at least 1 (a freely rolling wheel must pass), no name twice in `allow`.
    pub fn check(&self, c: &mut Checker<'_>) {
        let limit = |c: &mut Checker<'_>, field: &str, value: f64| {
            c.require(
                value > 0.0,
                format!("limits.{field}"),
                format!("= {value} must be > 0 (inf lifts the limit)"),
            );
        };
        limit(c, "max_roll_deg", self.max_roll_deg);
        limit(c, "max_pitch_deg", self.max_pitch_deg);
        limit(c, "max_body_accel_g", self.max_body_accel_g);
        limit(c, "max_position_m", self.max_position_m);
        limit(c, "wheel_spin_margin_mps", self.wheel_spin_margin_mps);
        c.require(
            self.wheel_spin_speed_ratio >= 1.0,
            "limits.wheel_spin_speed_ratio",
            format!(
                "= {} must be >= 1: a wheel rolling freely turns at the road speed (inf lifts \
                 the limit)",
                self.wheel_spin_speed_ratio
            ),
        );
        for (i, name) in self.allow.iter().enumerate() {
            c.require(
                !self.allow[..i].contains(name),
                format!("limits.allow[{i}]"),
                format!("= \"{}\" is already in the list", name.name()),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn problems(text: &str) -> Vec<String> {
        let spec: LimitsSpec = toml::from_str(text).expect("parses");
        let mut c = Checker::new(Path::new("s.toml"));
        spec.check(&mut c);
        c.into_problems().iter().map(ToString::to_string).collect()
    }

    #[test]
    fn an_empty_table_holds_the_defaults_and_passes() {
        let spec: LimitsSpec = toml::from_str("").expect("parses");
        assert_eq!(spec, LimitsSpec::default());
        assert_eq!(spec.max_roll_deg, 60.0);
        assert_eq!(spec.max_body_accel_g, 50.0);
        assert_eq!(spec.max_position_m, 1e6);
        assert!(problems("").is_empty());
    }

    #[test]
    fn infinity_lifts_a_limit_and_bad_values_name_the_field_and_rule() {
        assert!(problems("max_roll_deg = inf\nwheel_spin_speed_ratio = inf").is_empty());
        let p =
            problems("max_roll_deg = 0.0\nmax_body_accel_g = nan\nwheel_spin_speed_ratio = 0.5");
        assert_eq!(p.len(), 3, "{p:?}");
        assert!(
            p[0].contains("`limits.max_roll_deg` = 0 must be > 0"),
            "{p:?}"
        );
        assert!(
            p[1].contains("`limits.max_body_accel_g` = NaN must be > 0"),
            "{p:?}"
        );
        assert!(
            p[2].contains("`limits.wheel_spin_speed_ratio` = 0.5 must be >= 1"),
            "{p:?}"
        );
        let p = problems("allow = [\"rollover\", \"rollover\"]");
        assert_eq!(p.len(), 1, "{p:?}");
        assert!(p[0].contains("`limits.allow[1]`"), "{p:?}");
    }

    #[test]
    fn names_parse_in_kebab_case_and_unknown_ones_are_errors() {
        let spec: LimitsSpec =
            toml::from_str("allow = [\"wheel-spin\", \"position\"]").expect("parses");
        assert!(spec.allows(LimitName::WheelSpin) && spec.allows(LimitName::Position));
        assert!(!spec.allows(LimitName::Rollover));
        assert_eq!(spec.effective_max_position_m(), f64::INFINITY);
        for name in LimitName::ALL {
            let text = format!("allow = [\"{}\"]", name.name());
            let spec: LimitsSpec = toml::from_str(&text).expect("each name parses");
            assert_eq!(spec.allow, [name]);
        }
        let err = toml::from_str::<LimitsSpec>("allow = [\"flying\"]").unwrap_err();
        assert!(
            err.to_string().contains("unknown variant `flying`"),
            "{err}"
        );
        let err = toml::from_str::<LimitsSpec>("max_yaw_deg = 1.0").unwrap_err();
        assert!(
            err.to_string().contains("unknown field `max_yaw_deg`"),
            "{err}"
        );
    }
}
