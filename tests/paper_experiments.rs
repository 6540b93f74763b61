//! The paper's experiments on the whole car, every valve mode. These record what the physics of
//! the full 3D car gives; they assert only what holds, with the measured numbers beside them.
//! Most run on the slider car (`vehicles/sedan-sliders.toml`), the paper's setting; the last
//! two re-run the chicane and the braking on the bundled sedan with its suspension geometry and
//! anti-roll bars, where the springs carry less of the load transfer.

mod support;

use airride_sim::indexes::{self, RunIndexes};
use airride_sim::{Corner, Registry};
use support::*;

/// The paper's car as the slider model of the seed paper has it: every suspension a vertical
/// slider with its strut on the joint (roll and pitch centres on the ground), no anti-roll bars.
const SLIDERS: &str = "../vehicles/sedan-sliders.toml";

/// `multichamber` calibrated for the slider car (README, "Results on the full car"): the steering
/// lead at 2 rad/s and 3° past the centre, the re-close after t_min, no kick cap, no confirmation
/// by the load, the kick-free tolerance of the paper's spring (2 mm at 45 N/mm). The bundled
/// defaults are the sedan's: on the slider car, whose springs carry all of the load transfer, they
/// wait for 10.5° and keep 11 % of the gain.
const SLIDER_CALIBRATION: [(&str, &str); 7] = [
    ("controller.steering_lead_min_rate_radps", "2"),
    ("controller.steering_lead_min_angle_deg", "3"),
    ("controller.inversion_open_secs", "0"),
    ("controller.kick_cap_n", "inf"),
    ("controller.kick_rate_n_per_m", "45000"),
    ("controller.lead_confirm", "false"),
    ("controller.kick_tolerance_m", "0.002"),
];

/// The bundled scenario on the slider car.
fn run_mode(scenario: &str, mode: &str) -> RunIndexes {
    run_mode_on(SLIDERS, scenario, mode)
}

/// The bundled scenario on the slider car, `multichamber` with the slider car's calibration.
fn run_slider_calibrated(scenario: &str) -> RunIndexes {
    let mut set = vec![("vehicle", SLIDERS)];
    set.extend(SLIDER_CALIBRATION);
    let model = load(&bundled(scenario), &set)
        .with_valves("multichamber")
        .expect("mode compiles");
    let dt = model.step_secs;
    indexes::compute(&run(model).expect("runs"), dt)
}

/// The bundled scenario on `vehicle` (a path relative to `scenarios/`).
fn run_mode_on(vehicle: &str, scenario: &str, mode: &str) -> RunIndexes {
    let model = load(&bundled(scenario), &[("vehicle", vehicle)])
        .with_valves(mode)
        .expect("mode compiles");
    let dt = model.step_secs;
    let records = run(model).expect("runs");
    indexes::compute(&records, dt)
}

#[test]
fn every_controller_keeps_its_minimum_switching_interval_on_every_corner() {
    for scenario in [
        "paper-chicane",
        "paper-braking",
        "mixed-brake-turn",
        "double-lane-change",
    ] {
        for mode in Registry::bundled().names() {
            let ix = run_mode(scenario, mode);
            // t_min = 100 ms between any two changes, but `multichamber` re-closes an inversion
            // opening after its own 40 ms (`inversion_open_secs`).
            let floor = if mode == "multichamber" { 0.04 } else { 0.1 };
            for c in Corner::ALL {
                if let Some(min) = ix.switches[c].min_interval_secs {
                    assert!(
                        min >= floor - 1e-9,
                        "{scenario} {}: {c} switched {min:.4} s apart",
                        mode
                    );
                }
                if matches!(mode, "soft" | "hard") {
                    assert_eq!(
                        ix.switches[c].openings + ix.switches[c].closings,
                        0,
                        "passive never switches"
                    );
                }
            }
        }
    }
}

