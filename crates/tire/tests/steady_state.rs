//! Steady-state Magic Formula characteristics of the bundled 205/60R15 set against the
//! values quoted with Pacejka's Table A3.1 (zero camber, μ = 1).

use airride_tire::{MagicFormulaParams, steady_state_forces};

fn mf() -> MagicFormulaParams {
    MagicFormulaParams::pacejka_205_60r15()
}

fn fx(slip_ratio: f64, slip_angle_rad: f64, load_n: f64) -> f64 {
    steady_state_forces(&mf(), slip_ratio, slip_angle_rad, load_n, 0.0, 1.0).fx_n
}

fn fy(slip_ratio: f64, slip_angle_rad: f64, load_n: f64) -> f64 {
    steady_state_forces(&mf(), slip_ratio, slip_angle_rad, load_n, 0.0, 1.0).fy_n
}

fn assert_rel(actual: f64, expected: f64, tolerance: f64, what: &str) {
    let error = (actual - expected).abs() / expected.abs();
    assert!(
        error <= tolerance,
        "{what}: {actual} vs {expected} (relative error {error:.4} > {tolerance})"
    );
}

/// dFy/dα at α = 0, κ = 0 by central finite difference with h = 1e-5 rad. The truncation
/// error is O(h²) ≈ 1e-10 relative and the shifts SHy = 0.003 (B·SHy ≈ 0.03) reduce the
/// slope by < 0.1 %, so 2 % covers the rounding of the quoted values (3 significant digits).
#[test]
fn cornering_stiffness_at_three_loads() {
    let h = 1e-5;
    for (load_n, expected_n_per_rad) in [(3000.0, 37.5e3), (4000.0, 46.0e3), (5000.0, 52.2e3)] {
        let slope = (fy(0.0, h, load_n) - fy(0.0, -h, load_n)) / (2.0 * h);
        // ISO convention: positive slip angle gives a negative side force.
        assert!(slope < 0.0);
        assert_rel(-slope, expected_n_per_rad, 0.02, "cornering stiffness");
    }
}

/// dFx/dκ at κ = 0, α = 0 by central difference (h = 1e-5): PKX1 · Fz = 86.04 kN at the
/// nominal load, with the shift SHx = −0.002 changing it by < 0.1 %.
#[test]
fn longitudinal_slip_stiffness_at_nominal_load() {
    let h = 1e-5;
    let slope = (fx(h, 0.0, 4000.0) - fx(-h, 0.0, 4000.0)) / (2.0 * h);
    assert_rel(slope, 86.0e3, 0.02, "longitudinal slip stiffness");
}

/// Peak friction as half the peak-to-peak force of a slip sweep divided by the load. The
/// half peak-to-peak removes the vertical shift SVy (0.045 Fz with this set, which makes
/// the two signed peaks 1.035 and 0.945), leaving |D| / Fz = |μ|.
fn peak_friction(load_n: f64) -> (f64, f64) {
    let (mut fx_max, mut fx_min) = (f64::MIN, f64::MAX);
    let (mut fy_max, mut fy_min) = (f64::MIN, f64::MAX);
    // κ in [−1, 1] and α in [−35°, 35°], both in 4001 points: the peaks lie near κ ≈ 0.15
    // and α ≈ 14°, and the grid spacing (5e-4, 0.0175°) is fine enough for 1e-5 accuracy.
    for i in -2000..=2000 {
        let s = f64::from(i) / 2000.0;
        let x = fx(s, 0.0, load_n);
        let y = fy(0.0, s * 35f64.to_radians(), load_n);
        fx_max = fx_max.max(x);
        fx_min = fx_min.min(x);
        fy_max = fy_max.max(y);
        fy_min = fy_min.min(y);
    }
    (
        (fx_max - fx_min) / (2.0 * load_n),
        (fy_max - fy_min) / (2.0 * load_n),
    )
}

#[test]
fn peak_friction_at_nominal_load() {
    let (mu_x, mu_y) = peak_friction(4000.0);
    assert_rel(mu_x, 1.21, 0.02, "peak μx");
    assert_rel(mu_y, 0.99, 0.02, "peak μy");
}

/// PDX2 < 0 and PDY2 > 0 (with PDY1 < 0) make |μ| fall with load:
/// μx = 1.21 − 0.037 dfz, |μy| = 0.99 − 0.145 dfz, dfz = ±0.25 at 5 / 3 kN.
#[test]
fn peak_friction_falls_with_load() {
    let (mu_x_3, mu_y_3) = peak_friction(3000.0);
    let (mu_x_4, mu_y_4) = peak_friction(4000.0);
    let (mu_x_5, mu_y_5) = peak_friction(5000.0);
    assert!(mu_x_3 > mu_x_4 && mu_x_4 > mu_x_5);
    assert!(mu_y_3 > mu_y_4 && mu_y_4 > mu_y_5);
    assert_rel(mu_x_3, 1.21 + 0.037 * 0.25, 1e-3, "μx at 3 kN");
    assert_rel(mu_x_5, 1.21 - 0.037 * 0.25, 1e-3, "μx at 5 kN");
    assert_rel(mu_y_3, 0.99 + 0.145 * 0.25, 1e-3, "|μy| at 3 kN");
    assert_rel(mu_y_5, 0.99 - 0.145 * 0.25, 1e-3, "|μy| at 5 kN");
}

