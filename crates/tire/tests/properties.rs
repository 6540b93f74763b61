//! Properties of the tire for any slip, camber and load (proptest, fixed seed).
//!
//! The friction bound. The Magic Formula's peak factor is D = μ·Fz with
//! μx = (pDx1 + pDx2·dfz)(1 − pDx3·γ²) and μy = |pDy1 + pDy2·dfz|(1 − pDy3·γ²), times the
//! road's friction; the forces can pass it only by the terms that sit outside D by
//! construction: the side force's vertical shift SVy (ply steer, camber thrust; scaled by the
//! degressive λ'μ, not by μ) and the slip-ratio-induced side force, at most |DVyκ|. So
//!
//!   |F_xy| ≤ c · μ_peak · Fz + |SVy| + |DVyκ|,   μ_peak = max(μx, μy) · μ_road,
//!
//! with c = 1.01 on the set's own surface (μ_road = 1; 1 % for the combined-slip weighting
//! normalisers G0 ≈ 0.996 and rounding; the densest scan found c = 0.990). On other surfaces the
//! weightings Gxα, Gyκ are functions of slip alone, not of the friction level, while the slips at
//! which the forces saturate scale with μ: on a slippery road both forces saturate before either
//! weighting cuts in, and the resultant passes the friction circle. A scan of this set over
//! μ_road in [0.05, 3] found c up to 1.17 (at μ_road = 0.3); the combined-slip peak factor
//! allowed there is 1.25.

use std::f64::consts::FRAC_PI_2;

use airride_tire::{
    ContactInput, MagicFormulaParams, TireParams, TireState, radial_load_n, steady_state_forces,
    step,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x7173_0001),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Camber range of a road wheel, rolled body included: ±0.1 rad (5.7°).
const MAX_CAMBER_RAD: f64 = 0.1;

/// The bound above, for the set `mf` at `load_n`, camber `camber_rad` and road friction `mu`.
fn friction_bound_n(mf: &MagicFormulaParams, load_n: f64, camber_rad: f64, mu: f64, c: f64) -> f64 {
    let (lon, lat) = (&mf.longitudinal, &mf.lateral);
    // Above the trusted load range the characteristic is frozen and the forces scale with Fz.
    let fz = load_n.min(mf.max_load_n);
    let scale = load_n / fz;
    let dfz = (fz - mf.nominal_load_n) / mf.nominal_load_n;
    let g = camber_rad.sin();
    let mu_x = ((lon.pdx1 + lon.pdx2 * dfz) * (1.0 - lon.pdx3 * g * g)).abs() * mu;
    let mu_y = ((lat.pdy1 + lat.pdy2 * dfz) * (1.0 - lat.pdy3 * g * g)).abs() * mu;
    let degressive = 10.0 * mu / (1.0 + 9.0 * mu);
    let svy = fz * ((lat.pvy1 + lat.pvy2 * dfz) + (lat.pvy3 + lat.pvy4 * dfz) * g) * degressive;
    let dvyk = mu_y * fz * (lat.rvy1 + lat.rvy2 * dfz + lat.rvy3 * g);
    scale * (c * mu_x.max(mu_y) * fz + svy.abs() + dvyk.abs())
}

/// Slip ratios: mostly the working range, sometimes locked, spinning or absurd.
fn slip_ratio() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1.0..1.0_f64,
        1 => -1.0..50.0_f64,
        1 => prop_oneof![Just(-1.0), Just(0.0), Just(1e6), Just(-1e6)],
    ]
}

fn slip_angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -0.3..0.3_f64,
        1 => -FRAC_PI_2..=FRAC_PI_2,
    ]
}

fn load(mf: &MagicFormulaParams) -> impl Strategy<Value = f64> {
    let max = 3.0 * mf.nominal_load_n;
    prop_oneof![
        4 => 1.0..=max,
        1 => prop_oneof![Just(1e-9), Just(1e-3), Just(max)],
    ]
}