#[test]
fn chicane_multichamber_rolls_less_than_the_passive_hard_car() {
    let hard = run_mode("paper-chicane", "hard")
        .j_roll_rad
        .expect("held phases");
    let soft = run_mode("paper-chicane", "soft")
        .j_roll_rad
        .expect("held phases");
    let basic = run_mode("paper-chicane", "basic")
        .j_roll_rad
        .expect("held phases");
    let paper = run_mode("paper-chicane", "paper")
        .j_roll_rad
        .expect("held phases");
    let hard_ix = run_mode("paper-chicane", "hard");
    let multi = run_slider_calibrated("paper-chicane");
    let multi_roll = multi.j_roll_rad.expect("held phases");
    let sedan_calibrated = run_mode("paper-chicane", "multichamber")
        .j_roll_rad
        .expect("held phases");
    let normalized = multi.normalized_by(&hard_ix);
    assert!((normalized.j_roll.expect("ratio") - multi_roll / hard).abs() < 1e-12);
    eprintln!(
        "chicane J_roll / hard: soft {:.3}, basic {:.3}, paper {:.3}, multichamber {:.3} (the sedan's calibration {:.3}) (hard {:.3} deg); largest kick {:.0} N",
        soft / hard,
        basic / hard,
        paper / hard,
        multi_roll / hard,
        sedan_calibrated / hard,
        hard.to_degrees(),
        multi.max_kick_n
    );
    // Soft rolls most; the basic logic never beats hard (the paper says so too): each re-close
    // after an inversion happens when the stroke has already crossed to the new side.
    assert!(soft > 1.5 * hard);
    assert!(basic >= hard, "basic {basic} vs hard {hard}");
    // The paper's logic as published detects the inversion from the load estimate, which lags
    // the steering by ~0.3 s on this car: it opens kick-free at the zero crossing like basic.
    assert!(
        (paper / basic - 1.0).abs() < 0.02,
        "paper {paper} vs basic {basic}"
    );
    // airride's multichamber logic re-closes on the side being left: more than the paper's
    // 12 % below full hard (measured −28 %); with the sedan's calibration, which waits for
    // 10.5° of counter-steer, −11 %.
    assert!(
        multi_roll < 0.85 * hard,
        "multichamber {multi_roll} vs hard {hard}"
    );
    assert!(
        sedan_calibrated < 0.95 * hard,
        "the sedan's calibration {sedan_calibrated} vs hard {hard}"
    );
}

#[test]
fn valve_logic_keeps_the_soft_ride_on_a_rough_road() {
    let ride = |mode: &str| {
        let model = load(
            &bundled("rough-road"),
            &[("duration_secs", "8.0"), ("vehicle", SLIDERS)],
        )
        .with_valves(mode)
        .expect("mode");
        let dt = model.step_secs;
        indexes::compute(&run(model).expect("runs"), dt)
            .weighted_rms_az_mps2
            .expect("a_w")
    };
    let (soft, hard, multi) = (ride("soft"), ride("hard"), ride("multichamber"));
    eprintln!("rough road Wk rms: soft {soft:.4}, hard {hard:.4}, multichamber {multi:.4} m/s²");
    // On a straight rough road there is no maneuver: the valves stay open and the car rides
    // like the soft one, clearly better than the hard one.
    assert!(soft < hard, "soft {soft} vs hard {hard}");
    assert_rel(multi, soft, 0.02, "multichamber ride vs soft");
}

