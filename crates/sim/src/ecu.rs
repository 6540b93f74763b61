//! What the suspension ECU makes of its sensors before the valve controller sees them.
//!
//! The IMU measures specific force in chassis axes, so body roll and pitch leak gravity into the
//! horizontal channels (a_y,meas = a_y cos φ + g sin φ: 0.7 m/s² at 4° of roll). The ECU removes
//! that with the body attitude it can estimate from its own stroke sensors: roll from the
//! left–right stroke difference across the track, pitch from the front–rear difference along the
//! wheelbase (tire deflection, which the strokes do not see, is left in: ~15 % of the angle).
//! The steering-wheel rate is the difference of successive steering-angle readings.

use crate::corner::Corner;
use crate::sensors::SensorReadings;
use crate::vehicle::{GRAVITY_MPS2, VehicleModel};

/// The signals the valve controller works on.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EcuSignals {
    /// Longitudinal acceleration, gravity removed by the stroke-based pitch [m/s²].
    pub ax_mps2: f64,
    /// Lateral acceleration, gravity removed by the stroke-based roll [m/s²].
    pub ay_mps2: f64,
    /// Steering-wheel rate [rad/s].
    pub steering_wheel_rate_radps: f64,
}

/// The ECU's memory: the last steering-angle reading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EcuState {
    last_steering_wheel_rad: Option<f64>,
}

impl EcuState {
    /// Processes one step's readings.
    pub fn process(
        &mut self,
        model: &VehicleModel,
        r: &SensorReadings,
        dt_secs: f64,
    ) -> EcuSignals {
        let z = |c: Corner| r.stroke_m[c];
        let left = 0.5 * (z(Corner::FrontLeft) + z(Corner::RearLeft));
        let right = 0.5 * (z(Corner::FrontRight) + z(Corner::RearRight));
        let front = 0.5 * (z(Corner::FrontLeft) + z(Corner::FrontRight));
        let rear = 0.5 * (z(Corner::RearLeft) + z(Corner::RearRight));
        // Right side compressed → right side down → positive roll; front compressed → nose down.
        let roll = ((right - left) / model.track_m).atan();
        let pitch = ((front - rear) / model.wheelbase_m).atan();
        let f = r.specific_force_in_chassis_mps2;
        // Chassis x axis in the world has z component −sin θ, y axis +sin φ cos θ: the gravity
        // the accelerometer reads along them is −g sin θ and +g sin φ cos θ.
        let ax = f.x + GRAVITY_MPS2 * pitch.sin();
        let ay = f.y - GRAVITY_MPS2 * roll.sin() * pitch.cos();
        let rate = match self.last_steering_wheel_rad {
            Some(last) => (r.steering_wheel_rad - last) / dt_secs,
            None => 0.0,
        };
        self.last_steering_wheel_rad = Some(r.steering_wheel_rad);
        EcuSignals {
            ax_mps2: ax,
            ay_mps2: ay,
            steering_wheel_rate_radps: rate,
        }
    }
}