proptest! {
    #![proptest_config(config(4096))]

    /// On the set's own surface: inside the friction circle, up to the shifts and 1 %.
    #[test]
    fn steady_state_forces_are_finite_and_within_the_friction_circle(
        kappa in slip_ratio(),
        alpha in slip_angle(),
        fz in load(&MagicFormulaParams::default()),
        gamma in -MAX_CAMBER_RAD..=MAX_CAMBER_RAD,
    ) {
        let mf = MagicFormulaParams::default();
        let f = steady_state_forces(&mf, kappa, alpha, fz, gamma, 1.0);
        prop_assert!(f.fx_n.is_finite() && f.fy_n.is_finite(), "{f:?}");
        let resultant = f.fx_n.hypot(f.fy_n);
        let bound = friction_bound_n(&mf, fz, gamma, 1.0, 1.01);
        prop_assert!(
            resultant <= bound,
            "|F| = {resultant} N > {bound} N at κ {kappa}, α {alpha}, Fz {fz}, γ {gamma}"
        );
    }

    /// On any road: within the combined-slip peak factor 1.25 of the friction circle (see
    /// the module documentation), and never pulling where there is no friction.
    #[test]
    fn steady_state_forces_stay_within_the_combined_slip_peak_on_any_road(
        kappa in slip_ratio(),
        alpha in slip_angle(),
        fz in load(&MagicFormulaParams::default()),
        gamma in -MAX_CAMBER_RAD..=MAX_CAMBER_RAD,
        mu in prop_oneof![0.05..3.0_f64, Just(0.0)],
    ) {
        let mf = MagicFormulaParams::default();
        let f = steady_state_forces(&mf, kappa, alpha, fz, gamma, mu);
        prop_assert!(f.fx_n.is_finite() && f.fy_n.is_finite(), "{f:?}");
        let resultant = f.fx_n.hypot(f.fy_n);
        if mu == 0.0 {
            // Only the shifts remain (they scale with λ'μ, which is 0 at μ = 0).
            prop_assert!(resultant <= 1e-6, "|F| = {resultant} N on a frictionless road");
        } else {
            let bound = friction_bound_n(&mf, fz, gamma, mu, 1.25);
            prop_assert!(
                resultant <= bound,
                "|F| = {resultant} N > {bound} N at κ {kappa}, α {alpha}, Fz {fz}, γ {gamma}, μ {mu}"
            );
        }
    }

    /// The transient tire through random contact histories (speeds, spins, penetrations, steps):
    /// finite forces and deflections, a load that never pulls, and the same friction bound at
    /// the load it computed.
    #[test]
    fn transient_forces_stay_finite_and_within_the_friction_circle(
        steps in prop::collection::vec(
            (
                -60.0..60.0_f64,
                -10.0..10.0_f64,
                -400.0..400.0_f64,
                -0.01..0.045_f64,
                -2.0..2.0_f64,
                -MAX_CAMBER_RAD..=MAX_CAMBER_RAD,
                prop_oneof![1e-5..5e-3_f64, Just(1e-3)],
            ),
            1..200,
        ),
    ) {
        let params = TireParams::default();
        let mf = &params.magic_formula;
        let mut state = TireState::default();
        for (i, &(vx, vy, spin, pen, pen_rate, gamma, dt)) in steps.iter().enumerate() {
            let input = ContactInput {
                longitudinal_velocity_mps: vx,
                lateral_velocity_mps: vy,
                spin_rate_radps: spin,
                penetration_m: pen,
                penetration_rate_mps: pen_rate,
                camber_rad: gamma,
                road_friction: 1.0,
            };
            let f = step(&params, &mut state, &input, dt);
            for (name, v) in [
                ("fx", f.fx_n),
                ("fy", f.fy_n),
                ("fz", f.fz_n),
                ("my", f.rolling_resistance_moment_nm),
                ("u", state.longitudinal_deflection_m),
                ("v", state.lateral_deflection_m),
            ] {
                prop_assert!(v.is_finite(), "step {i}: {name} = {v}");
            }
            prop_assert!(f.fz_n >= 0.0, "step {i}: the tire pulls ({} N)", f.fz_n);
            prop_assert_eq!(f.fz_n, radial_load_n(&params, pen, pen_rate));
            if f.fz_n > 0.0 {
                let resultant = f.fx_n.hypot(f.fy_n);
                let bound = friction_bound_n(mf, f.fz_n, gamma, 1.0, 1.01);
                prop_assert!(
                    resultant <= bound,
                    "step {i}: |F| = {resultant} N > {bound} N at Fz {}",
                    f.fz_n
                );
            } else {
                prop_assert_eq!((f.fx_n, f.fy_n), (0.0, 0.0));
            }
        }
    }
}

/// The bound is not slack: μ_peak·Fz is the pure-slip peak the set really reaches (the
/// longitudinal peak at zero camber, to 0.5 %), so a force 2 % past the friction circle plus the
/// shifts breaks the properties above.
#[test]
fn the_peak_of_the_bound_is_the_pure_slip_peak() {
    let mf = MagicFormulaParams::default();
    for fz in [1000.0, 4000.0, 12_000.0] {
        let peak_term =
            friction_bound_n(&mf, fz, 0.0, 1.0, 1.0) - friction_bound_n(&mf, fz, 0.0, 1.0, 0.0);
        let peak_fx = (0..4000)
            .map(|i| steady_state_forces(&mf, i as f64 * 1e-4, 0.0, fz, 0.0, 1.0).fx_n)
            .fold(0.0_f64, f64::max);
        let reached = peak_fx / peak_term;
        assert!(
            (0.995..=1.0 + 1e-12).contains(&reached),
            "Fz {fz}: the longitudinal peak {peak_fx:.1} N is {reached:.4} of μ_peak·Fz = {peak_term:.1} N"
        );
    }
}
