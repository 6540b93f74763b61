//! The road as one closed set of surfaces, and the wheel–road contact query.

use parry3d_f64::math::Vector;

use crate::error::RoadError;
use crate::flat::{FlatRoad, FlatRoadDesc};
use crate::height_field::{RoadHeightField, SurfacePoint};
use crate::iso8608::{Iso8608RoadDesc, RandomRoad};
use crate::obstacles::{ObstacleRoad, ObstacleRoadDesc};
use crate::tracks::Track;

/// How far above the highest point of the road the contact ray starts (m). Every road surface
/// is single-valued in z, so starting above all of it finds the one surface point under any
/// query point: a wheel that has sunk into the road, however deep, still finds the surface
/// above it, and a point high above the road costs no precision.
pub const RAY_START_CLEARANCE_M: f64 = 1.0;

/// Where the road is under a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadContact {
    /// The surface point vertically below (or above) the query point: the query's x and y,
    /// the surface height as z (world, m).
    pub point_in_world: Vector,
    /// Unit surface normal there, pointing up out of the road (world).
    pub normal_in_world: Vector,
    /// Surface height, world z (m); equal to `point_in_world.z`.
    pub height_m: f64,
    /// Tire–road friction coefficient μ there.
    pub friction: f64,
}

/// Description of any road: build it with [`RoadDesc::build`] or [`Road::new`].
#[derive(Debug, Clone, PartialEq)]
pub enum RoadDesc {
    /// A flat plane.
    Flat(FlatRoadDesc),
    /// Discrete obstacles on a flat base.
    Obstacles(ObstacleRoadDesc),
    /// An ISO 8608 random profile.
    Iso8608(Iso8608RoadDesc),
}

impl RoadDesc {
    /// Checks every rule of the description without building anything.
    pub fn validate(&self) -> Result<(), RoadError> {
        match self {
            Self::Flat(d) => d.validate(),
            Self::Obstacles(d) => d.validate(),
            Self::Iso8608(d) => d.validate(),
        }
    }

    /// Validates the description and builds the road.
    pub fn build(&self) -> Result<Road, RoadError> {
        Ok(match self {
            Self::Flat(d) => Road::Flat(d.build()?),
            Self::Obstacles(d) => Road::Obstacles(d.build()?),
            Self::Iso8608(d) => Road::Random(d.build()?),
        })
    }
}

/// A road surface.
#[derive(Debug, Clone)]
pub enum Road {
    /// A flat plane (parry `HalfSpace`).
    Flat(FlatRoad),
    /// Discrete obstacles (parry `HeightField`).
    Obstacles(ObstacleRoad),
    /// An ISO 8608 random profile (parry `HeightField`).
    Random(RandomRoad),
}

impl From<FlatRoad> for Road {
    fn from(road: FlatRoad) -> Self {
        Self::Flat(road)
    }
}

impl From<ObstacleRoad> for Road {
    fn from(road: ObstacleRoad) -> Self {
        Self::Obstacles(road)
    }
}

impl From<RandomRoad> for Road {
    fn from(road: RandomRoad) -> Self {
        Self::Random(road)
    }
}

impl Road {
    /// Validates `desc` and builds the road.
    pub fn new(desc: &RoadDesc) -> Result<Self, RoadError> {
        desc.build()
    }

    /// The road-wide friction coefficient μ.
    pub fn friction(&self) -> f64 {
        match self {
            Self::Flat(r) => r.friction(),
            Self::Obstacles(r) => r.friction(),
            Self::Random(r) => r.friction(),
        }
    }

    /// The sampled patch behind an obstacle or random road (`None` for a flat road), e.g. to
    /// place its parry shape in a scene with [`RoadHeightField::pose`].
    pub fn grid(&self) -> Option<&RoadHeightField> {
        match self {
            Self::Flat(_) => None,
            Self::Obstacles(r) => Some(r.grid()),
            Self::Random(r) => Some(r.grid()),
        }
    }

    /// The highest point of the surface, world z (m).
    pub fn max_height_m(&self) -> f64 {
        match self {
            Self::Flat(r) => r.plane_height_m(),
            Self::Obstacles(r) => r.grid().height_range_m().1,
            Self::Random(r) => r.grid().height_range_m().1,
        }
    }

    /// The surface under the query point, by a ray cast straight down (−z) through parry.
    ///
    /// The ray starts [`RAY_START_CLEARANCE_M`] above the road's highest point (not at the
    /// query point), so a point below the surface (a wheel that has penetrated) gets the
    /// surface above it, at any depth. The contact is returned when the surface is no more
    /// than `max_distance_m` below the point (`height_m >= point.z − max_distance_m`);
    /// `max_distance_m = f64::INFINITY` accepts any distance.
    ///
    /// `None` when the surface is farther below, when a coordinate of the point is not finite
    /// or when `max_distance_m` is negative or NaN. Off a sampled grid the boundary heights
    /// continue outward (see [`RoadHeightField`]); never panics. Allocation-free.
    pub fn contact_below(
        &self,
        point_in_world: Vector,
        max_distance_m: f64,
    ) -> Option<RoadContact> {
        let p = point_in_world;
        if !(p.is_finite() && max_distance_m >= 0.0) {
            return None;
        }
        let top = self.max_height_m() + RAY_START_CLEARANCE_M;
        let surface = self.surface_at(p.x, p.y, top)?;
        if surface.height_m < p.z - max_distance_m {
            return None;
        }
        Some(RoadContact {
            point_in_world: Vector::new(p.x, p.y, surface.height_m),
            normal_in_world: surface.normal,
            height_m: surface.height_m,
            friction: self.friction(),
        })
    }

    /// The surface height at world `(x, y)` (m), through the same parry query as
    /// [`Self::contact_below`]. `None` only for a non-finite coordinate.
    pub fn height_m(&self, x: f64, y: f64) -> Option<f64> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let top = self.max_height_m() + RAY_START_CLEARANCE_M;
        self.surface_at(x, y, top).map(|s| s.height_m)
    }

    /// The surface height (world z, m) along the centre line of `track` at `x`, from the
    /// profile definition without parry. For a flat road, the plane height; NaN for a NaN `x`.
    pub fn profile_height_m(&self, track: Track, x: f64) -> f64 {
        match self {
            Self::Flat(r) => {
                if x.is_nan() {
                    f64::NAN
                } else {
                    r.plane_height_m()
                }
            }
            Self::Obstacles(r) => r.profile_height_m(track, x),
            Self::Random(r) => r.profile_height_m(track, x),
        }
    }

    fn surface_at(&self, x: f64, y: f64, top_z_m: f64) -> Option<SurfacePoint> {
        match self {
            Self::Flat(r) => r.surface_at(x, y, top_z_m),
            Self::Obstacles(r) => r.surface_at(x, y, top_z_m),
            Self::Random(r) => r.surface_at(x, y, top_z_m),
        }
    }
}
