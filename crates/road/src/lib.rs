//! Road surfaces (flat, obstacles, ISO 8608 random) on parry3d geometry: pure physics.
//!
//! # Surfaces
//!
//! [`Road`] is one of a closed set, each built and validated from a plain description
//! ([`RoadDesc`], or the per-surface `*Desc::build()`), every one with a road-wide tire–road
//! friction coefficient μ:
//!
//! * [`FlatRoad`] — the rigid plane z = h, a parry `HalfSpace`.
//! * [`ObstacleRoad`] — cosine or rectangular bumps and potholes and up/down steps on the left
//!   track, the right track or across both (see [`ObstacleRoadDesc`]),
//!   sampled into a parry `HeightField`.
//! * [`RandomRoad`] — an ISO 8608 class A–H profile synthesised from a seed by a sum of
//!   cosines, two tracks independent, identical or partly correlated, sampled into a parry
//!   `HeightField` (see [`Iso8608RoadDesc`] and the synthesis notes below).
//!
//! # Frames and units
//!
//! World frame ISO 8855: x forward along the road, y to the left, z up. SI units throughout
//! (m, cycles/m for spatial frequencies); field names carry the unit where it could be
//! ambiguous. The two wheel tracks are strips along x at `y = ±0.8 m` by default
//! ([`TrackLayout`]); each strip carries its track's profile unchanged across its width.
//! parry's height field keeps heights along its local y: [`RoadHeightField`] documents the
//! rotation between the two frames and what the surface does off the sampled patch (the
//! boundary heights continue outward, so the surface is continuous and defined everywhere).
//!
//! # Query
//!
//! [`Road::contact_below`] casts a ray straight down through parry from above the whole
//! road and returns the surface point, the upward unit normal, the height and μ
//! ([`RoadContact`]); it allocates nothing and never panics (non-finite input gives `None`).
//! [`Road::height_m`] is the same query reduced to the height, and `profile_height_m` gives
//! the profile along a track centre without parry, for plots and tests.
//!
//! ```
//! use airride_road::{Iso8608Class, Iso8608RoadDesc, Road, RoadDesc, Track, Vector};
//!
//! let road = Road::new(&RoadDesc::Iso8608(Iso8608RoadDesc {
//!     class: Iso8608Class::C,
//!     seed: 7,
//!     length_m: 200.0,
//!     ..Default::default()
//! }))?;
//! // A wheel centre 0.3 m above the left track, 50 m down the road.
//! let contact = road
//!     .contact_below(Vector::new(50.0, 0.8, 0.3), 1.0)
//!     .expect("the road is within 1 m below");
//! assert!((contact.normal_in_world.length() - 1.0).abs() < 1e-12);
//! assert!((contact.height_m - road.profile_height_m(Track::Left, 50.0)).abs() < 1e-9);
//! assert_eq!(contact.friction, 1.0);
//! # Ok::<(), airride_road::RoadError>(())
//! ```
//!
//! # ISO 8608 synthesis
//!
//! `G_d(n) = G_d(n0)·(n/n0)^−2` with n0 = 0.1 cycles/m; `h(x) = Σ A_i cos(2π n_i x + ψ_i)`
//! over N equal-ratio bins of the band `[n1, n2]`, `n_i` the bin's geometric-mean frequency
//! and `A_i = √(2 G_d(n_i) Δn_i)`, which makes `Σ A_i²/2` equal the analytic variance
//! `G_d(n0)·n0²·(1/n1 − 1/n2)` (class C over 0.05–10 cycles/m: σ ≈ 7.1 mm). The phases come
//! from a seeded ChaCha20 stream converted to `[0, 2π)` by plain bit arithmetic. The right
//! track is `ρ·h_L + √(1 − ρ²)·h_I`.
//!
//! # Determinism
//!
//! A description (seed included) gives the same road bit for bit on one platform and build,
//! whatever the number of threads, but not across platforms: the cosines and powers are the
//! standard library's, whose last bits depend on the platform's math library.
//!
//! This crate knows nothing of vehicles, files or logging.

mod contact;
mod error;
mod flat;
mod height_field;
mod iso8608;
mod obstacles;
mod tracks;

pub use contact::{RAY_START_CLEARANCE_M, Road, RoadContact, RoadDesc};
pub use error::{MAX_COORDINATE_M, MAX_GRID_SAMPLES, MIN_SPACING_M, RoadError};
pub use flat::{FlatRoad, FlatRoadDesc};
pub use height_field::RoadHeightField;
pub use iso8608::{
    ISO8608_REFERENCE_SPATIAL_FREQUENCY_CYCLES_PER_M, Iso8608Class, Iso8608RoadDesc,
    MAX_SPECTRAL_COMPONENTS, MAX_SYNTHESIS_TERMS, RandomProfile, RandomRoad, SpectralBin,
    TrackCorrelation, Wave,
};
pub use obstacles::{LongitudinalProfile, Obstacle, ObstacleRoad, ObstacleRoadDesc, ObstacleShape};
pub use parry3d_f64::math::Vector;
pub use tracks::{Track, TrackLayout, TrackSelection};
