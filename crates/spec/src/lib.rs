//! airride's file formats: the vehicle file and the scenario file.
//!
//! Parse, then check, then compile: this crate reads TOML into typed structs (unknown fields
//! are errors), applies `key=value` overrides, and checks every rule that can be seen in the
//! file alone. Every error names the file, the field and the rule. Compiling the checked files
//! into a model — converting units, reading the URDF, validating the physics parameters — is
//! the simulator's job; physics code never sees TOML.
//!
//! Units at this edge: SI with the unit in the field name, except speeds in km/h (`_kmh`) and
//! angles in degrees (`_deg`).

mod error;
mod load;
mod scenario;
mod vehicle;

pub use error::{Checker, SpecError};
pub use load::{read_table, resolve, set_override};
pub use scenario::{
    ControllerSpec, CorrelationSpec, DriverSpec, InitialSpec, InterpolationSpec, LoadedScenario,
    MAX_DURATION_SECS, ObstacleProfileSpec, ObstacleSpec, OutputSpec, PathSpec, RoadSpec,
    ScenarioFile, SpeedInputSpec, SteeringInputSpec, TableSpec, TrackSpec, TurnSpec, ValveModeSpec,
};
pub use vehicle::{
    AirSpringSpec, BrakeSpec, CornerNames, DamperSpec, DriveLayoutSpec, DriveSpec, EcuSpec,
    EndStopSpec, ImuSpec, JointNames, LoadedVehicle, SensorSpec, SteeringSpec, TireModelSpec,
    TireSpec, ValveFlowSpec, ValveSpec, VehicleFile,
};