#[test]
fn braking_hardening_pitches_less_and_kick_avoidance_bounds_the_kick() {
    let soft = run_mode("paper-braking", "soft");
    let hard = run_mode("paper-braking", "hard");
    let basic = run_mode("paper-braking", "basic");
    let multi = run_mode("paper-braking", "multichamber");
    let pitch = |ix: &RunIndexes| ix.j_pitch_rad.expect("a held brake");
    let jz = |ix: &RunIndexes| ix.j_z_mps2.expect("an opening or an input end");
    eprintln!(
        "braking J_pitch / hard: soft {:.3}, basic {:.3}, multichamber {:.3}; J_z / soft: basic {:.3}, multichamber {:.3}; kicks basic {:.0} N, multichamber {:.0} N",
        pitch(&soft) / pitch(&hard),
        pitch(&basic) / pitch(&hard),
        pitch(&multi) / pitch(&hard),
        jz(&basic) / jz(&soft),
        jz(&multi) / jz(&soft),
        basic.max_kick_n,
        multi.max_kick_n
    );
    // Hardening while braking: the controlled car pitches far less than the soft one (it
    // closes at T1, so it pitches a little more than the car that is hard from the start).
    assert!(pitch(&multi) < 0.75 * pitch(&soft));
    assert!(
        pitch(&multi) <= pitch(&basic) * (1.0 + 1e-9),
        "multichamber J_pitch no worse than basic"
    );
    assert!(
        jz(&multi) <= 1.05 * jz(&soft),
        "multichamber J_z no worse than soft within 5 %"
    );
    // Why the basic logic's J_z is not above the soft car's here (the paper reports +35 %):
    // with 0.3 s ramps the stroke follows the load, so the valves reopen within ~2 mm of their
    // closing stroke and the kick stays near (T1 − T2)(1 − k_soft/k_hard) ≈ 80 N.
    assert!(
        basic.max_kick_n < 100.0,
        "basic kick {:.0} N",
        basic.max_kick_n
    );

    // A fast release (50 ms) leaves the stroke behind the load: the basic logic opens away from
    // the closing stroke, and kick avoidance waits for it.
    let fast = |mode, release_together: &'static str| {
        let release = (
            "driver.speed.brake.times_secs",
            "[0.0, 1.0, 1.3, 4.3, 4.35]",
        );
        let model = load(
            &bundled("paper-braking"),
            &[
                release,
                ("vehicle", SLIDERS),
                ("controller.release_together", release_together),
            ],
        )
        .with_valves(mode)
        .expect("mode");
        let dt = model.step_secs;
        indexes::compute(&run(model).expect("runs"), dt)
    };
    let basic_fast = fast("basic", "false");
    let (alone, together) = (fast("multichamber", "false"), fast("multichamber", "true"));
    eprintln!(
        "fast release: largest kick basic {:.0} N, multichamber {:.0} N",
        basic_fast.max_kick_n, together.max_kick_n
    );
    assert!(basic_fast.max_kick_n > 150.0);
    assert!(
        together.max_kick_n < 0.7 * basic_fast.max_kick_n,
        "kick avoidance"
    );
    // Every corner finds its kick-free stroke, so none is released with another
    // (`release_together` follows backup openings only): the same run either way.
    assert_eq!(alone.max_kick_n, together.max_kick_n);
    assert_eq!(alone.j_z_mps2, together.j_z_mps2);
}

#[test]
fn on_the_sedan_with_geometry_and_bars_multichamber_still_beats_hard_in_the_chicane() {
    const SEDAN: &str = "../vehicles/sedan.toml";
    let ix = |mode| run_mode_on(SEDAN, "paper-chicane", mode);
    let (hard, soft, basic, multi) = (ix("hard"), ix("soft"), ix("basic"), ix("multichamber"));
    let roll = |ix: &RunIndexes| ix.j_roll_rad.expect("held phases");
    eprintln!(
        "sedan chicane J_roll / hard: soft {:.3}, basic {:.3}, multichamber {:.3} (hard {:.3} deg); largest kick basic {:.0} N, multichamber {:.0} N",
        roll(&soft) / roll(&hard),
        roll(&basic) / roll(&hard),
        roll(&multi) / roll(&hard),
        roll(&hard).to_degrees(),
        basic.max_kick_n,
        multi.max_kick_n
    );
    // The bars and the roll centres carry part of the roll moment whatever the valves do, so
    // soft and hard differ less than on the slider car (measured 1.35 against 1.79).
    assert!(roll(&soft) > 1.2 * roll(&hard));
    assert!(roll(&basic) >= roll(&hard));
    // The re-referencing gain survives (measured 0.85 × hard).
    assert!(roll(&multi) < 0.9 * roll(&hard), "multichamber vs hard");
}

#[test]
fn on_the_sedan_with_geometry_and_bars_braking_hardening_still_pitches_less() {
    const SEDAN: &str = "../vehicles/sedan.toml";
    let ix = |mode| run_mode_on(SEDAN, "paper-braking", mode);
    let (soft, basic, multi) = (ix("soft"), ix("basic"), ix("multichamber"));
    let pitch = |ix: &RunIndexes| ix.j_pitch_rad.expect("a held brake");
    let jz = |ix: &RunIndexes| ix.j_z_mps2.expect("an opening or an input end");
    eprintln!(
        "sedan braking J_pitch / soft: basic {:.3}, multichamber {:.3}; J_z / basic: multichamber {:.3}",
        pitch(&basic) / pitch(&soft),
        pitch(&multi) / pitch(&soft),
        jz(&multi) / jz(&basic),
    );
    // Anti-dive carries a quarter of the front's pitch transfer; the rest still goes through
    // the springs, and hardening them still cuts the pitch (measured 0.65 × soft).
    assert!(pitch(&multi) < 0.75 * pitch(&soft));
    assert!(pitch(&multi) <= pitch(&basic) * (1.0 + 1e-9));
    assert!(jz(&multi) <= 1.02 * jz(&basic), "multichamber J_z vs basic");
}
