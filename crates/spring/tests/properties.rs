//! Properties of the air spring for any stroke sequence within the travel and any valve history
//! (proptest, fixed seed: the same cases on every machine).
//!
//! Bounds, for total air mass M, auxiliary volume V_a and main volumes V_min..V_max over the
//! travel: the valve only moves air towards equal pressure (equal density on the common
//! polytrope) and never past it, so the main chamber's mass stays between the equalised masses
//! at the two ends of travel, M·V/(V + V_a), and each chamber's pressure between the lowest and
//! the highest the polytrope gives over the travel: the spring closed fully compressed and then
//! fully extended, and closed fully extended and then fully compressed.

use airride_spring::{AirSpring, AirSpringParams, AirSpringState, ValveFlow};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x5EED_A1F5),
        failure_persistence: None,
        ..Config::default()
    }
}

/// A spring with random but valid parameters.
#[derive(Debug, Clone, Copy)]
struct Setup {
    params: AirSpringParams,
    static_load_n: f64,
    dt_secs: f64,
}

fn setup() -> impl Strategy<Value = Setup> {
    (
        (0.8e-3..2.5e-3_f64, 0.2e-3..4.0e-3_f64, 0.008..0.018_f64),
        1.05..(5.0 / 3.0_f64),
        (
            prop_oneof![Just(ValveFlow::Orifice), Just(ValveFlow::Instantaneous)],
            1e-3..20e-3_f64,
            prop_oneof![Just(0.0), 1e-4..0.05_f64],
        ),
        1000.0..10_000.0_f64,
        prop_oneof![Just(1e-3), 1e-5..5e-3_f64],
    )
        .prop_map(|((main, aux, area), n, (flow, port, response), load, dt)| {
            let mut params = AirSpringParams {
                main_volume_m3: main,
                aux_volume_m3: aux,
                piston_area_m2: area,
                polytropic_index: n,
                ..AirSpringParams::default()
            };
            // The travel leaves the main chamber at least a quarter of its volume.
            params.stroke_max_m = (0.75 * main / area).min(0.08);
            params.stroke_min_m = -0.08;
            params.valve.flow = flow;
            params.valve.port_diameter_m = port;
            params.valve.response_time_secs = response;
            Setup {
                params,
                static_load_n: load,
                dt_secs: dt,
            }
        })
}

/// Steps: a stroke as a fraction of the travel (0 fully extended, 1 fully compressed) and the
/// valve command. Strokes may jump anywhere in the travel from one step to the next.
fn history() -> impl Strategy<Value = Vec<(f64, bool)>> {
    prop::collection::vec((0.0..=1.0_f64, any::<bool>()), 1..400)
}

struct Bounds {
    main_mass_kg: (f64, f64),
    pressure_pa: (f64, f64),
}

fn bounds(s: &AirSpring, total_kg: f64) -> Bounds {
    let p = s.params();
    let (lo, hi) = (p.stroke_min_m, p.stroke_max_m);
    let (v_max, v_min) = (s.main_volume_m3(lo), s.main_volume_m3(hi));
    let equal = |v: f64| total_kg * v / (v + p.aux_volume_m3);
    Bounds {
        main_mass_kg: (equal(v_min), equal(v_max)),
        pressure_pa: (
            s.main_pressure_pa(&s.closed_at(hi), lo),
            s.main_pressure_pa(&s.closed_at(lo), hi),
        ),
    }
}

fn run(setup: &Setup, steps: &[(f64, bool)], start_open: bool) -> Result<(), TestCaseError> {
    let s = AirSpring::new(setup.params, setup.static_load_n).expect("valid parameters");
    let p = s.params();
    let mut state: AirSpringState = s.static_state(start_open);
    let total = state.total_mass_kg();
    let b = bounds(&s, total);
    // Rounding slack of the bounds (they are computed along another path of operations).
    let slack = 1e-12;
    for (i, &(fraction, open)) in steps.iter().enumerate() {
        let stroke = p.stroke_min_m + fraction * (p.stroke_max_m - p.stroke_min_m);
        let transfer = s.step(&mut state, stroke, open, setup.dt_secs);
        prop_assert!(transfer.is_finite(), "step {i}: transfer {transfer}");
        // Conservation: the stored total never changes, and the chambers add up to it.
        prop_assert_eq!(state.total_mass_kg().to_bits(), total.to_bits());
        let sum = state.main_mass_kg() + state.aux_mass_kg();
        prop_assert!(
            ((sum - total) / total).abs() <= 1e-12,
            "step {i}: chambers hold {sum} kg of {total} kg"
        );
        let m = state.main_mass_kg();
        prop_assert!(
            m >= b.main_mass_kg.0 * (1.0 - slack) && m <= b.main_mass_kg.1 * (1.0 + slack),
            "step {i}: main mass {m} kg outside [{}, {}] (overshoot past equal pressure)",
            b.main_mass_kg.0,
            b.main_mass_kg.1
        );
        let (lo, hi) = b.pressure_pa;
        for (name, pressure) in [
            ("main", s.main_pressure_pa(&state, stroke)),
            ("aux", s.aux_pressure_pa(&state)),
        ] {
            prop_assert!(
                pressure.is_finite()
                    && pressure > 0.0
                    && pressure >= lo * (1.0 - slack)
                    && pressure <= hi * (1.0 + slack),
                "step {i}: {name} pressure {pressure} Pa outside [{lo}, {hi}] at stroke {stroke}"
            );
        }
        let force = s.force_n(&state, stroke);
        prop_assert!(force.is_finite(), "step {i}: force {force}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(256))]

    /// Any stroke sequence and valve history, from a spring that starts open or closed.
    #[test]
    fn air_is_conserved_and_pressures_stay_within_the_polytrope_over_the_travel(
        setup in setup(),
        steps in history(),
        start_open in any::<bool>(),
    ) {
        run(&setup, &steps, start_open)?;
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// The bundled corner (paper values, 1 ms) through long histories.
    #[test]
    fn the_paper_spring_holds_its_air_through_long_histories(
        steps in prop::collection::vec((0.0..=1.0_f64, any::<bool>()), 1000..3000),
    ) {
        let setup = Setup {
            params: AirSpringParams::default(),
            static_load_n: 525.0 * 9.81,
            dt_secs: 1e-3,
        };
        run(&setup, &steps, true)?;
    }
}

/// The bounds are the polytrope's extremes and not vacuous: the static pressure lies strictly
/// inside them, and they differ from it by what the hard map predicts at the ends of travel.
#[test]
fn the_pressure_bounds_are_the_hard_maps_at_the_ends_of_travel() {
    let s = AirSpring::new(AirSpringParams::default(), 525.0 * 9.81).expect("valid");
    let total = s.static_state(true).total_mass_kg();
    let b = bounds(&s, total);
    let p0 = s.reference_pressure_pa();
    assert!(b.pressure_pa.0 < p0 && p0 < b.pressure_pa.1);
    let p = s.params();
    let area = p.piston_area_m2;
    let atm = p.atmospheric_pressure_pa;
    let hard_max = s.hard_force_n(p.stroke_max_m, p.stroke_min_m) / area + atm;
    let hard_min = s.hard_force_n(p.stroke_min_m, p.stroke_max_m) / area + atm;
    assert!((hard_max - b.pressure_pa.1).abs() <= 1e-9 * hard_max);
    assert!((hard_min - b.pressure_pa.0).abs() <= 1e-9 * hard_min);
}
