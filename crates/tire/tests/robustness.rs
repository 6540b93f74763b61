//! Finite outputs for every finite input: standstill, zero load, huge slip, no pull.

use std::f64::consts::FRAC_PI_2;

use airride_tire::{
    ContactInput, MagicFormulaParams, TireForces, TireParams, TireState, radial_load_n,
    steady_state_forces, step,
};

fn assert_finite(forces: &TireForces, state: &TireState, context: &str) {
    for (name, value) in [
        ("fx", forces.fx_n),
        ("fy", forces.fy_n),
        ("fz", forces.fz_n),
        ("my", forces.rolling_resistance_moment_nm),
        ("slip ratio", forces.slip_ratio),
        ("slip angle", forces.slip_angle_rad),
        ("u", state.longitudinal_deflection_m),
        ("v", state.lateral_deflection_m),
    ] {
        assert!(value.is_finite(), "{context}: {name} = {value}");
    }
}

#[test]
fn steady_state_is_finite_at_extremes() {
    let mf = MagicFormulaParams::default();
    let slips = [0.0, 1e-12, -1.0, 1.0, 1e6, -1e6, 1e300, -1e300];
    let angles = [0.0, 0.1, -0.1, FRAC_PI_2, -FRAC_PI_2, 3.0, -3.0, 1e300];
    let loads = [0.0, -100.0, 1e-9, 1.0, 4000.0, 12_000.0, 1e6];
    let cambers = [0.0, 0.1, -0.1, FRAC_PI_2, -FRAC_PI_2];
    let frictions = [0.0, 0.1, 1.0, 3.0, -1.0];
    for &k in &slips {
        for &a in &angles {
            for &fz in &loads {
                for &g in &cambers {
                    for &mu in &frictions {
                        let f = steady_state_forces(&mf, k, a, fz, g, mu);
                        assert!(
                            f.fx_n.is_finite() && f.fy_n.is_finite(),
                            "κ {k}, α {a}, Fz {fz}, γ {g}, μ {mu}: {f:?}"
                        );
                        if fz <= 0.0 || mu <= 0.0 {
                            assert_eq!((f.fx_n, f.fy_n), (0.0, 0.0));
                        }
                    }
                }
            }
        }
    }
}

/// Sliding force at huge slip stays below the peak and on the right side.
#[test]
fn huge_slip_saturates() {
    let mf = MagicFormulaParams::default();
    let drive = steady_state_forces(&mf, 1e6, 0.0, 4000.0, 0.0, 1.0);
    let brake = steady_state_forces(&mf, -1e6, 0.0, 4000.0, 0.0, 1.0);
    // Dx sin(Cx π/2) = 4840 · sin(1.685 · π/2) = 2298 N.
    assert!((drive.fx_n - 2298.3).abs() < 1.0, "{drive:?}");
    assert!((brake.fx_n + 2298.3).abs() < 1.0, "{brake:?}");
    let left = steady_state_forces(&mf, 0.0, FRAC_PI_2, 4000.0, 0.0, 1.0);
    let right = steady_state_forces(&mf, 0.0, -FRAC_PI_2, 4000.0, 0.0, 1.0);
    // |Dy| sin(Cy π/2) ∓ SVy = 3960 · 0.954 ∓ 180 N.
    assert!((left.fy_n + 3599.4).abs() < 1.0, "{left:?}");
    assert!((right.fy_n - 3959.4).abs() < 1.0, "{right:?}");
}

#[test]
fn step_is_finite_at_extremes() {
    let params = TireParams::default();
    let velocities = [0.0, 1e-300, 1e-9, 0.3, -0.3, 1.0, 30.0, -30.0, 1e4];
    let spins = [0.0, 1.0, -1.0, 100.0, 1e6, -1e6];
    let penetrations = [-0.1, 0.0, 1e-12, 0.016, 0.1, 1.0];
    let rates = [0.0, -100.0, 100.0];
    let dts = [0.0, -1.0, 1e-6, 1e-3, 1.0, 1e6];
    for &vx in &velocities {
        for &vy in &velocities {
            for &spin in &spins {
                for &delta in &penetrations {
                    for &rate in &rates {
                        let mut state = TireState::default();
                        let input = ContactInput {
                            longitudinal_velocity_mps: vx,
                            lateral_velocity_mps: vy,
                            spin_rate_radps: spin,
                            penetration_m: delta,
                            penetration_rate_mps: rate,
                            camber_rad: 0.05,
                            road_friction: 1.0,
                        };
                        for &dt in &dts {
                            let forces = step(&params, &mut state, &input, dt);
                            let context = format!("{input:?}, dt {dt}");
                            assert_finite(&forces, &state, &context);
                            assert!(forces.fz_n >= 0.0, "{context}");
                            if delta <= 0.0 {
                                assert_eq!(forces, TireForces::default(), "{context}");
                            }
                        }
                    }
                }
            }
        }
    }
}

/// A wheel spinning at standstill for a long time (burnout): the deflection grows while it
/// slides but everything stays finite and the force stays at the sliding level.
#[test]
fn long_burnout_at_standstill() {
    let params = TireParams::default();
    let mut state = TireState::default();
    let input = ContactInput {
        spin_rate_radps: 200.0,
        penetration_m: 0.016,
        ..ContactInput::default()
    };
    let mut forces = Default::default();
    for _ in 0..100_000 {
        forces = step(&params, &mut state, &input, 1e-3);
    }
    assert_finite(&forces, &state, "burnout");
    assert!(
        forces.fx_n > 0.0 && forces.fx_n < 1.21 * 4000.0,
        "{forces:?}"
    );
}

/// Negative penetration: exactly zero load, no pull; the damper never pulls either.
#[test]
fn no_pull_from_the_road() {
    let params = TireParams::default();
    assert_eq!(radial_load_n(&params, -0.001, -50.0), 0.0);
    assert_eq!(radial_load_n(&params, -0.001, 50.0), 0.0);
    assert_eq!(radial_load_n(&params, 0.002, -5.0), 0.0);
    let mut state = TireState::default();
    let forces = step(
        &params,
        &mut state,
        &ContactInput {
            longitudinal_velocity_mps: 20.0,
            penetration_m: -0.001,
            penetration_rate_mps: -3.0,
            ..ContactInput::default()
        },
        1e-3,
    );
    assert_eq!(forces, TireForces::default());
}
