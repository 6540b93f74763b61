//! Bumps, potholes and steps: heights, extents, tracks and normals.

use airride_road::{
    LongitudinalProfile, Obstacle, ObstacleRoad, ObstacleRoadDesc, ObstacleShape, Road, Track,
    TrackLayout, TrackSelection, Vector,
};

const DX: f64 = 0.01;

fn build(obstacles: Vec<Obstacle>) -> (ObstacleRoad, Road) {
    let desc = ObstacleRoadDesc {
        obstacles,
        spacing_m: DX,
        ..Default::default()
    };
    let road = desc.build().expect("valid obstacle road");
    (road.clone(), Road::from(road))
}

fn h(road: &Road, x: f64, y: f64) -> f64 {
    road.height_m(x, y).expect("finite query")
}

fn normal(road: &Road, x: f64, y: f64) -> Vector {
    road.contact_below(Vector::new(x, y, 1.0), f64::INFINITY)
        .expect("surface")
        .normal_in_world
}

#[test]
fn cosine_bump_on_the_left_track() {
    // 5 cm high, 0.5 m long, from x = 10 m.
    let (obs, road) = build(vec![Obstacle::cosine_bump(
        TrackSelection::Left,
        10.0,
        0.5,
        0.05,
    )]);
    let (yl, yr) = (0.8, -0.8);
    // Peak at the middle, half height at the quarter points (both on samples).
    assert!((h(&road, 10.25, yl) - 0.05).abs() < 1e-12);
    assert!((h(&road, 10.125, yl) - 0.025).abs() < 1e-12);
    assert!((h(&road, 10.375, yl) - 0.025).abs() < 1e-12);
    // Extent: zero at and beyond both ends.
    for x in [9.0, 9.99, 10.0, 10.5, 10.51, 12.0] {
        assert!(
            h(&road, x, yl).abs() < 1e-12,
            "x = {x}: {}",
            h(&road, x, yl)
        );
    }
    // First sample inside: H·(1 − cos(2π·0.02))/2.
    let first = 0.025 * (1.0 - (std::f64::consts::TAU * 0.02).cos());
    assert!((h(&road, 10.01, yl) - first).abs() < 1e-12);
    // The whole strip carries it; the right track reads flat.
    assert!((h(&road, 10.25, 0.62) - 0.05).abs() < 1e-12);
    assert!((h(&road, 10.25, 0.99) - 0.05).abs() < 1e-12);
    let mut x = 9.5;
    while x < 11.0 {
        assert!(h(&road, x, yr).abs() < 1e-12, "right track at x = {x}");
        assert!((normal(&road, x, yr) - Vector::Z).length() < 1e-12);
        assert_eq!(obs.profile_height_m(Track::Right, x), 0.0);
        x += 0.0007;
    }
    // Ideal shape, without the grid.
    let bump = obs.desc().obstacles[0];
    assert!((bump.height_m(10.25) - 0.05).abs() < 1e-15);
    assert_eq!(bump.height_m(10.6), 0.0);
}

#[test]
fn bump_flank_normal_matches_the_analytic_slope() {
    let (obs, road) = build(vec![Obstacle::cosine_bump(
        TrackSelection::Left,
        10.0,
        0.5,
        0.05,
    )]);
    // Steepest point x = 10.125, mid-cell between the samples at 10.12 and 10.13.
    let x = 10.125;
    let n = normal(&road, x, 0.8);
    // Analytic slope H·π/L·sin(2π(x − x0)/L) = 0.1π at the quarter point.
    let s = 0.05 * std::f64::consts::PI / 0.5;
    let expected = Vector::new(-s, 0.0, 1.0).normalize();
    // A secant over dx differs from the tangent by (2π dx/L)²/24 = 6.6e-4 relative.
    assert!((n - expected).length() < 3e-4, "{n:?} vs {expected:?}");
    // And exactly the secant of the two samples.
    let secant =
        (obs.profile_height_m(Track::Left, 10.13) - obs.profile_height_m(Track::Left, 10.12)) / DX;
    let exact = Vector::new(-secant, 0.0, 1.0).normalize();
    assert!((n - exact).length() < 1e-9, "{n:?} vs {exact:?}");
    assert!((n.length() - 1.0).abs() < 1e-12);
}

