//! The air spring's design table, row by row: `docs/model/air-spring.md`, section "The design
//! table" (row 11, mass conservation, is in `invariants.rs`).
//!
//! Parameters: the paper's Table I, W = 525 kg · 9.81 m/s² per corner, 8 mm port, Cd = 0.7.
//! Where the table states a tolerance it is used; otherwise 1e-4 relative, as the table says. The
//! expected values are also recomputed here from the closed-form maps (independent of the
//! crate's mass-based implementation) and the two are checked against each other.

use airride_spring::{AirSpring, AirSpringParams, AirSpringState, FlowRegime, ValveFlow};

const G: f64 = 9.81;
const CORNER_LOAD_N: f64 = 525.0 * G;
const P_ATM: f64 = 101_325.0;
const AREA: f64 = 0.0133;
const VM0: f64 = 1.40e-3;
const VA: f64 = 1.53e-3;
const N: f64 = 1.4;
const MM: f64 = 1e-3;

fn spring(flow: ValveFlow) -> AirSpring {
    let mut params = AirSpringParams::default();
    params.valve.flow = flow;
    AirSpring::new(params, CORNER_LOAD_N).expect("paper parameters are valid")
}

fn p0() -> f64 {
    CORNER_LOAD_N / AREA + P_ATM
}

/// Closed-form soft map (`docs/model/air-spring.md`, section "Elastic maps").
fn soft_map_n(z: f64) -> f64 {
    AREA * (p0() * ((VM0 + VA) / (VM0 + VA - AREA * z)).powf(N) - P_ATM)
}

/// Closed-form hard map, valve closed at z_c after being open (`docs/model/air-spring.md`,
/// section "Elastic maps").
fn hard_map_n(z: f64, z_c: f64) -> f64 {
    let p_soft_at_close = p0() * ((VM0 + VA) / (VM0 + VA - AREA * z_c)).powf(N);
    AREA * (p_soft_at_close * ((VM0 - AREA * z_c) / (VM0 - AREA * z)).powf(N) - P_ATM)
}

fn assert_rel(actual: f64, expected: f64, rel: f64, what: &str) {
    let err = ((actual - expected) / expected).abs();
    assert!(
        err <= rel,
        "{what}: {actual} vs {expected} (relative error {err:.2e} > {rel:.0e})"
    );
}

fn assert_abs(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: {actual} vs {expected} (|error| {} > {tol})",
        (actual - expected).abs()
    );
}

/// The spring closed at 0 mm after sitting there open, then moved to `z`.
fn closed_at_zero(s: &AirSpring) -> AirSpringState {
    let mut state = s.static_state(true);
    s.step(&mut state, 0.0, false, 1e-3);
    state
}

#[test]
fn row_01_static_pressure() {
    let s = spring(ValveFlow::Orifice);
    assert_rel(s.reference_pressure_pa(), 488_561.8, 1e-4, "p0 absolute");
    assert_rel(
        s.reference_pressure_pa() - P_ATM,
        387_236.8,
        1e-4,
        "p0 gauge",
    );
    assert_rel(s.reference_pressure_pa(), p0(), 1e-12, "p0 closed form");
}

#[test]
fn row_02_initial_masses() {
    let state = spring(ValveFlow::Orifice).static_state(true);
    assert_rel(state.main_mass_kg(), 8.1283e-3, 1e-4, "m_main");
    assert_rel(state.aux_mass_kg(), 8.8831e-3, 1e-4, "m_aux");
    assert_rel(state.total_mass_kg(), 17.0114e-3, 1e-4, "m_total");
}

#[test]
fn row_03_linear_stiffness_by_finite_difference() {
    let s = spring(ValveFlow::Instantaneous);
    let h = 0.01 * MM;
    let open = s.static_state(true);
    let closed = closed_at_zero(&s);
    let k_soft =
        (s.force_n(&open_at(&s, open, h), h) - s.force_n(&open_at(&s, open, -h), -h)) / (2.0 * h);
    let k_hard = (s.force_n(&closed, h) - s.force_n(&closed, -h)) / (2.0 * h);
    assert_rel(k_hard, 86_421.7, 1e-3, "k_hard");
    assert_rel(k_soft, 41_293.6, 1e-3, "k_soft");
    // The closed-form helpers agree with the finite differences.
    assert_rel(s.hard_stiffness_n_per_m(), k_hard, 1e-6, "k_hard helper");
    assert_rel(s.soft_stiffness_n_per_m(), k_soft, 1e-6, "k_soft helper");
    assert_rel(
        s.stiffness_n_per_m(&closed, 0.0),
        k_hard,
        1e-6,
        "k_hard of state",
    );
    assert_rel(
        s.stiffness_n_per_m(&open, 0.0),
        k_soft,
        1e-6,
        "k_soft of state",
    );
}

