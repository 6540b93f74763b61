//! A compiled scenario: the vehicle model, the road, the driver, the valve policy and the run's
//! settings, all validated, in SI units and radians. Immutable; shared across runs with `Arc`.

use std::path::{Path, PathBuf};

use airride_driver::{
    Driver, DriverError, Interpolation, LateralControl, LongitudinalControl, PurePursuit,
    PurePursuitParams, SpeedController, SpeedControllerParams, TimeTable, Turn,
};
use airride_road::{
    FlatRoadDesc, Iso8608Class, Iso8608RoadDesc, LongitudinalProfile, Obstacle, ObstacleRoadDesc,
    ObstacleShape, Road, RoadDesc, TrackCorrelation, TrackLayout, TrackSelection,
};
use airride_spec::{
    CorrelationSpec, InterpolationSpec, LoadedScenario, ObstacleProfileSpec, ObstacleSpec,
    PathSpec, RoadSpec, ScenarioFile, SpecError, SpeedInputSpec, SteeringInputSpec, TableSpec,
    TrackSpec, TurnSpec, ValveModeSpec,
};

use crate::corner::PerCorner;
use crate::error::SimError;
use crate::sensors::SensorReadings;
use crate::vehicle::VehicleModel;

/// What the valves do. The handling controllers plug in here; they read only sensor readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValvePolicy {
    /// Every valve always open (soft) or always closed (hard).
    Passive {
        /// True for open.
        open: bool,
    },
}

impl ValvePolicy {
    /// The valve states the car starts with.
    pub fn initial_open(&self) -> PerCorner<bool> {
        match *self {
            ValvePolicy::Passive { open } => PerCorner([open; 4]),
        }
    }

    /// The valve commands for this step, from the ECU's readings.
    pub fn command(&self, _readings: &SensorReadings) -> PerCorner<bool> {
        match *self {
            ValvePolicy::Passive { open } => PerCorner([open; 4]),
        }
    }

    /// A short name for summaries and file names: `soft`, `hard`.
    pub fn name(&self) -> &'static str {
        match *self {
            ValvePolicy::Passive { open: true } => "soft",
            ValvePolicy::Passive { open: false } => "hard",
        }
    }
}

/// Where the car starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// CoG position on the road plane [m].
    pub position_xy_m: [f64; 2],
    /// Heading [rad].
    pub yaw_rad: f64,
    /// Forward speed [m/s].
    pub speed_mps: f64,
    /// Vertical velocity of the body [m/s], positive up.
    pub vertical_velocity_mps: f64,
}

/// The compiled scenario.
#[derive(Debug, Clone)]
pub struct RunModel {
    /// The scenario's name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// The scenario file.
    pub scenario_path: PathBuf,
    /// The vehicle.
    pub vehicle: VehicleModel,
    /// The road.
    pub road: Road,
    /// The driver.
    pub driver: Driver,
    /// The path the driver follows, if any (for drawing).
    pub path: Option<airride_driver::Path>,
    /// Gates of a double lane change, if any (for drawing and checks).
    pub gates: Vec<airride_driver::Gate>,
    /// What the valves do.
    pub valves: ValvePolicy,
    /// Simulated time [s].
    pub duration_secs: f64,
    /// Integration step [s].
    pub step_secs: f64,
    /// Seed of every random number in the run.
    pub seed: u64,
    /// Where the car starts.
    pub initial: InitialState,
    /// Record every n-th step.
    pub record_every_steps: u32,
    /// The CSV the scenario asks for (resolved against the scenario file), if any.
    pub csv_path: Option<PathBuf>,
}

impl RunModel {
    /// Reads, checks and compiles the scenario at `path` with `key=value` overrides.
    pub fn load(path: &Path, overrides: &[(String, String)]) -> Result<Self, SimError> {
        let loaded = ScenarioFile::load(path, overrides)?;
        Self::compile(&loaded)
    }

    /// Compiles a loaded scenario and its vehicle.
    pub fn compile(loaded: &LoadedScenario) -> Result<Self, SimError> {
        let vehicle = VehicleModel::compile(&loaded.vehicle)?;
        Self::compile_with(loaded, vehicle)
    }

