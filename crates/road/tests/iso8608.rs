//! ISO 8608 random roads: spectrum, determinism, track correlation and the parry surface.

use airride_road::{
    Iso8608Class, Iso8608RoadDesc, RandomRoad, Road, Track, TrackCorrelation, TrackLayout, Vector,
};
use parry3d_f64::query::{Ray, RayCast};

fn mean_and_variance(a: &[f64]) -> (f64, f64) {
    let n = a.len() as f64;
    let m = a.iter().sum::<f64>() / n;
    (m, a.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n)
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let (ma, va) = mean_and_variance(a);
    let (mb, vb) = mean_and_variance(b);
    let c = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - ma) * (y - mb))
        .sum::<f64>()
        / a.len() as f64;
    c / (va * vb).sqrt()
}

/// A 5 km stretch without fades, coarse across (only the track profiles matter here).
fn long_road(class: Iso8608Class, seed: u64, correlation: TrackCorrelation) -> RandomRoad {
    Iso8608RoadDesc {
        class,
        seed,
        correlation,
        length_m: 5000.0,
        fade_length_m: 0.0,
        lateral_spacing_m: 0.2,
        ..Default::default()
    }
    .build()
    .expect("valid random road")
}

/// Sample variance of both tracks against Σ A²/2 and the analytic σ².
///
/// Σ A²/2 equals the analytic integral to rounding by construction (each cosine carries the
/// exact integral of its bin). Over 5 km, 250 wavelengths of the longest component, the
/// sample variance scatters by a few per cent around it (seeds 0–11 of class C: 0.990 to
/// 1.018; the seeds below: 0.986 to 1.040), so 10 % is a wide margin.
fn check_variance(class: Iso8608Class, seed: u64, sigma_mm: f64) {
    let road = long_road(class, seed, TrackCorrelation::Independent);
    let analytic = road.profile().analytic_variance_m2();
    let discrete = road.profile().discrete_variance_m2();
    assert!(
        (analytic.sqrt() * 1e3 - sigma_mm).abs() < 0.01,
        "σ = {} mm",
        analytic.sqrt() * 1e3
    );
    assert!(
        (discrete / analytic - 1.0).abs() < 1e-12,
        "Σ A²/2 / σ² = {}",
        discrete / analytic
    );
    for track in [Track::Left, Track::Right] {
        let (mean, var) = mean_and_variance(road.track_samples_m(track));
        let ratio = var / analytic;
        assert!(
            (ratio - 1.0).abs() < 0.10,
            "{class:?} {track:?}: variance ratio {ratio}"
        );
        assert!(
            mean.abs() < 0.1 * analytic.sqrt(),
            "{class:?} {track:?}: mean {mean}"
        );
    }
}

#[test]
fn variance_class_c() {
    // G_d(n0) = 256e-6 m³ over 0.05–10 cycles/m: σ² = 256e-6·0.01·(20 − 0.1), σ = 7.138 mm.
    check_variance(Iso8608Class::C, 3, 7.138);
}

#[test]
fn variance_class_f() {
    // 64 times class C: σ = 57.10 mm.
    check_variance(Iso8608Class::F, 11, 57.100);
}

#[test]
fn variance_class_a() {
    // 1/16 of class C: σ = 7.138/4 = 1.784 mm.
    check_variance(Iso8608Class::A, 2024, 1.784);
}

#[test]
fn discrete_variance_is_exact_for_any_bin_count_and_band() {
    for class in Iso8608Class::ALL {
        for (n1, n2, count) in [
            (0.05, 10.0, 256),
            (0.011, 2.0, 1),
            (0.3, 0.9, 7),
            (0.05, 10.0, 10_000),
        ] {
            let road = Iso8608RoadDesc {
                class,
                spatial_frequency_min_cycles_per_m: n1,
                spatial_frequency_max_cycles_per_m: n2,
                component_count: count,
                length_m: 2.0,
                fade_length_m: 0.0,
                ..Default::default()
            }
            .build()
            .expect("valid");
            let p = road.profile();
            let rel = p.discrete_variance_m2() / p.analytic_variance_m2() - 1.0;
            assert!(
                rel.abs() < 1e-12,
                "{class:?} [{n1}, {n2}] N = {count}: {rel:e}"
            );
            let bins = p.bins();
            assert_eq!(bins.len(), count);
            assert_eq!(bins[0].low_cycles_per_m, n1);
            assert_eq!(bins[count - 1].high_cycles_per_m, n2);
            for b in bins {
                for w in [b.left, b.independent] {
                    assert!(w.spatial_frequency_cycles_per_m >= b.low_cycles_per_m);
                    assert!(w.spatial_frequency_cycles_per_m <= b.high_cycles_per_m);
                    assert!((0.0..1.0).contains(&w.phase_turns));
                }
            }
        }
    }
}