/// The open spring, equalised at stroke `z` (instantaneous valve).
fn open_at(s: &AirSpring, mut state: AirSpringState, z: f64) -> AirSpringState {
    s.step(&mut state, z, true, 1e-3);
    state
}

#[test]
fn row_04_corner_frequencies() {
    let s = spring(ValveFlow::Orifice);
    let f = |k: f64| (k / 525.0).sqrt() / (2.0 * std::f64::consts::PI);
    assert_rel(f(s.hard_stiffness_n_per_m()), 2.0420, 1e-4, "f_hard");
    assert_rel(f(s.soft_stiffness_n_per_m()), 1.4115, 1e-4, "f_soft");
}

#[test]
fn row_05_hard_map() {
    let s = spring(ValveFlow::Orifice);
    let closed = closed_at_zero(&s);
    assert_abs(s.force_n(&closed, 20.0 * MM), 7379.9, 0.1, "F_hard(+20)");
    assert_abs(s.force_n(&closed, -20.0 * MM), 3745.8, 0.1, "F_hard(-20)");
    for z_mm in [-40.0, -20.0, 0.0, 10.0, 40.0] {
        let z = z_mm * MM;
        assert_rel(
            s.force_n(&closed, z),
            hard_map_n(z, 0.0),
            1e-12,
            "hard map, closed form",
        );
        assert_rel(
            s.hard_force_n(z, 0.0),
            hard_map_n(z, 0.0),
            1e-12,
            "hard map helper",
        );
    }
    // Pressures quoted beside the map table.
    assert_rel(
        s.main_pressure_pa(&closed, 20.0 * MM),
        656_206.0,
        1e-5,
        "p_hard(+20)",
    );
    assert_rel(
        s.main_pressure_pa(&closed, -20.0 * MM),
        382_960.0,
        1e-5,
        "p_hard(-20)",
    );
}

#[test]
fn row_06_soft_map() {
    let s = spring(ValveFlow::Instantaneous);
    let open = s.static_state(true);
    assert_abs(
        s.force_n(&open_at(&s, open, 20.0 * MM), 20.0 * MM),
        6076.4,
        0.1,
        "F_soft(+20)",
    );
    assert_abs(
        s.force_n(&open_at(&s, open, -20.0 * MM), -20.0 * MM),
        4405.9,
        0.1,
        "F_soft(-20)",
    );
    // The whole tabulated map (`docs/model/air-spring.md`, section "The design table"), to
    // 0.1 N.
    let table = [
        (-40.0, 2791.8, 3796.7),
        (-30.0, 3226.5, 4086.7),
        (-20.0, 3745.8, 4405.9),
        (-10.0, 4375.0, 4758.7),
        (0.0, 5150.2, 5150.2),
        (10.0, 6124.8, 5586.9),
        (20.0, 7379.9, 6076.4),
        (30.0, 9045.4, 6628.2),
        (40.0, 11341.2, 7254.3),
    ];
    for (z_mm, hard, soft) in table {
        let z = z_mm * MM;
        assert_abs(s.soft_force_n(z), soft, 0.1, "soft map table");
        assert_abs(s.hard_force_n(z, 0.0), hard, 0.1, "hard map table");
        assert_rel(
            s.soft_force_n(z),
            soft_map_n(z),
            1e-12,
            "soft map, closed form",
        );
    }
}

#[test]
fn row_07_progressive_in_compression_regressive_in_extension() {
    let s = spring(ValveFlow::Orifice);
    let rise = s.hard_force_n(20.0 * MM, 0.0) - CORNER_LOAD_N;
    let fall = s.hard_force_n(-20.0 * MM, 0.0) - CORNER_LOAD_N;
    assert_abs(rise, 2229.7, 0.1, "ΔF_hard(+20)");
    assert_abs(fall, -1404.5, 0.1, "ΔF_hard(-20)");
    assert!(rise.abs() > fall.abs());
}