#[test]
fn step_up_across_both_tracks() {
    let (_, road) = build(vec![Obstacle::step(TrackSelection::Both, 20.0, 0.03)]);
    for y in [0.8, 0.0, -0.8, -1.0, 1.0] {
        assert!(h(&road, 19.9, y).abs() < 1e-12);
        assert!(h(&road, 19.99, y).abs() < 1e-12, "one cell before the step");
        assert!((h(&road, 19.995, y) - 0.015).abs() < 1e-12, "mid-ramp");
        assert!(
            (h(&road, 20.0, y) - 0.03).abs() < 1e-12,
            "full height at the step"
        );
        // Past the end of the grid the level continues.
        assert!((h(&road, 25.0, y) - 0.03).abs() < 1e-12);
        assert!((h(&road, 1.0e5, y) - 0.03).abs() < 1e-12);
    }
    // The ramp is one cell long: slope 0.03/0.01 = 3.
    let n = normal(&road, 19.995, 0.8);
    let expected = Vector::new(-3.0, 0.0, 1.0).normalize();
    assert!((n - expected).length() < 1e-9, "{n:?}");
    assert!((normal(&road, 1.0e5, 0.8) - Vector::Z).length() < 1e-12);
    // Off the lane the base stays flat.
    assert!(h(&road, 25.0, 1.2).abs() < 1e-12);
    assert!(h(&road, 25.0, -3.0).abs() < 1e-12);
}

#[test]
fn step_down_on_one_track() {
    let (obs, road) = build(vec![Obstacle::step(TrackSelection::Left, 3.0, -0.04)]);
    assert!((h(&road, 3.5, 0.8) + 0.04).abs() < 1e-12);
    assert!((obs.profile_height_m(Track::Left, 50.0) + 0.04).abs() < 1e-12);
    assert!(h(&road, 3.5, -0.8).abs() < 1e-12);
    assert!(h(&road, 2.9, 0.8).abs() < 1e-12);
}

#[test]
fn potholes_have_their_depth() {
    let (obs, road) = build(vec![
        Obstacle::cosine_pothole(TrackSelection::Right, 5.0, 0.4, 0.04),
        Obstacle {
            shape: ObstacleShape::Pothole {
                start_x_m: 7.0,
                length_m: 0.3,
                depth_m: 0.06,
                profile: LongitudinalProfile::Rectangular,
            },
            track: TrackSelection::Right,
        },
    ]);
    let y = -0.8;
    // Cosine: deepest at the middle.
    assert!((h(&road, 5.2, y) + 0.04).abs() < 1e-12);
    let deepest = (0..=40)
        .map(|k| h(&road, 5.0 + 0.01 * f64::from(k), y))
        .fold(f64::INFINITY, f64::min);
    assert!((deepest + 0.04).abs() < 1e-12);
    assert!(h(&road, 5.0, y).abs() < 1e-12 && h(&road, 5.4, y).abs() < 1e-12);
    // Rectangular: full depth over [7.0, 7.3], ramps one cell outside.
    for x in [7.0, 7.1, 7.155, 7.3] {
        assert!((h(&road, x, y) + 0.06).abs() < 1e-12, "x = {x}");
    }
    assert!(h(&road, 6.99, y).abs() < 1e-12);
    assert!(h(&road, 7.31, y).abs() < 1e-12);
    assert!((h(&road, 6.995, y) + 0.03).abs() < 1e-12);
    // The left track is untouched.
    assert!(h(&road, 5.2, 0.8).abs() < 1e-12);
    assert!(h(&road, 7.1, 0.8).abs() < 1e-12);
    assert_eq!(obs.profile_height_m(Track::Left, 7.1), 0.0);
    assert!((obs.profile_height_m(Track::Right, 7.1) + 0.06).abs() < 1e-12);
}

