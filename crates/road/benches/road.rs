//! One contact query (`Road::contact_below`) on each surface kind.

use std::hint::black_box;

use airride_road::{
    FlatRoadDesc, Iso8608Class, Iso8608RoadDesc, Obstacle, ObstacleRoadDesc, Road, RoadDesc,
    TrackSelection, Vector,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn descs() -> Vec<(&'static str, RoadDesc)> {
    let flat = RoadDesc::Flat(FlatRoadDesc::default());
    let obstacles = RoadDesc::Obstacles(ObstacleRoadDesc {
        obstacles: (0..20)
            .map(|k| Obstacle::cosine_bump(TrackSelection::Left, 5.0 * f64::from(k), 0.5, 0.05))
            .collect(),
        ..Default::default()
    });
    let random = RoadDesc::Iso8608(Iso8608RoadDesc {
        class: Iso8608Class::C,
        length_m: 1000.0,
        ..Default::default()
    });
    vec![
        ("flat", flat),
        ("obstacles", obstacles),
        ("iso8608_1km", random),
    ]
}

fn roads() -> Vec<(&'static str, Road)> {
    descs()
        .into_iter()
        .map(|(name, desc)| (name, Road::new(&desc).expect("valid")))
        .collect()
}

fn contact(c: &mut Criterion) {
    for (name, road) in roads() {
        // Walk the wheel along the left track so every query hits a different cell.
        let mut x = 0.0_f64;
        c.bench_function(&format!("contact_below/{name}"), |b| {
            b.iter(|| {
                x = if x > 99.0 { 0.0 } else { x + 0.0137 };
                black_box(&road).contact_below(black_box(Vector::new(x, 0.8, 0.3)), 0.5)
            });
        });
    }
}

/// Building each surface: sampling the profile into the height field (the ISO 8608 road's sum
/// of cosines over every sample dominates).
fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("build");
    group.sample_size(10);
    for (name, desc) in descs() {
        group.bench_function(name, |b| {
            b.iter(|| Road::new(black_box(&desc)).expect("valid"))
        });
    }
    group.finish();
}

criterion_group!(benches, contact, build);
criterion_main!(benches);
