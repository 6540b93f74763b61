//! Pure-pursuit path following, referred to the rear axle.

use crate::error::{DriverError, require, require_non_negative, require_positive};
use crate::follower::steer_towards;
use crate::path::{Path, PathCursor, wrap_angle};

/// Parameters of a [`PurePursuit`] follower (see there for the law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PurePursuitParams {
    /// Wheelbase of the vehicle, m.
    pub wheelbase_m: f64,
    /// Overall steering ratio: steering-wheel angle over road-wheel angle.
    pub steering_ratio: f64,
    /// Shortest look-ahead distance, m.
    pub lookahead_min_m: f64,
    /// Look-ahead time: the look-ahead distance is this times the speed (when longer than
    /// the minimum), s.
    pub lookahead_time_s: f64,
    /// Largest steering-wheel angle either way, rad.
    pub max_steering_wheel_rad: f64,
    /// Time constant of the first-order lag between command and steering wheel, s; 0 for
    /// none.
    pub lag_time_constant_s: f64,
    /// Largest steering-wheel rate, rad/s; `None` for no limit.
    pub max_steering_wheel_rate_radps: Option<f64>,
}

impl PurePursuitParams {
    /// Parameters for a vehicle of `wheelbase_m` and `steering_ratio`, with the driver
    /// defaults: look-ahead `max(4 m, 0.6 s · v)`, steering wheel within ±540° (3π rad),
    /// a 0.1 s lag and at most 1000 °/s.
    #[must_use]
    pub fn new(wheelbase_m: f64, steering_ratio: f64) -> Self {
        Self {
            wheelbase_m,
            steering_ratio,
            lookahead_min_m: 4.0,
            lookahead_time_s: 0.6,
            max_steering_wheel_rad: 3.0 * std::f64::consts::PI,
            lag_time_constant_s: 0.1,
            max_steering_wheel_rate_radps: Some(1000.0_f64.to_radians()),
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    ///
    /// [`DriverError::InvalidField`] naming the first field out of range: the wheelbase,
    /// the ratio, the minimum look-ahead, the largest angle and a given rate limit must be
    /// finite and > 0, the look-ahead time and the lag finite and >= 0.
    pub fn validate(&self) -> Result<(), DriverError> {
        require_positive("wheelbase_m", self.wheelbase_m)?;
        require_positive("steering_ratio", self.steering_ratio)?;
        require_positive("lookahead_min_m", self.lookahead_min_m)?;
        require_non_negative("lookahead_time_s", self.lookahead_time_s)?;
        require_positive("max_steering_wheel_rad", self.max_steering_wheel_rad)?;
        require_non_negative("lag_time_constant_s", self.lag_time_constant_s)?;
        if let Some(rate) = self.max_steering_wheel_rate_radps {
            require(
                rate.is_finite() && rate > 0.0,
                "max_steering_wheel_rate_radps",
                rate,
                "finite and > 0 (or absent)",
            )?;
        }
        Ok(())
    }
}

/// What a [`PurePursuit`] follower sees of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PursuitInputs {
    /// Centre of the rear axle in the road plane, m.
    pub rear_axle_xy_m: [f64; 2],
    /// Yaw of the vehicle, rad (counter-clockwise from +x).
    pub yaw_rad: f64,
    /// Forward speed, m/s.
    pub forward_speed_mps: f64,
}

/// The geometry of the last pure-pursuit update, for recording and drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PursuitReport {
    /// Offset of the rear axle from the path, positive left, m.
    pub lateral_offset_m: f64,
    /// Vehicle yaw minus path heading at the closest point, rad in `(−π, π]`.
    pub heading_error_rad: f64,
    /// Arc length of the rear axle's closest point, m.
    pub arc_length_m: f64,
    /// Look-ahead distance used, m.
    pub lookahead_m: f64,
    /// The goal point, m.
    pub goal_xy_m: [f64; 2],
    /// Road-wheel angle of the pursuit circle (before clamping), rad.
    pub road_wheel_command_rad: f64,
    /// Steering-wheel command after clamping, before the lag and rate limit, rad.
    pub steering_wheel_command_rad: f64,
}

/// Everything a [`PurePursuit`] follower carries from one step to the next. The default is
/// [`PurePursuit::initial_state`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PursuitState {
    cursor: PathCursor,
    steering_wheel_rad: f64,
    primed: bool,
    report: Option<PursuitReport>,
}

impl PursuitState {
    /// The steering-wheel angle of the last update, rad.
    #[must_use]
    pub fn steering_wheel_rad(&self) -> f64 {
        self.steering_wheel_rad
    }