#[test]
fn rectangular_bump_plateau_and_superposition() {
    let (_, road) = build(vec![
        Obstacle {
            shape: ObstacleShape::Bump {
                start_x_m: 2.0,
                length_m: 1.0,
                height_m: 0.02,
                profile: LongitudinalProfile::Rectangular,
            },
            track: TrackSelection::Left,
        },
        Obstacle::cosine_bump(TrackSelection::Left, 2.25, 0.5, 0.01),
    ]);
    assert!((h(&road, 2.1, 0.8) - 0.02).abs() < 1e-12);
    assert!((h(&road, 2.5, 0.8) - 0.03).abs() < 1e-12, "heights add");
    assert!((h(&road, 3.0, 0.8) - 0.02).abs() < 1e-12);
    assert!(h(&road, 3.01, 0.8).abs() < 1e-12);
}

#[test]
fn lateral_edge_is_a_cosine_taper() {
    // A long plateau (step up on the left track): across it, h depends on y only.
    let (_, road) = build(vec![Obstacle::step(TrackSelection::Left, 1.0, 0.02)]);
    let tracks = TrackLayout::default(); // strip 0.6–1.0 m, taper 0.1 m
    let x = 1.5;
    assert!((h(&road, x, 1.0) - 0.02).abs() < 1e-12, "on the strip edge");
    assert!(
        (h(&road, x, 1.05) - 0.01).abs() < 1e-12,
        "half-way down the taper"
    );
    assert!((h(&road, x, 0.55) - 0.01).abs() < 1e-12, "inner taper");
    assert!(h(&road, x, 1.1).abs() < 1e-12);
    assert!(h(&road, x, 0.0).abs() < 1e-12);
    // Rows every 0.05 m: between rows 1.00 and 1.05 the surface is a plane of slope
    // (0.01 − 0.02)/0.05 = −0.2 along y, so the normal leans towards +y.
    let n = normal(&road, x + 0.003, 1.02);
    let expected = Vector::new(0.0, 0.2, 1.0).normalize();
    assert!((n - expected).length() < 1e-9, "{n:?}");
    assert_eq!(tracks.centre_y_m(Track::Left), 0.8);
}

#[test]
fn both_tracks_span_the_lane() {
    let (_, road) = build(vec![Obstacle::cosine_bump(
        TrackSelection::Both,
        4.0,
        0.4,
        0.1,
    )]);
    for y in [-1.0, -0.8, 0.0, 0.8, 1.0] {
        assert!((h(&road, 4.2, y) - 0.1).abs() < 1e-12, "y = {y}");
    }
    assert!((h(&road, 4.2, 1.05) - 0.05).abs() < 1e-12);
    assert!(h(&road, 4.2, 1.1).abs() < 1e-12);
    assert!(h(&road, 4.2, -1.5).abs() < 1e-12);
    assert!(h(&road, 4.2, 30.0).abs() < 1e-12, "off the grid laterally");
}

#[test]
fn profile_matches_the_surface_along_the_track_centres() {
    let (obs, road) = build(vec![
        Obstacle::cosine_bump(TrackSelection::Left, 1.0, 0.35, 0.04),
        Obstacle::cosine_pothole(TrackSelection::Right, 1.1, 0.3, 0.02),
        Obstacle::step(TrackSelection::Both, 2.0, -0.01),
    ]);
    let mut x = 0.0;
    while x < 3.0 {
        for track in [Track::Left, Track::Right] {
            let y = if track == Track::Left { 0.8 } else { -0.8 };
            let p = obs.profile_height_m(track, x);
            assert!((h(&road, x, y) - p).abs() < 1e-12, "{track:?} at x = {x}");
            assert_eq!(road.profile_height_m(track, x), p);
        }
        x += 0.00317;
    }
}
