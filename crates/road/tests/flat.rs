//! Contact on a flat road.

use airride_road::{FlatRoadDesc, Road, RoadDesc, Track, Vector};

fn road() -> Road {
    Road::new(&RoadDesc::Flat(FlatRoadDesc {
        height_m: 0.3,
        friction: 0.9,
    }))
    .expect("valid flat road")
}

#[test]
fn contact_at_known_height() {
    let road = road();
    let c = road
        .contact_below(Vector::new(12.3, -4.5, 0.6), 1.0)
        .expect("surface 0.3 m below");
    assert!((c.height_m - 0.3).abs() < 1e-12, "{}", c.height_m);
    assert_eq!(c.point_in_world.x, 12.3);
    assert_eq!(c.point_in_world.y, -4.5);
    assert_eq!(c.point_in_world.z, c.height_m);
    assert_eq!(c.normal_in_world, Vector::new(0.0, 0.0, 1.0));
    assert_eq!(c.friction, 0.9);
    assert_eq!(road.friction(), 0.9);
    assert!((road.height_m(-7.0, 3.0).unwrap() - 0.3).abs() < 1e-12);
    assert_eq!(road.profile_height_m(Track::Left, 5.0), 0.3);
}

#[test]
fn penetrated_point_still_finds_the_surface() {
    let road = road();
    let c = road
        .contact_below(Vector::new(1.0, 0.0, -5.0), 0.0)
        .expect("the surface is above the point");
    assert!((c.height_m - 0.3).abs() < 1e-12);
    assert_eq!(c.normal_in_world, Vector::Z);
}

#[test]
fn max_distance_limits_the_search() {
    let road = road();
    assert!(
        road.contact_below(Vector::new(0.0, 0.0, 0.6), 0.2)
            .is_none()
    );
    assert!(
        road.contact_below(Vector::new(0.0, 0.0, 0.6), 0.31)
            .is_some()
    );
    assert!(
        road.contact_below(Vector::new(0.0, 0.0, 1e6), f64::INFINITY)
            .is_some()
    );
}

#[test]
fn far_from_the_origin() {
    let road = road();
    for &(x, y) in &[(1.0e7, -1.0e7), (-3.0e9, 2.0e5), (1.0e15, 0.0)] {
        let c = road
            .contact_below(Vector::new(x, y, 1.0), 10.0)
            .expect("infinite plane");
        assert!(
            (c.height_m - 0.3).abs() < 1e-9,
            "at ({x}, {y}): {}",
            c.height_m
        );
        assert_eq!(c.normal_in_world, Vector::Z);
    }
}
