//! Laws the spring must obey whatever it is asked to do.

use airride_spring::{
    AirSpring, AirSpringParams, AirSpringState, Damper, EndStop, StopEnd, Strut, ValveFlow,
};

const CORNER_LOAD_N: f64 = 525.0 * 9.81;

/// A small deterministic generator (SplitMix64) so the random sequences are the same on every
/// machine and need no dependency.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

fn spring(flow: ValveFlow, response_time_secs: f64) -> AirSpring {
    let mut params = AirSpringParams::default();
    params.valve.flow = flow;
    params.valve.response_time_secs = response_time_secs;
    AirSpring::new(params, CORNER_LOAD_N).expect("valid")
}

/// Law: the valve only moves air between the chambers, so m_main + m_aux stays at its initial
/// value (17.0114 g) to 1e-12 relative through any sequence of strokes and valve switches.
#[test]
fn air_mass_is_conserved_through_random_strokes_and_switches() {
    for (flow, response) in [
        (ValveFlow::Orifice, 0.0),
        (ValveFlow::Orifice, 0.01),
        (ValveFlow::Instantaneous, 0.0),
    ] {
        let s = spring(flow, response);
        let mut state = s.static_state(true);
        let initial = state.main_mass_kg() + state.aux_mass_kg();
        let mut rng = SplitMix(0xA1B2_C3D4);
        let mut open = true;
        let mut stroke = 0.0_f64;
        let mut worst = 0.0_f64;
        for _ in 0..200_000 {
            // A random walk within ±75 mm, with the valve flipping now and then.
            stroke = (stroke + (rng.uniform() - 0.5) * 4e-3).clamp(-0.075, 0.075);
            if rng.uniform() < 0.02 {
                open = !open;
            }
            s.step(&mut state, stroke, open, 1e-3);
            let total = state.main_mass_kg() + state.aux_mass_kg();
            worst = worst.max(((total - initial) / initial).abs());
        }
        assert!(worst <= 1e-12, "{flow:?}: relative mass error {worst:e}");
        assert!((initial - 17.0114e-3).abs() / 17.0114e-3 < 1e-4);
    }
}

/// Law: with the common polytrope, equal pressures mean equal densities, so an open, equalised
/// spring sits on the one soft map whatever happened before.
#[test]
fn soft_map_is_the_same_after_any_switching_history() {
    let s = spring(ValveFlow::Orifice, 0.0);
    let mut rng = SplitMix(7);
    for trial in 0..20 {
        let mut state = s.static_state(true);
        let mut stroke = 0.0_f64;
        let mut open = true;
        for _ in 0..3_000 {
            stroke = (stroke + (rng.uniform() - 0.5) * 3e-3).clamp(-0.07, 0.07);
            if rng.uniform() < 0.01 {
                open = !open;
            }
            s.step(&mut state, stroke, open, 1e-3);
        }
        // Open at a random stroke, let it equalise, and compare with the soft map there.
        let z = (rng.uniform() - 0.5) * 0.12;
        for _ in 0..300 {
            s.step(&mut state, z, true, 1e-3);
        }
        let force = s.force_n(&state, z);
        assert!(
            (force - s.soft_force_n(z)).abs() < 1e-3,
            "trial {trial}: F({z}) = {force}, soft map {}",
            s.soft_force_n(z)
        );
    }
}

/// Law: a closed valve freezes the chamber masses, so the force is a function of the stroke
/// alone: any path between two strokes ends at the same force (no drift, no hysteresis).
#[test]
fn closed_spring_is_path_independent() {
    let s = spring(ValveFlow::Orifice, 0.0);
    let mut state = s.static_state(true);
    s.step(&mut state, 0.01, false, 1e-3);
    let reference = s.force_n(&state, 0.03);
    let mut rng = SplitMix(99);
    for _ in 0..100_000 {
        let z = (rng.uniform() - 0.5) * 0.15;
        s.step(&mut state, z, false, 1e-3);
    }
    assert_eq!(s.force_n(&state, 0.03), reference);
}

/// Law: with a valve response time the flow area ramps linearly, so closing takes exactly
/// response/dt steps and opening likewise.
#[test]
fn valve_ramp_takes_the_response_time() {
    let s = spring(ValveFlow::Orifice, 0.010);
    let mut state = s.static_state(true);
    let mut steps = 0;
    while state.valve_opening() > 0.0 {
        s.step(&mut state, 0.0, false, 1e-3);
        steps += 1;
        assert!(steps < 100);
    }
    assert_eq!(steps, 10);
    assert!(!state.valve_commanded_open());
}

/// The damper resists the stroke rate; the end stops act only past their engagement stroke and
/// only on their own side.
#[test]
fn damper_and_end_stops() {
    let strut = Strut::paper_default(CORNER_LOAD_N).expect("valid");
    let state = strut.spring.static_state(true);
    // 1.6 N s/mm at 0.1 m/s.
    let f = strut.forces(&state, 0.0, 0.1);
    assert!((f.damper_n - 160.0).abs() < 1e-12);
    assert!((strut.forces(&state, 0.0, -0.1).damper_n + 160.0).abs() < 1e-12);
    assert_eq!(f.end_stop_n, 0.0);
    // Inside the free travel the stops are silent.
    for z in [-0.064, -0.03, 0.0, 0.03, 0.064] {
        assert_eq!(strut.forces(&state, z, 0.0).end_stop_n, 0.0);
    }
    // 10 mm into the bump stop: 50 kN/m·0.01 + 5e9·1e-6 = 500 + 5000 N, pushing apart.
    let bump = strut.forces(&state, 0.075, 0.0).end_stop_n;
    assert!((bump - 5500.0).abs() < 1e-6, "{bump}");
    // 10 mm into the rebound stop: the same magnitude, pulling together.
    let rebound = strut.forces(&state, -0.075, 0.0).end_stop_n;
    assert!((rebound + 5500.0).abs() < 1e-6, "{rebound}");
    // Progressive: the second 5 mm adds more than the first.
    let stop = EndStop::default_bump();
    let f5 = stop.force_n(StopEnd::Bump, 0.070);
    let f10 = stop.force_n(StopEnd::Bump, 0.075);
    assert!(f10 - f5 > f5);
    let total = strut.forces(&state, 0.0, 0.0).total_n();
    assert!((total - CORNER_LOAD_N).abs() < 1e-6);
    assert_eq!(Damper::linear(1600.0), Damper::default());
}

/// A state built from masses reports them back.
#[test]
fn state_round_trip() {
    let state = AirSpringState::from_masses(0.008, 0.009, false);
    assert_eq!(state.main_mass_kg(), 0.008);
    // The auxiliary mass is derived from the total: exact to one ulp of 0.017 kg.
    assert!((state.aux_mass_kg() - 0.009).abs() < 4e-18);
    assert_eq!(state.valve_opening(), 0.0);
}