    /// The geometry of the last update; `None` before the first.
    #[must_use]
    pub fn report(&self) -> Option<PursuitReport> {
        self.report
    }
}

/// A pure-pursuit path follower, referred to the rear axle. Immutable; its state is a
/// [`PursuitState`], the path is passed to each update.
///
/// # Law
///
/// Each step:
///
/// 1. project the rear-axle point on the path (arc length `s`);
/// 2. take the goal point on the path at arc length `s + l_d`, with the look-ahead
///    `l_d = max(lookahead_min_m, lookahead_time_s · |v|)`;
/// 3. in the vehicle frame the goal is at `(dx, dy)`, at distance `d` and angle `α` from the
///    heading; the circle through the rear axle, tangent to the heading and through the goal
///    has curvature `κ = 2 sin α / d = 2 dy / d²`;
/// 4. a kinematic bicycle with wheelbase `L` rolls on that circle with the road-wheel angle
///    `δ = atan(L κ)`; the steering-wheel command is `ratio · δ`, clamped to
///    `±max_steering_wheel_rad`;
/// 5. the driver's hands follow the command through an optional first-order lag (time
///    constant `lag_time_constant_s`, a neuromuscular delay of about 0.1 s for a human) and an
///    optional rate limit.
///
/// The goal is taken along the path (step 2) rather than where a circle of radius `l_d`
/// about the rear axle cuts it: the two agree for a car on the path, and the arc-length goal
/// needs no intersection search. On a circle with the car on it the law gives exactly the
/// circle's curvature, so a kinematic car has no steady offset.
///
/// With the car near a straight path the linearised loop is
/// `ÿ + (2v/l_d) ẏ + (2v²/l_d²) y = 0`: ωn = √2 v/l_d, ζ = 1/√2, a decay over about
/// `l_d / v` seconds whatever the speed, since `l_d` grows with `v`.
///
/// The analysis assumes the car drives the curvature the wheel asks for at once. A car with
/// tire and yaw dynamics does not: its lag eats the damping, so a short look-ahead rings
/// and a long one cuts corners. [`PreviewDriver`](crate::PreviewDriver) is the follower for
/// such a car.
///
/// Forward driving only: the law uses `|v|` for the look-ahead and steers for forward
/// travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PurePursuit {
    params: PurePursuitParams,
}

impl PurePursuit {
    /// A follower with `params`.
    ///
    /// # Errors
    ///
    /// The first field out of range ([`PurePursuitParams::validate`]).
    pub fn new(params: PurePursuitParams) -> Result<Self, DriverError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PurePursuitParams {
        &self.params
    }

    /// Steering wheel centred, no path hint.
    #[must_use]
    pub fn initial_state(&self) -> PursuitState {
        PursuitState::default()
    }

    /// Look-ahead distance at forward speed `speed_mps`, m.
    #[must_use]
    pub fn lookahead_m(&self, speed_mps: f64) -> f64 {
        (self.params.lookahead_time_s * speed_mps.abs()).max(self.params.lookahead_min_m)
    }

