//! One air-spring update (valve travel, air transfer, force) for one corner, in the three
//! regimes a corner meets: valve closed, valve open near equilibrium (the steady case with a
//! small road-induced stroke), and valve open right after a kick (large Δp, choked/subsonic).

use std::hint::black_box;

use airride_spring::{AirSpring, AirSpringParams, Strut};
use criterion::{Criterion, criterion_group, criterion_main};

const LOAD_N: f64 = 525.0 * 9.81;
const DT: f64 = 1e-3;

fn spring() -> AirSpring {
    AirSpring::new(AirSpringParams::default(), LOAD_N).expect("valid")
}

fn bench(c: &mut Criterion) {
    let s = spring();

    let mut closed = s.static_state(false);
    let mut i = 0_u32;
    c.bench_function("spring_update/closed", |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let z = 1e-3 * f64::from(i % 16);
            s.step(&mut closed, black_box(z), false, DT);
            black_box(s.force_n(&closed, z))
        })
    });

    // Open and oscillating ±2 mm at 1.5 Hz: the orifice keeps the chambers within a few Pa.
    let mut open = s.static_state(true);
    let mut k = 0_u32;
    c.bench_function("spring_update/open_near_equilibrium", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let z = 2e-3 * (f64::from(k % 667) * DT * 1.5 * std::f64::consts::TAU).sin();
            s.step(&mut open, black_box(z), true, DT);
            black_box(s.force_n(&open, z))
        })
    });

    // A fresh kick every iteration: closed at 0, opened at +20 mm (Δp = 168 kPa).
    let kicked = {
        let mut st = s.static_state(true);
        s.step(&mut st, 0.0, false, DT);
        st
    };
    c.bench_function("spring_update/open_after_kick", |b| {
        b.iter(|| {
            let mut st = kicked;
            s.step(&mut st, black_box(0.02), true, DT);
            black_box(s.force_n(&st, 0.02))
        })
    });

    // The whole strut force (spring + damper + end stops) after the update.
    let strut = Strut::paper_default(LOAD_N).expect("valid");
    let mut st = strut.spring.static_state(true);
    c.bench_function("strut_forces/open", |b| {
        b.iter(|| {
            strut.spring.step(&mut st, black_box(0.001), true, DT);
            black_box(strut.forces(&st, 0.001, black_box(0.05)).total_n())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