#[test]
fn class_constants() {
    let expected = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (class, g) in Iso8608Class::ALL.iter().zip(expected) {
        assert!((class.displacement_psd_at_n0_m3() / (g * 1e-6) - 1.0).abs() < 1e-15);
        assert_eq!(Iso8608Class::from_letter(class.letter()), Ok(*class));
        // G_d(n) falls as n^-2.
        let ratio = class.displacement_psd_m3(0.2) / class.displacement_psd_m3(0.1);
        assert!((ratio - 0.25).abs() < 1e-15);
    }
}

fn short(seed: u64, correlation: TrackCorrelation) -> RandomRoad {
    Iso8608RoadDesc {
        seed,
        correlation,
        length_m: 100.0,
        ..Default::default()
    }
    .build()
    .expect("valid")
}

fn bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn same_seed_same_road_bit_for_bit() {
    let a = short(7, TrackCorrelation::Partial(0.3));
    let b = short(7, TrackCorrelation::Partial(0.3));
    let ha = a.grid().height_field().heights().data();
    let hb = b.grid().height_field().heights().data();
    assert_eq!(ha.len(), a.grid().columns() * a.grid().rows());
    assert_eq!(a.grid().columns(), 4001);
    assert_eq!(bits(ha), bits(hb));
    assert_eq!(a.profile(), b.profile());

    let c = short(8, TrackCorrelation::Partial(0.3));
    let hc = c.grid().height_field().heights().data();
    let (la, lc) = (
        a.track_samples_m(Track::Left),
        c.track_samples_m(Track::Left),
    );
    let differing = la.iter().zip(lc).filter(|(x, y)| x != y).count();
    // All but the zero samples at the faded ends differ.
    assert!(differing > la.len() - 10, "{differing} of {}", la.len());
    assert_ne!(bits(ha), bits(hc));
}

/// Fixed samples of one seed: the stream and its conversion must not change between versions
/// or platforms. The cosines are the platform's, so the samples are compared to within
/// round-off: 1e-14 m, against 1e-16 m measured and millimetres for a changed stream or
/// conversion.
#[test]
fn golden_samples() {
    let road = short(42, TrackCorrelation::Partial(0.5));
    let left = road.track_samples_m(Track::Left);
    let right = road.track_samples_m(Track::Right);
    let got = [
        left[0],
        left[1],
        left[200],
        left[2000],
        right[2000],
        right[3999],
    ];
    for (got, golden) in got.into_iter().zip(GOLDEN) {
        let golden = f64::from_bits(golden);
        assert!((got - golden).abs() <= 1e-14, "{got:e} vs {golden:e}");
    }
}

const GOLDEN: [u64; 6] = [
    0x8000_0000_0000_0000,
    13739139285502027003,
    4569346365337418937,
    4559317614853715251,
    13798263850146810016,
    4511835855749806314,
];

#[test]
fn identical_tracks_when_rho_is_one() {
    for correlation in [TrackCorrelation::Identical, TrackCorrelation::Partial(1.0)] {
        let road = short(5, correlation);
        assert_eq!(
            bits(road.track_samples_m(Track::Left)),
            bits(road.track_samples_m(Track::Right))
        );
        let grid = road.grid();
        // Every row from the right strip to the left strip carries the same profile.
        let rows: Vec<usize> = (0..grid.rows())
            .filter(|&k| grid.row_y_m(k).abs() <= 1.0 + 1e-9)
            .collect();
        for j in (0..grid.columns()).step_by(97) {
            let first = grid.sample_m(j, rows[0]).unwrap();
            for &k in &rows {
                assert_eq!(grid.sample_m(j, k).unwrap().to_bits(), first.to_bits());
            }
        }
    }
}