    /// Advances the follower by `dt_secs` and returns the steering-wheel angle, rad
    /// (positive left).
    ///
    /// The first update after [`PurePursuit::initial_state`] takes the command as it is (the
    /// driver starts with the hands where the path wants them); later ones go through the
    /// lag and the rate limit. A `dt_secs` that is not > 0 updates the geometry but leaves
    /// the steering wheel where it was.
    pub fn update(
        &self,
        path: &Path,
        state: &mut PursuitState,
        inputs: &PursuitInputs,
        dt_secs: f64,
    ) -> f64 {
        let p = &self.params;
        let rear = inputs.rear_axle_xy_m;
        let projection = path.project(rear, &mut state.cursor);
        let lookahead = self.lookahead_m(inputs.forward_speed_mps);
        let goal = path.point_at(projection.arc_length_m + lookahead);
        let (sin_yaw, cos_yaw) = inputs.yaw_rad.sin_cos();
        let (gx, gy) = (goal[0] - rear[0], goal[1] - rear[1]);
        let lateral = -sin_yaw * gx + cos_yaw * gy;
        let d2 = gx * gx + gy * gy;
        let curvature = if d2 > 1e-12 { 2.0 * lateral / d2 } else { 0.0 };
        let road_wheel = (p.wheelbase_m * curvature).atan();
        let command = (p.steering_ratio * road_wheel)
            .clamp(-p.max_steering_wheel_rad, p.max_steering_wheel_rad);

        if !state.primed {
            state.steering_wheel_rad = command;
            state.primed = true;
        } else if dt_secs > 0.0 {
            state.steering_wheel_rad = steer_towards(
                state.steering_wheel_rad,
                command,
                dt_secs,
                p.lag_time_constant_s,
                p.max_steering_wheel_rate_radps,
                p.max_steering_wheel_rad,
            );
        }
        state.report = Some(PursuitReport {
            lateral_offset_m: projection.lateral_offset_m,
            heading_error_rad: wrap_angle(inputs.yaw_rad - projection.heading_rad),
            arc_length_m: projection.arc_length_m,
            lookahead_m: lookahead,
            goal_xy_m: goal,
            road_wheel_command_rad: road_wheel,
            steering_wheel_command_rad: command,
        });
        state.steering_wheel_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Turn;

    fn follower(lag: f64, rate: Option<f64>) -> PurePursuit {
        PurePursuit::new(PurePursuitParams {
            lag_time_constant_s: lag,
            max_steering_wheel_rate_radps: rate,
            ..PurePursuitParams::new(3.0, 16.0)
        })
        .unwrap()
    }

    #[test]
    fn on_a_circle_it_commands_the_circle() {
        let r = 50.0;
        let path = Path::circle([0.0, r], r, Turn::Left).unwrap();
        let f = follower(0.0, None);
        let mut s = f.initial_state();
        let inputs = PursuitInputs {
            rear_axle_xy_m: [0.0, 0.0],
            yaw_rad: 0.0,
            forward_speed_mps: 20.0,
        };
        let sw = f.update(&path, &mut s, &inputs, 0.001);
        let want = 16.0 * (3.0_f64 / r).atan();
        assert!((sw - want).abs() < 1e-12, "{sw} vs {want}");
        let report = s.report().unwrap();
        assert!((report.lookahead_m - 12.0).abs() < 1e-12);
        // The same circle driven right, mirrored: the mirrored angle.
        let path = Path::circle([0.0, -r], r, Turn::Right).unwrap();
        let mut s = f.initial_state();
        assert!((f.update(&path, &mut s, &inputs, 0.001) + want).abs() < 1e-12);
    }

    #[test]
    fn left_of_a_line_it_steers_right_and_clamps() {
        let path = Path::line([0.0, 0.0], 0.0).unwrap();
        let f = follower(0.0, None);
        let mut s = f.initial_state();
        let mut inputs = PursuitInputs {
            rear_axle_xy_m: [0.0, 1.0],
            yaw_rad: 0.0,
            forward_speed_mps: 10.0,
        };
        assert!(f.update(&path, &mut s, &inputs, 0.001) < 0.0);
        // Facing backwards far off the line: the clamp holds.
        inputs.rear_axle_xy_m = [0.0, -1.0];
        inputs.yaw_rad = 3.0;
        let sw = f.update(&path, &mut s, &inputs, 0.001);
        assert!(sw.abs() <= 3.0 * std::f64::consts::PI + 1e-12);
    }

    #[test]
    fn lag_and_rate_limit_shape_the_response() {
        let path = Path::circle([0.0, 50.0], 50.0, Turn::Left).unwrap();
        let inputs = PursuitInputs {
            rear_axle_xy_m: [0.0, 0.0],
            yaw_rad: 0.0,
            forward_speed_mps: 20.0,
        };
        // Prime on a line (command 0), then see the circle: the lag closes 63 % in τ.
        let line = Path::line([0.0, 0.0], 0.0).unwrap();
        let f = follower(0.1, None);
        let mut s = f.initial_state();
        f.update(&line, &mut s, &inputs, 0.001);
        let mut sw = 0.0;
        for _ in 0..100 {
            sw = f.update(&path, &mut s, &inputs, 0.001);
        }
        let want = 16.0 * (3.0_f64 / 50.0).atan();
        assert!(
            (sw / want - (1.0 - (-1.0_f64).exp())).abs() < 1e-9,
            "{}",
            sw / want
        );
        // Rate limit 1 rad/s, no lag: 0.1 rad after 100 ms.
        let f = follower(0.0, Some(1.0));
        let mut s = f.initial_state();
        f.update(&line, &mut s, &inputs, 0.001);
        for _ in 0..100 {
            sw = f.update(&path, &mut s, &inputs, 0.001);
        }
        assert!((sw - 0.1).abs() < 1e-9, "{sw}");
    }

    #[test]
    fn validation_names_the_field() {
        let e = PurePursuit::new(PurePursuitParams::new(0.0, 16.0)).unwrap_err();
        assert_eq!(e.field(), "wheelbase_m");
        let e = PurePursuit::new(PurePursuitParams {
            max_steering_wheel_rate_radps: Some(0.0),
            ..PurePursuitParams::new(3.0, 16.0)
        })
        .unwrap_err();
        assert_eq!(e.field(), "max_steering_wheel_rate_radps");
    }
}