#[test]
fn row_08_kick_at_opening_instantaneous() {
    let s = spring(ValveFlow::Instantaneous);
    let mut state = closed_at_zero(&s);
    let z = 20.0 * MM;
    s.step(&mut state, z, false, 1e-3);
    let before = s.force_n(&state, z);
    s.step(&mut state, z, true, 1e-3);
    let after = s.force_n(&state, z);
    assert_abs(before, 7379.9, 0.1, "F before opening");
    assert_abs(after, 6076.4, 0.1, "F after opening");
    assert_abs(after - before, -1303.5, 0.1, "kick");
    // The kick an opening would give, predicted before opening.
    let mut closed = closed_at_zero(&s);
    s.step(&mut closed, z, false, 1e-3);
    assert_abs(
        s.kick_if_opened_n(&closed, z),
        -1303.5,
        0.1,
        "predicted kick",
    );
    assert_rel(
        after - before,
        soft_map_n(z) - hard_map_n(z, 0.0),
        1e-9,
        "kick, closed form",
    );
}

#[test]
fn row_09_kick_extension_side() {
    let s = spring(ValveFlow::Instantaneous);
    let mut state = closed_at_zero(&s);
    let z = -20.0 * MM;
    let before = s.force_n(&state, z);
    s.step(&mut state, z, true, 1e-3);
    assert_abs(
        s.force_n(&state, z) - before,
        660.2,
        0.1,
        "kick in extension",
    );
}

#[test]
fn row_10_equalised_state_after_the_kick() {
    let s = spring(ValveFlow::Instantaneous);
    let mut state = closed_at_zero(&s);
    let z = 20.0 * MM;
    let moved = s.step(&mut state, z, true, 1e-3);
    assert_rel(s.main_pressure_pa(&state, z), 558_195.5, 1e-4, "p_main");
    assert_rel(s.aux_pressure_pa(&state), 558_195.5, 1e-4, "p_aux");
    assert_rel(state.main_mass_kg(), 7.2413e-3, 1e-4, "m_main");
    assert_rel(state.aux_mass_kg(), 9.7701e-3, 1e-4, "m_aux");
    assert_rel(moved, 0.8870e-3, 2e-4, "mass moved main → aux");
}

#[test]
fn row_12_no_jump_at_closing() {
    for flow in [ValveFlow::Instantaneous, ValveFlow::Orifice] {
        let s = spring(flow);
        let mut state = s.static_state(true);
        let z = 20.0 * MM;
        // Sit open at +20 mm long enough for the orifice to equalise.
        for _ in 0..200 {
            s.step(&mut state, z, true, 1e-3);
        }
        let before = s.force_n(&state, z);
        s.step(&mut state, z, false, 1e-3);
        let after = s.force_n(&state, z);
        assert_abs(before, 6076.4, 0.1, "F open at +20");
        assert_eq!(
            before, after,
            "closing must not change the force ({flow:?})"
        );
    }
}

#[test]
fn rows_13_14_shifted_equilibrium_after_closing() {
    let s = spring(ValveFlow::Instantaneous);
    for (z_c_mm, z_eq_mm) in [
        (20.0, 11.486),
        (-20.0, -9.574),
        (10.0, 5.470),
        (-7.565, -3.819),
    ] {
        let z_c = z_c_mm * MM;
        let mut state = s.static_state(true);
        s.step(&mut state, z_c, true, 1e-3);
        s.step(&mut state, z_c, false, 1e-3);
        let z_eq = s
            .stroke_at_force_m(&state, CORNER_LOAD_N)
            .expect("W is reachable");
        assert_abs(z_eq / MM, z_eq_mm, 0.01, "z_eq");
        // The closed form of `docs/model/air-spring.md`, section "Closing shift":
        // V_eq = V_m(z_c)(V_m0+V_a)/(V_m0+V_a−A z_c).
        let v_eq = (VM0 - AREA * z_c) * (VM0 + VA) / (VM0 + VA - AREA * z_c);
        assert_rel(z_eq, (VM0 - v_eq) / AREA, 1e-9, "z_eq closed form");
        assert_abs(s.force_n(&state, z_eq), CORNER_LOAD_N, 1e-6, "F(z_eq) = W");
    }
    let after_close_at_20 = s.closed_at(20.0 * MM);
    assert_abs(
        s.force_n(&after_close_at_20, 0.0),
        4179.7,
        0.1,
        "F_hard(0) closed at +20",
    );
    assert_abs(
        s.force_n(&after_close_at_20, 40.0 * MM),
        9446.0,
        0.1,
        "F_hard(+40) closed at +20",
    );
}