    /// Compiles a loaded scenario for an already compiled vehicle.
    pub fn compile_with(loaded: &LoadedScenario, vehicle: VehicleModel) -> Result<Self, SimError> {
        let file = &loaded.file;
        let path = loaded.path.as_path();
        let road = build_road(&file.road, file.seed, path, &vehicle)?;
        let initial = InitialState {
            position_xy_m: [file.initial.x_m, file.initial.y_m],
            yaw_rad: file.initial.yaw_deg.to_radians(),
            speed_mps: file.initial.speed_kmh / 3.6,
            vertical_velocity_mps: file.initial.vertical_velocity_mps,
        };
        let (driver, driver_path, gates) = build_driver(file, path, &vehicle, &initial)?;
        let valves = match file.valves {
            ValveModeSpec::Soft => ValvePolicy::Passive { open: true },
            ValveModeSpec::Hard => ValvePolicy::Passive { open: false },
        };
        Ok(Self {
            name: file.name.clone(),
            description: file.description.clone(),
            scenario_path: loaded.path.clone(),
            vehicle,
            road,
            driver,
            path: driver_path,
            gates,
            valves,
            duration_secs: file.duration_secs,
            step_secs: file.step_secs,
            seed: file.seed,
            initial,
            record_every_steps: file.output.every_steps.unwrap_or(1),
            csv_path: file
                .output
                .csv
                .as_ref()
                .map(|p| airride_spec::resolve(path, p)),
        })
    }

    /// The same run with another valve policy.
    pub fn with_valves(&self, valves: ValvePolicy) -> Self {
        Self {
            valves,
            ..self.clone()
        }
    }
}

fn invalid(path: &Path, field: impl Into<String>, rule: impl Into<String>) -> SimError {
    SimError::Spec(SpecError::invalid(path, field, rule))
}

fn build_road(
    spec: &RoadSpec,
    seed: u64,
    path: &Path,
    vehicle: &VehicleModel,
) -> Result<Road, SimError> {
    // The wheel tracks sit under the wheels: ±half the track width.
    let half_track = 0.5 * vehicle.track_m;
    let tracks = TrackLayout {
        left_centre_y_m: half_track,
        right_centre_y_m: -half_track,
        ..TrackLayout::default()
    };
    let track = |t: TrackSpec| match t {
        TrackSpec::Left => TrackSelection::Left,
        TrackSpec::Right => TrackSelection::Right,
        TrackSpec::Both => TrackSelection::Both,
    };
    let profile = |p: ObstacleProfileSpec| match p {
        ObstacleProfileSpec::Cosine => LongitudinalProfile::Cosine,
        ObstacleProfileSpec::Rectangular => LongitudinalProfile::Rectangular,
    };
    let desc = match spec {
        RoadSpec::Flat { friction } => RoadDesc::Flat(FlatRoadDesc {
            height_m: 0.0,
            friction: *friction,
        }),
        RoadSpec::Obstacles {
            friction,
            obstacles,
        } => RoadDesc::Obstacles(ObstacleRoadDesc {
            obstacles: obstacles
                .iter()
                .map(|o| match *o {
                    ObstacleSpec::Bump {
                        start_x_m,
                        length_m,
                        height_m,
                        track: t,
                        profile: p,
                    } => Obstacle {
                        shape: ObstacleShape::Bump {
                            start_x_m,
                            length_m,
                            height_m,
                            profile: profile(p),
                        },
                        track: track(t),
                    },
                    ObstacleSpec::Pothole {
                        start_x_m,
                        length_m,
                        depth_m,
                        track: t,
                        profile: p,
                    } => Obstacle {
                        shape: ObstacleShape::Pothole {
                            start_x_m,
                            length_m,
                            depth_m,
                            profile: profile(p),
                        },
                        track: track(t),
                    },
                    ObstacleSpec::Step {
                        x_m,
                        height_m,
                        track: t,
                    } => Obstacle {
                        shape: ObstacleShape::Step { x_m, height_m },
                        track: track(t),
                    },
                })
                .collect(),
            tracks,
            friction: *friction,
            ..ObstacleRoadDesc::default()
        }),
        RoadSpec::Iso8608 {
            class,
            seed: road_seed,
            friction,
            start_x_m,
            length_m,
            correlation,
            band_cycles_per_m,
        } => {
            let letter = class.chars().next().unwrap_or('?');
            let class = Iso8608Class::from_letter(letter)
                .map_err(|e| invalid(path, "road.class", e.to_string()))?;
            let defaults = Iso8608RoadDesc::default();
            let [n1, n2] = band_cycles_per_m.unwrap_or([
                defaults.spatial_frequency_min_cycles_per_m,
                defaults.spatial_frequency_max_cycles_per_m,
            ]);
            RoadDesc::Iso8608(Iso8608RoadDesc {
                class,
                seed: road_seed.unwrap_or(seed),
                spatial_frequency_min_cycles_per_m: n1,
                spatial_frequency_max_cycles_per_m: n2,
                correlation: match correlation {
                    CorrelationSpec::Independent => TrackCorrelation::Independent,
                    CorrelationSpec::Identical => TrackCorrelation::Identical,
                    CorrelationSpec::Coefficient(rho) => TrackCorrelation::Partial(*rho),
                },
                tracks,
                x_start_m: *start_x_m,
                length_m: *length_m,
                friction: *friction,
                ..defaults
            })
        }
    };
    desc.build()
        .map_err(|e| invalid(path, "road", e.to_string()))
}

