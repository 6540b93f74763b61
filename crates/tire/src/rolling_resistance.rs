//! Rolling-resistance moment on the wheel's spin axis.

use crate::params::TireParams;
use crate::vertical::{effective_rolling_radius_m, loaded_radius_m};

/// Rolling-resistance moment about the wheel's spin axis (ISO +y, the axis about which
/// forward rolling is positive), N·m:
///
/// `My = −f_r · Fz · R_loaded · tanh(Ω Re / v_s)`
///
/// It opposes the rolling direction and fades smoothly through zero at standstill over
/// the smoothing speed `v_s` (`rolling_resistance_smoothing_speed_mps`).
pub fn rolling_resistance_moment_nm(
    params: &TireParams,
    load_n: f64,
    spin_rate_radps: f64,
    penetration_m: f64,
) -> f64 {
    let rolling_speed = spin_rate_radps * effective_rolling_radius_m(params, penetration_m);
    let direction = smooth_sign(rolling_speed / params.rolling_resistance_smoothing_speed_mps);
    -params.rolling_resistance_coefficient
        * load_n.max(0.0)
        * loaded_radius_m(params, penetration_m)
        * direction
}

/// tanh x. It is exactly ±1 in double precision for |x| > 19.1, which spares any library
/// call whenever the wheel rolls faster than ≈ 2 m/s with the default smoothing speed;
/// below, `tanh x = m / (m + 2)` with `m = e^(2x) − 1` costs one `exp_m1` (cheaper than
/// the library `tanh`) and keeps full relative accuracy near zero.
fn smooth_sign(x: f64) -> f64 {
    if x.abs() > 20.0 {
        x.signum()
    } else {
        let m = (2.0 * x).exp_m1();
        m / (m + 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_sign_is_tanh() {
        for i in -4000..=4000 {
            let x = f64::from(i) * 0.01;
            let reference = x.tanh();
            let error = (smooth_sign(x) - reference).abs();
            assert!(error <= 2.0 * f64::EPSILON * reference.abs(), "{x}");
        }
        for i in 1..=300 {
            let x = 10f64.powf(-f64::from(i) * 0.1);
            let error = (smooth_sign(x) - x.tanh()).abs();
            assert!(error <= 2.0 * f64::EPSILON * x, "{x}");
        }
        assert_eq!(smooth_sign(1e300), 1.0);
        assert_eq!(smooth_sign(-1e300), -1.0);
        assert_eq!(smooth_sign(0.0), 0.0);
    }

    #[test]
    fn opposes_rolling_and_vanishes_at_standstill() {
        let p = TireParams::default();
        let forward = rolling_resistance_moment_nm(&p, 4000.0, 60.0, 0.016);
        // 0.01 · 4000 N · 0.297 m = 11.88 N m, tanh saturated at 60 rad/s.
        assert!((forward + 11.88).abs() < 1e-9);
        assert!((rolling_resistance_moment_nm(&p, 4000.0, -60.0, 0.016) - 11.88).abs() < 1e-9);
        assert_eq!(rolling_resistance_moment_nm(&p, 4000.0, 0.0, 0.016), 0.0);
        assert_eq!(rolling_resistance_moment_nm(&p, 0.0, 60.0, 0.016), 0.0);
    }
}
