//! No panic and a documented answer for any query point, on every surface.

use airride_road::{
    FlatRoadDesc, Iso8608Class, Iso8608RoadDesc, Obstacle, ObstacleRoadDesc, Road, RoadDesc, Track,
    TrackSelection, Vector,
};

fn roads() -> Vec<Road> {
    let flat = RoadDesc::Flat(FlatRoadDesc::default());
    let obstacles = RoadDesc::Obstacles(ObstacleRoadDesc {
        obstacles: vec![
            Obstacle::cosine_bump(TrackSelection::Left, 5.0, 0.5, 0.05),
            Obstacle::step(TrackSelection::Both, 8.0, 0.02),
        ],
        ..Default::default()
    });
    let random = RoadDesc::Iso8608(Iso8608RoadDesc {
        class: Iso8608Class::E,
        length_m: 40.0,
        ..Default::default()
    });
    [flat, obstacles, random]
        .iter()
        .map(|d| Road::new(d).expect("valid road"))
        .collect()
}

#[test]
fn non_finite_input_gives_none() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for road in roads() {
        for &b in &bad {
            assert!(road.contact_below(Vector::new(b, 0.8, 0.3), 1.0).is_none());
            assert!(road.contact_below(Vector::new(1.0, b, 0.3), 1.0).is_none());
            assert!(road.contact_below(Vector::new(1.0, 0.8, b), 1.0).is_none());
            assert!(road.height_m(b, 0.0).is_none());
            assert!(road.height_m(0.0, b).is_none());
        }
        assert!(
            road.contact_below(Vector::new(1.0, 0.8, 0.3), f64::NAN)
                .is_none()
        );
        assert!(
            road.contact_below(Vector::new(1.0, 0.8, 0.3), -1e-3)
                .is_none()
        );
        assert!(road.profile_height_m(Track::Left, f64::NAN).is_nan());
        assert!(
            road.profile_height_m(Track::Right, f64::INFINITY)
                .is_finite()
        );
    }
}

#[test]
fn far_off_the_road_is_answered() {
    let far = [
        (-1.0e6, 0.0),
        (1.0e6, 0.8),
        (10.0, 1.0e6),
        (10.0, -1.0e6),
        (1.0e300, -1.0e300),
        (-1.0e300, 1.0e300),
    ];
    for road in roads() {
        let top = road.max_height_m();
        for &(x, y) in &far {
            let c = road
                .contact_below(Vector::new(x, y, top + 0.5), f64::INFINITY)
                .expect("the boundary continues");
            assert!(c.height_m.is_finite());
            assert!((c.normal_in_world.length() - 1.0).abs() < 1e-12);
            assert!(c.normal_in_world.z > 0.0);
            assert_eq!(road.height_m(x, y), Some(c.height_m));
        }
    }
}

/// Points on vertices, on cell edges, on diagonals and at random: the vertical ray always
/// finds the surface (a ray through an edge may slip between two triangles by rounding; the
/// query retries it inside the cell).
#[test]
fn every_point_on_the_grid_finds_the_surface() {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for road in roads() {
        let grid = match &road {
            Road::Flat(_) => continue,
            Road::Obstacles(r) => r.grid().clone(),
            Road::Random(r) => r.grid().clone(),
        };
        let (x0, x1) = grid.x_range_m();
        let (y0, y1) = grid.y_range_m();
        let (dx, dy) = (grid.spacing_m(), grid.lateral_spacing_m());
        for n in 0..200_000 {
            let (u, v) = (next(), next());
            let (mut x, mut y) = (x0 + u * (x1 - x0), y0 + v * (y1 - y0));
            match n % 4 {
                0 => {
                    x = x0 + ((x - x0) / dx).round() * dx;
                    y = y0 + ((y - y0) / dy).round() * dy;
                }
                1 => x = x0 + ((x - x0) / dx).round() * dx,
                2 => y = y0 + ((y - y0) / dy).round() * dy,
                _ => {}
            }
            let c = road
                .contact_below(Vector::new(x, y, 10.0), f64::INFINITY)
                .unwrap_or_else(|| panic!("no surface at ({x}, {y})"));
            assert!((c.normal_in_world.length() - 1.0).abs() < 1e-12);
            assert!(c.normal_in_world.z > 0.0);
        }
    }
}