#[test]
fn row_15_kick_free_reopening_at_the_closing_stroke() {
    for flow in [ValveFlow::Instantaneous, ValveFlow::Orifice] {
        let s = spring(flow);
        let mut state = s.static_state(true);
        let z_c = 20.0 * MM;
        for _ in 0..200 {
            s.step(&mut state, z_c, true, 1e-3);
        }
        s.step(&mut state, z_c, false, 1e-3);
        for i in 0..=20 {
            s.step(&mut state, z_c + f64::from(i) * MM, false, 1e-3);
        }
        for i in (0..=20).rev() {
            s.step(&mut state, z_c + f64::from(i) * MM, false, 1e-3);
        }
        let before = s.force_n(&state, z_c);
        s.step(&mut state, z_c, true, 1e-3);
        assert_abs(
            s.force_n(&state, z_c) - before,
            0.0,
            0.1,
            "kick at the closing stroke",
        );
    }
}

/// Case 16: closed at 0, moved to +20 mm, opened through the 8 mm orifice with the stroke held.
/// Returns Δp = p_main − p_aux after every step.
fn orifice_transient(dt: f64, steps: usize) -> (AirSpring, Vec<f64>, AirSpringState) {
    let s = spring(ValveFlow::Orifice);
    let mut state = closed_at_zero(&s);
    let z = 20.0 * MM;
    let mut dp = Vec::with_capacity(steps);
    for _ in 0..steps {
        s.step(&mut state, z, true, dt);
        dp.push(s.main_pressure_pa(&state, z) - s.aux_pressure_pa(&state));
    }
    (s, dp, state)
}

fn first_time_below(dp: &[f64], fraction: f64, dt: f64) -> f64 {
    let threshold = fraction * 167_645.0;
    dp.iter()
        .position(|&d| d <= threshold)
        .map(|i| (i + 1) as f64 * dt)
        .expect("reached")
}

#[test]
fn row_16_finite_orifice_equalisation_time() {
    let dt = 1e-3;
    let (s, dp, state) = orifice_transient(dt, 200);
    let initial = {
        let closed = closed_at_zero(&s);
        s.main_pressure_pa(&closed, 20.0 * MM) - s.aux_pressure_pa(&closed)
    };
    assert_rel(initial, 167_645.0, 1e-4, "initial Δp");
    let t95 = first_time_below(&dp, 0.05, dt);
    let t99 = first_time_below(&dp, 0.01, dt);
    // The reference (RK4, 1 µs; `docs/model/air-spring.md`, section "The design table") gives
    // 28.0 / 32.2 ms; the table allows ±2 ms. Measured at 1 ms: 29 / 34 ms (the first-order
    // update lags the reference by about one step per 15 ms of transient).
    assert_abs(t95 * 1e3, 28.0, 2.0, "t95 [ms]");
    assert_abs(t99 * 1e3, 32.2, 2.0, "t99 [ms]");
    assert_abs(s.force_n(&state, 20.0 * MM), 6076.4, 0.1, "final force");
}

#[test]
fn row_16_fine_step_follows_the_reference_history() {
    // At 10 µs the implicit update converges to the RK4 reference history of
    // `docs/model/air-spring.md` (section "The design table"): within
    // 100 Pa (0.06 % of the initial Δp) at every tabulated instant; measured ≤ 20 Pa.
    let dt = 1e-5;
    let (_, dp, _) = orifice_transient(dt, 4000);
    let reference = [
        (1.0, 158_904.0),
        (5.0, 125_916.0),
        (10.0, 89_431.0),
        (15.0, 58_672.0),
        (20.0, 34_059.0),
        (25.0, 15_933.0),
        (30.0, 4_549.0),
    ];
    for (t_ms, expected) in reference {
        let i = (t_ms * 1e-3 / dt).round() as usize - 1;
        assert_abs(dp[i], expected, 100.0, &format!("Δp at {t_ms} ms"));
    }
    let t95 = first_time_below(&dp, 0.05, dt);
    assert_abs(t95 * 1e3, 28.0, 0.1, "t95 at 10 µs [ms]");
    let t99 = first_time_below(&dp, 0.01, dt);
    assert_abs(t99 * 1e3, 32.2, 0.1, "t99 at 10 µs [ms]");
}