fn table(spec: &TableSpec, scale: f64) -> Result<TimeTable, DriverError> {
    TimeTable::new(
        spec.times_s.clone(),
        spec.values.iter().map(|v| v * scale).collect(),
        match spec.interpolation {
            InterpolationSpec::Linear => Interpolation::Linear,
            InterpolationSpec::Step => Interpolation::Step,
        },
    )
}

type BuiltDriver = (
    Driver,
    Option<airride_driver::Path>,
    Vec<airride_driver::Gate>,
);

fn build_driver(
    file: &ScenarioFile,
    path: &Path,
    vehicle: &VehicleModel,
    initial: &InitialState,
) -> Result<BuiltDriver, SimError> {
    let err = |prefix: &str| {
        let path = path.to_owned();
        let prefix = prefix.to_owned();
        move |e: DriverError| {
            let field = format!("{prefix}.{}", e.field());
            SimError::Spec(SpecError::invalid(&path, field, e.to_string()))
        }
    };
    let deg = 1f64.to_radians();
    let mut gates = Vec::new();
    let mut driver_path = None;
    let lateral = match &file.driver.steering {
        SteeringInputSpec::Fixed { steering_wheel_deg } => LateralControl::OpenLoop(
            TimeTable::constant(steering_wheel_deg * deg).map_err(err("driver.steering"))?,
        ),
        SteeringInputSpec::Table(t) => {
            LateralControl::OpenLoop(table(t, deg).map_err(err("driver.steering"))?)
        }
        SteeringInputSpec::Step {
            start_s,
            ramp_secs,
            steering_wheel_deg,
        } => LateralControl::OpenLoop(
            airride_driver::step_steer(*start_s, *ramp_secs, steering_wheel_deg * deg)
                .map_err(err("driver.steering"))?,
        ),
        SteeringInputSpec::SineWithDwell {
            start_s,
            frequency_hz,
            steering_wheel_deg,
            dwell_secs,
        } => LateralControl::OpenLoop(
            airride_driver::sine_with_dwell(
                *frequency_hz,
                steering_wheel_deg * deg,
                *dwell_secs,
                *start_s,
            )
            .map_err(err("driver.steering"))?,
        ),
        SteeringInputSpec::Chicane {
            start_s,
            steering_wheel_deg,
            hold_secs,
            ramp_secs,
            phases,
        } => LateralControl::OpenLoop(
            airride_driver::chicane(
                *start_s,
                steering_wheel_deg * deg,
                *hold_secs,
                *phases as usize,
                *ramp_secs,
            )
            .map_err(err("driver.steering"))?,
        ),
        SteeringInputSpec::Path {
            path: p,
            lookahead_min_m,
            lookahead_time_secs,
            steering_lag_secs,
        } => {
            let rear_axle = vehicle.rear_axle_in_chassis();
            let (s, c) = initial.yaw_rad.sin_cos();
            let start = [
                initial.position_xy_m[0] + c * rear_axle.x - s * rear_axle.y,
                initial.position_xy_m[1] + s * rear_axle.x + c * rear_axle.y,
            ];
            let route = match *p {
                PathSpec::Straight { y_m } => {
                    airride_driver::Path::line([start[0], y_m], initial.yaw_rad)
                }
                PathSpec::Circle { radius_m, turn } => {
                    let (turn, side) = match turn {
                        TurnSpec::Left => (Turn::Left, 1.0),
                        TurnSpec::Right => (Turn::Right, -1.0),
                    };
                    let centre = [
                        start[0] - side * radius_m * s,
                        start[1] + side * radius_m * c,
                    ];
                    airride_driver::Path::circle(centre, radius_m, turn)
                }
                PathSpec::DoubleLaneChange {
                    start_x_m,
                    vehicle_width_m,
                } => {
                    let mut params = airride_driver::DoubleLaneChangeParams::new(vehicle_width_m);
                    params.entry_xy_m = [start_x_m, initial.position_xy_m[1]];
                    // From the car's rear axle at the start to the entry gate.
                    params.lead_in_m = (start_x_m - start[0]).max(0.0);
                    let dlc = airride_driver::iso3888_1_double_lane_change(&params)
                        .map_err(err("driver.steering.path"))?;
                    gates = dlc.gates().to_vec();
                    Ok(dlc.path().clone())
                }
            }
            .map_err(err("driver.steering.path"))?;
            let mut params = PurePursuitParams::new(vehicle.wheelbase_m, vehicle.steering.ratio);
            params.max_steering_wheel_rad = vehicle.steering.max_steering_wheel_rad;
            if let Some(v) = lookahead_min_m {
                params.lookahead_min_m = *v;
            }
            if let Some(v) = lookahead_time_secs {
                params.lookahead_time_s = *v;
            }
            if let Some(v) = steering_lag_secs {
                params.lag_time_constant_s = *v;
            }
            let follower = PurePursuit::new(params).map_err(err("driver.steering"))?;
            driver_path = Some(route.clone());
            LateralControl::FollowPath {
                path: route,
                follower,
            }
        }
    };
    let zero = || TimeTable::constant(0.0);
    let longitudinal = match &file.driver.speed {
        SpeedInputSpec::Pedals { throttle, brake } => LongitudinalControl::OpenLoop {
            throttle: match throttle {
                Some(t) => table(t, 1.0),
                None => zero(),
            }
            .map_err(err("driver.speed.throttle"))?,
            brake: match brake {
                Some(t) => table(t, 1.0),
                None => zero(),
            }
            .map_err(err("driver.speed.brake"))?,
        },
        SpeedInputSpec::Hold {
            target_kmh,
            target_profile_kmh,
            brake,
        } => {
            let target = match (target_kmh, target_profile_kmh) {
                (Some(v), _) => TimeTable::constant(v / 3.6),
                (None, Some(t)) => table(t, 1.0 / 3.6),
                (None, None) => {
                    return Err(invalid(
                        path,
                        "driver.speed",
                        "needs `target_kmh` or `target_profile_kmh`",
                    ));
                }
            }
            .map_err(err("driver.speed"))?;
            let speed =
                SpeedController::new(target, speed_params(vehicle)).map_err(err("driver.speed"))?;
            // A brake table overrides the speed controller wherever it is above zero
            // (braking in a turn); the controller resumes where it left off.
            let brake_override = brake
                .as_ref()
                .map(|b| table(b, 1.0))
                .transpose()
                .map_err(err("driver.speed.brake"))?;
            LongitudinalControl::HoldSpeed {
                speed,
                brake_override,
            }
        }
    };
    let driver = Driver::new(lateral, longitudinal).map_err(err("driver"))?;
    Ok((driver, driver_path, gates))
}

/// Speed-controller gains for this car: the plant's full-throttle and full-brake accelerations
/// follow from its torques, mass and wheel radius.
fn speed_params(vehicle: &VehicleModel) -> SpeedControllerParams {
    let radius = vehicle.tire.unloaded_radius_m;
    SpeedControllerParams {
        full_throttle_accel_mps2: vehicle.drive.max_wheel_torque_nm
            / radius
            / vehicle.total_mass_kg,
        full_brake_decel_mps2: (vehicle.brakes.max_torque_nm / radius / vehicle.total_mass_kg)
            .min(9.81),
        ..SpeedControllerParams::default()
    }
}