/// Over 5 km the sample correlation of two independent profiles scatters by ~0.025 around 0
/// (seen over seeds 0–11: −0.025 to +0.062): the variance sits at the longest wavelengths, of
/// which 5 km hold only a few hundred. Tolerance 0.1 (4σ).
#[test]
fn correlation_half() {
    let road = long_road(Iso8608Class::C, 9, TrackCorrelation::Partial(0.5));
    let r = correlation(
        road.track_samples_m(Track::Left),
        road.track_samples_m(Track::Right),
    );
    assert!((r - 0.5).abs() < 0.1, "sample correlation {r}");
    let (_, vl) = mean_and_variance(road.track_samples_m(Track::Left));
    let (_, vr) = mean_and_variance(road.track_samples_m(Track::Right));
    assert!(
        (vr / vl - 1.0).abs() < 0.1,
        "the mix keeps the variance: {}",
        vr / vl
    );
}

#[test]
fn independent_tracks_are_uncorrelated() {
    let road = long_road(Iso8608Class::D, 4, TrackCorrelation::Independent);
    let r = correlation(
        road.track_samples_m(Track::Left),
        road.track_samples_m(Track::Right),
    );
    assert!(r.abs() < 0.1, "sample correlation {r}");
}

#[test]
fn samples_are_the_continuous_synthesis() {
    let road = short(3, TrackCorrelation::Partial(0.7));
    let grid = road.grid();
    for track in [Track::Left, Track::Right] {
        let s = road.track_samples_m(track);
        // Away from the 5 m fades the samples are the sum of cosines, bit for bit.
        for j in (200..3800).step_by(13) {
            let x = grid.column_x_m(j);
            assert_eq!(
                s[j].to_bits(),
                road.profile().height_m(track, x).to_bits(),
                "j = {j}"
            );
        }
        // In the fades they are scaled by the window; at the ends, exactly zero.
        assert_eq!(s[0], 0.0);
        assert_eq!(s[s.len() - 1], 0.0);
        let x = grid.column_x_m(100); // 2.5 m in: window (1 − cos(π/2))/2 = 1/2
        assert!((s[100] - 0.5 * road.profile().height_m(track, x)).abs() < 1e-15);
    }
}

#[test]
fn ray_at_a_sample_returns_the_sample() {
    let road = short(11, TrackCorrelation::Independent);
    let grid = road.grid().clone();
    let road = Road::from(road);
    let mut worst = 0.0_f64;
    for j in (0..grid.columns()).step_by(7) {
        for k in 0..grid.rows() {
            let (x, y) = (grid.column_x_m(j), grid.row_y_m(k));
            let got = road.height_m(x, y).unwrap();
            worst = worst.max((got - grid.sample_m(j, k).unwrap()).abs());
        }
    }
    assert!(worst < 1e-9, "worst deviation {worst:e}");
}

#[test]
fn ray_between_samples_interpolates_and_gives_the_slope() {
    let random = short(12, TrackCorrelation::Independent);
    let grid = random.grid().clone();
    let road = Road::from(random.clone());
    let dx = grid.spacing_m();
    for track in [Track::Left, Track::Right] {
        let y = TrackLayout::default().centre_y_m(track);
        let s = random.track_samples_m(track);
        for j in (0..grid.columns() - 1).step_by(11) {
            for t in [0.25, 0.5, 0.9] {
                let x = grid.column_x_m(j) + t * dx;
                let c = road.contact_below(Vector::new(x, y, 0.0), 1.0).unwrap();
                let expected = s[j] + t * (s[j + 1] - s[j]);
                assert!((c.height_m - expected).abs() < 1e-9, "{track:?} j = {j}");
                assert!((road.profile_height_m(track, x) - expected).abs() < 1e-12);
                let slope = (s[j + 1] - s[j]) / dx;
                let n = Vector::new(-slope, 0.0, 1.0).normalize();
                assert!((c.normal_in_world - n).length() < 1e-9, "{track:?} j = {j}");
            }
        }
    }
}