/// Fy(α) is odd up to the set's offsets. The shifts move the curve by SHy horizontally
/// and SVy vertically, so |Fy(α) + Fy(−α)| ≤ 2 (|SVy| + |Kyα SHy|): at the nominal load
/// SVy = PVY1 Fz = 180 N and Kyα SHy = 46.0 kN · 0.003 = 138 N, bound 636 N. (The
/// curvature asymmetry PEY3 only acts once the force is near saturation, where the
/// horizontal shift no longer matters, so it stays inside the same bound.)
#[test]
fn lateral_force_is_odd_up_to_the_shifts() {
    let load_n = 4000.0;
    let bound = 2.0 * (0.045 * load_n + 46.0e3 * 0.003);
    for deg in [
        0.25, 0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 12.0, 15.0, 20.0, 30.0, 60.0, 89.0,
    ] {
        let alpha = f64::to_radians(deg);
        let (positive, negative) = (fy(0.0, alpha, load_n), fy(0.0, -alpha, load_n));
        assert!(positive < 0.0 && negative > 0.0, "α = {deg}°");
        let asymmetry = (positive + negative).abs();
        assert!(
            asymmetry <= bound,
            "α = {deg}°: |Fy(α) + Fy(−α)| = {asymmetry} > {bound}"
        );
    }
    // With the offsets removed the curve is exactly odd.
    let mut symmetric = mf();
    let lat = &mut symmetric.lateral;
    (lat.phy1, lat.phy2, lat.pvy1, lat.pvy2, lat.pey3) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for deg in [0.5, 4.0, 15.0, 60.0] {
        let alpha = f64::to_radians(deg);
        let p = steady_state_forces(&symmetric, 0.0, alpha, load_n, 0.0, 1.0).fy_n;
        let n = steady_state_forces(&symmetric, 0.0, -alpha, load_n, 0.0, 1.0).fy_n;
        assert!((p + n).abs() <= 1e-12 * p.abs(), "α = {deg}°: {p} vs {n}");
    }
}

/// Combined slip: braking reduces the side force and side slip reduces the braking force.
/// Measured with this set: Fy(4°) = −2696 N pure, −2385 N at κ = −0.1 (Gyκ ≈ 0.86 and the
/// κ-induced SVyκ ≈ −79 N); Fx(κ = −0.1) = −4681 N pure, −3799 N at 4° (Gxα ≈ 0.81).
#[test]
fn combined_slip_reduces_both_forces() {
    let alpha = 4f64.to_radians();
    let fy_pure = fy(0.0, alpha, 4000.0);
    let fy_braking = fy(-0.1, alpha, 4000.0);
    assert!(fy_braking.abs() < fy_pure.abs());
    assert_rel(fy_pure, -2696.0, 0.01, "pure Fy at 4°");
    assert_rel(fy_braking, -2385.0, 0.01, "Fy at 4°, κ = −0.1");

    let fx_pure = fx(-0.1, 0.0, 4000.0);
    let fx_cornering = fx(-0.1, alpha, 4000.0);
    assert!(fx_cornering.abs() < fx_pure.abs());
    assert_rel(fx_pure, -4681.0, 0.01, "pure Fx at κ = −0.1");
    assert_rel(fx_cornering, -3799.0, 0.01, "Fx at κ = −0.1, 4°");

    // The resultant stays inside the friction ellipse scaled by the peaks (with margin for
    // the shifts).
    let ratio = (fx_cornering / (1.21 * 4000.0)).hypot(fy_braking / (0.99 * 4000.0));
    assert!(ratio < 1.05, "combined force ratio {ratio}");
}

/// Drive slip pushes forward, brake slip backward; the curve passes through ≈ 0 at the
/// shift SHx = −0.002 (Fx(0) = Kx SHx ≈ −172 N).
#[test]
fn longitudinal_force_signs() {
    assert!(fx(0.05, 0.0, 4000.0) > 3000.0);
    assert!(fx(-0.05, 0.0, 4000.0) < -3000.0);
    assert_rel(fx(0.0, 0.0, 4000.0), -172.0, 0.01, "free-rolling Fx");
}

/// Camber thrust: positive camber (top leaning right, −y) pushes to the right. With this
/// set at α = 0 it is carried by the vertical shift: dSVy/dγ = PVY3 Fz = −2128 N/rad.
#[test]
fn camber_thrust() {
    let mf = mf();
    let at = |gamma: f64| steady_state_forces(&mf, 0.0, 0.0, 4000.0, gamma, 1.0).fy_n;
    let h = 1e-5;
    let slope = (at(h) - at(-h)) / (2.0 * h);
    assert_rel(slope, -0.532 * 4000.0, 0.01, "camber stiffness");
}

/// Road friction scales the peak force (and hence the sliding force) proportionally.
#[test]
fn road_friction_scales_peak_force() {
    let mf = mf();
    let peak = |mu: f64| {
        (0..=1000)
            .map(|i| steady_state_forces(&mf, f64::from(i) * 1e-3, 0.0, 4000.0, 0.0, mu).fx_n)
            .fold(f64::MIN, f64::max)
    };
    let (dry, wet) = (peak(1.0), peak(0.5));
    // SVx = 0 for this set, so the ratio is exact up to the sweep resolution.
    assert_rel(wet / dry, 0.5, 0.01, "peak force ratio at μ = 0.5");
}
