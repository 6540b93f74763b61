//! The `Struts` stage: strut forces. Each corner's valve acts on the spring at this step's
//! stroke, then
//! the spring, damper and end-stop forces are evaluated (`docs/model/air-spring.md`, "The
//! bracketed implicit update": the stroke used for the volume is the one the mechanics just
//! produced).

use airride_spring::{AirSpringState, StrutForces};

use crate::corner::{Corner, PerCorner};
use crate::kinematics::Kinematics;
use crate::vehicle::VehicleModel;

/// Advances every air spring by `dt_secs` with the valve commands and returns the strut forces
/// (positive pushing body and wheel apart).
pub fn strut_forces(
    model: &VehicleModel,
    kin: &Kinematics,
    springs: &mut PerCorner<AirSpringState>,
    valve_open: &PerCorner<bool>,
    dt_secs: f64,
) -> PerCorner<StrutForces> {
    PerCorner::from_fn(|c: Corner| {
        let strut = &model.struts[c];
        let k = &kin.corners[c];
        strut
            .spring
            .step(&mut springs[c], k.stroke_m, valve_open[c], dt_secs);
        strut.forces(&springs[c], k.stroke_m, k.stroke_rate_mps)
    })
}