#[test]
fn lateral_rule_between_and_outside_the_tracks() {
    let random = short(13, TrackCorrelation::Independent);
    let road = Road::from(random.clone());
    let grid = random.grid();
    let (l, r) = (
        random.track_samples_m(Track::Left),
        random.track_samples_m(Track::Right),
    );
    for j in (0..grid.columns()).step_by(31) {
        let x = grid.column_x_m(j);
        // Half-way between the strips: the mean of the two profiles.
        let mid = road.height_m(x, 0.0).unwrap();
        assert!((mid - 0.5 * (l[j] + r[j])).abs() < 1e-9);
        // Half-way down the outer tapers: half the profile; beyond: the base.
        assert!((road.height_m(x, 1.05).unwrap() - 0.5 * l[j]).abs() < 1e-9);
        assert!((road.height_m(x, -1.05).unwrap() - 0.5 * r[j]).abs() < 1e-9);
        assert!(road.height_m(x, 1.2).unwrap().abs() < 1e-12);
        assert!(road.height_m(x, -7.0).unwrap().abs() < 1e-12);
    }
}

#[test]
fn off_the_grid_the_faded_base_continues() {
    let road = Road::from(short(14, TrackCorrelation::Independent));
    for x in [-1.0, -500.0, 100.5, 1.0e6] {
        for y in [0.8, -0.8, 0.0] {
            let c = road.contact_below(Vector::new(x, y, 0.1), 1.0).unwrap();
            assert!(c.height_m.abs() < 1e-12, "({x}, {y}): {}", c.height_m);
            assert!((c.normal_in_world - Vector::Z).length() < 1e-12);
        }
    }
}

#[test]
fn penetrated_wheel_finds_the_surface_above() {
    let road = Road::from(short(15, TrackCorrelation::Independent));
    let x = 37.3;
    let h = road.height_m(x, 0.8).unwrap();
    let c = road
        .contact_below(Vector::new(x, 0.8, h - 0.25), 0.0)
        .unwrap();
    assert!((c.height_m - h).abs() < 1e-12);
    assert!(
        road.contact_below(Vector::new(x, 0.8, h + 0.25), 0.2)
            .is_none()
    );
    assert!(
        road.contact_below(Vector::new(x, 0.8, h + 0.25), 0.3)
            .is_some()
    );
}

/// The height field placed in the world with its pose, queried the ordinary parry way, agrees
/// with the road's own query: the frame mapping is a proper rotation.
#[test]
fn pose_places_the_height_field_in_the_world() {
    let random = short(16, TrackCorrelation::Partial(0.2));
    let grid = random.grid().clone();
    let road = Road::from(random);
    let pose = grid.pose();
    for k in 0..500 {
        let x = 3.0 + 0.18731 * f64::from(k);
        // Off the grid lines: on a crease the two queries may pick the two sides of it.
        let y = -1.1497 + 0.0046 * f64::from(k);
        let ray = Ray::new(Vector::new(x, y, 2.0), Vector::new(0.0, 0.0, -1.0));
        let hit = grid
            .height_field()
            .cast_ray_and_get_normal(&pose, &ray, 10.0, true)
            .expect("hit");
        let c = road.contact_below(Vector::new(x, y, 2.0), 10.0).unwrap();
        assert!(
            (2.0 - hit.time_of_impact - c.height_m).abs() < 1e-9,
            "k = {k}"
        );
        assert!((hit.normal - c.normal_in_world).length() < 1e-9, "k = {k}");
    }
}

#[test]
fn off_the_grid_without_fades_the_end_samples_continue() {
    let random = Iso8608RoadDesc {
        seed: 17,
        length_m: 30.0,
        fade_length_m: 0.0,
        ..Default::default()
    }
    .build()
    .expect("valid");
    let road = Road::from(random.clone());
    let grid = road.grid().expect("sampled").clone();
    let last = grid.columns() - 1;
    for (x, j) in [(-3.0, 0), (-1.0e4, 0), (30.7, last), (1.0e6, last)] {
        for k in [10, 23, 40] {
            let y = grid.row_y_m(k) + 0.013;
            let c = road.contact_below(Vector::new(x, y, 0.5), 2.0).unwrap();
            let inside = road
                .contact_below(Vector::new(grid.column_x_m(j), y, 0.5), 2.0)
                .unwrap();
            assert!(
                (c.height_m - inside.height_m).abs() < 1e-12,
                "x = {x}, k = {k}"
            );
            // The continued surface is level along x and keeps the lateral slope.
            let n = c.normal_in_world;
            assert_eq!(n.x, 0.0);
            let m = inside.normal_in_world;
            assert!((n.y / n.z - m.y / m.z).abs() < 1e-12, "x = {x}, k = {k}");
        }
    }
    assert_eq!(
        random.profile_height_m(Track::Left, -50.0),
        random.track_samples_m(Track::Left)[0]
    );
}
