//! Radial carcass spring and damper, and the radii that follow from the deflection.

use crate::params::TireParams;

/// Vertical (radial) load, N: `k δ + c δ̇` while the tire penetrates the road (`δ > 0`),
/// held at or above zero so the tire never pulls on the road; zero once it leaves it.
///
/// * `penetration_m`: δ, radial overlap of the unloaded tire with the road, positive into
///   the road.
/// * `penetration_rate_mps`: dδ/dt, positive while compressing.
pub fn radial_load_n(params: &TireParams, penetration_m: f64, penetration_rate_mps: f64) -> f64 {
    if penetration_m > 0.0 {
        let load = params.vertical_stiffness_n_per_m * penetration_m
            + params.vertical_damping_n_s_per_m * penetration_rate_mps;
        // `max` also maps NaN to 0.
        load.max(0.0)
    } else {
        // Off the road (or NaN penetration).
        0.0
    }
}

/// Loaded radius `R0 − δ`, m, with δ taken in `[0, R0]`.
pub fn loaded_radius_m(params: &TireParams, penetration_m: f64) -> f64 {
    params.unloaded_radius_m - clamped_deflection(params, penetration_m)
}

/// Effective rolling radius `Re = R0 − δ / 3`, m, with δ taken in `[0, R0]`: the usual
/// approximation for a radial-ply tire, whose rolling radius lies about a third of the way
/// from the unloaded to the loaded radius. The slip velocity is `Vsx = Vx − Ω Re`.
pub fn effective_rolling_radius_m(params: &TireParams, penetration_m: f64) -> f64 {
    params.unloaded_radius_m - clamped_deflection(params, penetration_m) / 3.0
}

fn clamped_deflection(params: &TireParams, penetration_m: f64) -> f64 {
    // `max` first so NaN becomes 0.
    penetration_m.max(0.0).min(params.unloaded_radius_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spring_and_damper_never_pull() {
        let p = TireParams::default();
        // 250 kN/m · 16 mm = 4000 N; + 500 N s/m · 0.1 m/s = 50 N.
        assert!((radial_load_n(&p, 0.016, 0.0) - 4000.0).abs() < 1e-9);
        assert!((radial_load_n(&p, 0.016, 0.1) - 4050.0).abs() < 1e-9);
        // Fast rebound: the damper would pull; clamped.
        assert_eq!(radial_load_n(&p, 0.001, -10.0), 0.0);
        // Out of contact: exactly zero whatever the rate.
        assert_eq!(radial_load_n(&p, -0.01, 5.0), 0.0);
        assert_eq!(radial_load_n(&p, 0.0, 5.0), 0.0);
        assert_eq!(radial_load_n(&p, f64::NAN, 5.0), 0.0);
    }

    #[test]
    fn radii() {
        let p = TireParams::default();
        assert!((loaded_radius_m(&p, 0.03) - 0.283).abs() < 1e-12);
        assert!((effective_rolling_radius_m(&p, 0.03) - 0.303).abs() < 1e-12);
        assert_eq!(loaded_radius_m(&p, -1.0), 0.313);
        assert_eq!(loaded_radius_m(&p, 10.0), 0.0);
    }
}
