//! Cost of one `step` for one corner, and of one steady-state evaluation.

use std::hint::black_box;

use airride_tire::{ContactInput, TireParams, TireState, steady_state_forces, step};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_step(c: &mut Criterion) {
    let params = TireParams::default();
    let cornering = ContactInput {
        longitudinal_velocity_mps: 25.0,
        lateral_velocity_mps: 1.2,
        spin_rate_radps: 25.0 * 1.03 / 0.3077,
        penetration_m: 0.016,
        penetration_rate_mps: 0.02,
        camber_rad: -0.02,
        road_friction: 1.0,
    };
    let mut state = TireState::default();
    c.bench_function("step, cornering and driving at 25 m/s", |b| {
        b.iter(|| {
            step(
                black_box(&params),
                &mut state,
                black_box(&cornering),
                black_box(1e-3),
            )
        })
    });

    let creeping = ContactInput {
        longitudinal_velocity_mps: 0.3,
        lateral_velocity_mps: 0.05,
        spin_rate_radps: 1.0,
        ..cornering
    };
    let mut state = TireState::default();
    c.bench_function("step, low-speed damping active at 0.3 m/s", |b| {
        b.iter(|| {
            step(
                black_box(&params),
                &mut state,
                black_box(&creeping),
                black_box(1e-3),
            )
        })
    });

    c.bench_function("steady_state_forces", |b| {
        b.iter(|| {
            steady_state_forces(
                black_box(&params.magic_formula),
                black_box(0.03),
                black_box(0.05),
                black_box(4000.0),
                black_box(-0.02),
                black_box(1.0),
            )
        })
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