#[test]
fn row_17_implicit_update_never_overshoots() {
    let (_, dp, _) = orifice_transient(1e-3, 200);
    assert!(dp.iter().all(|&d| d >= 0.0), "Δp changed sign");
    for (i, &d) in dp.iter().enumerate().skip(59) {
        assert!(d.abs() < 1.0, "|Δp| = {d} Pa at {} ms", i + 1);
    }
}

#[test]
fn row_18_explicit_euler_without_laminar_band_chatters() {
    // Documents why the crate does not integrate the orifice explicitly: forward Euler at 1 ms
    // with a vanishing laminar band overshoots the equalised state every step and settles
    // into a period-2 cycle at 500 Hz. The table gives |Δp| ≈ 140 Pa (measured: 139.5 Pa).
    let mut params = AirSpringParams::default();
    params.valve.laminar_pressure_ratio = 1.0 - 1e-9;
    let s = AirSpring::new(params, CORNER_LOAD_N).expect("valid");
    let mut state = closed_at_zero(&s);
    let z = 20.0 * MM;
    let volume = s.main_volume_m3(z);
    let dt = 1e-3;
    let mut dp = Vec::new();
    for _ in 0..400 {
        let q = s.mass_flow_kgps(state.main_mass_kg(), state.aux_mass_kg(), volume, 1.0);
        let main = state.main_mass_kg() - dt * q;
        state = AirSpringState::from_masses(main, state.total_mass_kg() - main, true);
        dp.push(s.main_pressure_pa(&state, z) - s.aux_pressure_pa(&state));
    }
    let tail = &dp[300..];
    assert!(
        tail.windows(2).all(|w| w[0] * w[1] < 0.0),
        "sign flips every step"
    );
    for &d in tail {
        assert_abs(d.abs(), 140.0, 2.0, "limit-cycle amplitude [Pa]");
    }
}

#[test]
fn row_19_soft_map_is_unique_whatever_the_history() {
    for flow in [ValveFlow::Instantaneous, ValveFlow::Orifice] {
        let s = spring(flow);
        let mut state = s.static_state(true);
        let steps = |s: &AirSpring, st: &mut AirSpringState, z: f64, open: bool, n: usize| {
            for _ in 0..n {
                s.step(st, z, open, 1e-3);
            }
        };
        steps(&s, &mut state, 20.0 * MM, true, 100);
        steps(&s, &mut state, 20.0 * MM, false, 1);
        steps(&s, &mut state, -30.0 * MM, false, 50);
        steps(&s, &mut state, -30.0 * MM, true, 100);
        steps(&s, &mut state, -30.0 * MM, false, 1);
        steps(&s, &mut state, 45.0 * MM, false, 50);
        steps(&s, &mut state, 45.0 * MM, true, 100);
        steps(&s, &mut state, 0.0, true, 200);
        assert_abs(
            s.force_n(&state, 0.0),
            CORNER_LOAD_N,
            1e-6,
            "F(0) back on the soft map",
        );
    }
}

#[test]
fn row_20_choked_flow_at_large_pressure_ratio() {
    let s = spring(ValveFlow::Orifice);
    let state = closed_at_zero(&s);
    let z = 40.0 * MM;
    let ratio = s.main_pressure_pa(&state, z) / s.aux_pressure_pa(&state);
    assert_abs(ratio, 1.953, 0.001, "p_main/p_aux at +40 mm");
    assert!(
        ratio > 1.0 / s.nozzle().critical_ratio(),
        "beyond 1/r_cr = 1.893"
    );
    assert_eq!(s.flow_regime(&state, z), FlowRegime::Choked);
    // Choked flow does not depend on the downstream pressure: q = Cd A √(p_up ρ_up) Ψ_cr.
    let rho_up = state.main_mass_kg() / s.main_volume_m3(z);
    let p_up = s.main_pressure_pa(&state, z);
    let expected =
        0.7 * std::f64::consts::PI * 0.25 * 0.008_f64.powi(2) * (p_up * rho_up).sqrt() * 0.68473;
    let q = s.mass_flow_kgps(
        state.main_mass_kg(),
        state.aux_mass_kg(),
        s.main_volume_m3(z),
        1.0,
    );
    assert_rel(q, expected, 1e-4, "choked mass flow");
}
