//! Multichamber air spring (main + one switchable auxiliary chamber), damper and end stops:
//! pure physics for one suspension corner.
//!
//! * [`AirSpring`] — the spring compiled from [`AirSpringParams`] and the static corner load;
//!   [`AirSpringState`] — the air masses and the valve, the only things that advance in time.
//! * [`orifice`] — compressible flow through the valve port (subsonic, choked, laminar band).
//! * [`Damper`], [`EndStop`] — the parallel damper and the progressive stops at both ends.
//! * [`Strut`] — all of them for one corner, with the forces kept apart in [`StrutForces`].
//!
//! Conventions: SI units; pressures absolute; stroke z positive in compression, z = 0 the
//! design position; forces positive pushing body and wheel apart (on the body +F, on the wheel
//! −F along the strut axis). The model and its reference numbers are documented in
//! `docs/model/air-spring.md`: a mass-based, common-reference polytropic model that gives the
//! paper's stiffness k = n p A²/V, a kick at opening, no jump at closing and the shifted hard
//! map.
//!
//! This crate knows nothing of vehicles, files or logging.

mod air_spring;
mod damper;
mod end_stop;
mod error;
pub mod orifice;
mod params;
mod strut;

pub use air_spring::{AirSpring, AirSpringState};
pub use damper::Damper;
pub use end_stop::{EndStop, StopEnd};
pub use error::ParamError;
pub use orifice::FlowRegime;
pub use params::{AirSpringParams, ValveFlow, ValveParams};
pub use strut::{Strut, StrutForces};
