//! Preview-predictive path following for a dynamic car, referred to the rear axle.

use std::f64::consts::FRAC_PI_2;

use crate::error::{DriverError, require, require_non_negative, require_positive};
use crate::path::{Path, PathCursor, wrap_angle};

/// Shortest half-window of the feed-forward curvature, m: keeps the finite differences of
/// [`PreviewDriver`] defined at a standstill.
pub const FEEDFORWARD_WINDOW_MIN_M: f64 = 1.0;

/// Speed below which the predicted arc takes its curvature at this speed, m/s: a yaw rate
/// seen at a crawl does not bend the prediction into a loop.
const PREDICTION_SPEED_FLOOR_MPS: f64 = 1.0;

/// Parameters of a [`PreviewDriver`] (see there for the law and for the defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewDriverParams {
    /// Wheelbase of the vehicle, m.
    pub wheelbase_m: f64,
    /// Overall steering ratio: steering-wheel angle over road-wheel angle.
    pub steering_ratio: f64,
    /// Shortest preview distance, m.
    pub preview_min_m: f64,
    /// Preview time: the preview distance is this times the speed (when longer than the
    /// minimum), s.
    pub preview_time_secs: f64,
    /// Feedback gain `k`, dimensionless: 1 asks for the curvature change that would put the
    /// predicted point back on the path over the preview distance, 2 for twice that.
    pub feedback_gain: f64,
    /// Course damping `c`, dimensionless: the course error (direction of travel of the rear
    /// axle minus the path heading) counts as if the preview were `1 + c` times longer.
    pub course_damping: f64,
    /// Lead of the feed-forward: the path curvature is taken this far ahead of the rear
    /// axle, s (times the speed).
    pub feedforward_lead_secs: f64,
    /// Half-width of the window over which the feed-forward averages the path curvature, s
    /// (times the speed, at least [`FEEDFORWARD_WINDOW_MIN_M`]).
    pub feedforward_window_secs: f64,
    /// Response time of the car's path curvature to the steering wheel per unit of speed,
    /// s per m/s: at speed `v` the feed-forward inverts a first-order lag of
    /// `τ = response_time_s_per_mps · v` by adding `τ` times the rate at which the path
    /// curvature ahead changes (per second of travel). 0 for a car that answers at once.
    pub response_time_s_per_mps: f64,
    /// Understeer gradient: extra road-wheel angle per lateral acceleration, rad per m/s²
    /// (0 for a neutral-steer car).
    pub understeer_gradient_rad_per_mps2: f64,
    /// Largest steering-wheel angle either way, rad.
    pub max_steering_wheel_rad: f64,
    /// Time constant of the first-order lag between command and steering wheel, s; 0 for
    /// none.
    pub lag_time_constant_secs: f64,
    /// Largest steering-wheel rate, rad/s; `None` for no limit.
    pub max_steering_wheel_rate_radps: Option<f64>,
}

impl PreviewDriverParams {
    /// Parameters for a vehicle of `wheelbase_m` and `steering_ratio`, with the driver
    /// defaults (tuned on the airride sedan, see [`PreviewDriver`]): preview
    /// `max(5 m, 0.8 s · v)`, feedback gain 2, course damping 0.4, feed-forward 0.1 s ahead
    /// over ±0.35 s with a response time of 0.0225 s per m/s (0.5 s at 80 km/h), no
    /// understeer term, steering wheel within ±540° (3π rad), a 0.1 s lag and at most
    /// 1000 °/s.
    #[must_use]
    pub fn new(wheelbase_m: f64, steering_ratio: f64) -> Self {
        Self {
            wheelbase_m,
            steering_ratio,
            preview_min_m: 5.0,
            preview_time_secs: 0.8,
            feedback_gain: 2.0,
            course_damping: 0.4,
            feedforward_lead_secs: 0.1,
            feedforward_window_secs: 0.35,
            response_time_s_per_mps: 0.0225,
            understeer_gradient_rad_per_mps2: 0.0,
            max_steering_wheel_rad: 3.0 * std::f64::consts::PI,
            lag_time_constant_secs: 0.1,
            max_steering_wheel_rate_radps: Some(1000.0_f64.to_radians()),
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    ///
    /// [`DriverError::InvalidField`] naming the first field out of range: the wheelbase,
    /// the ratio, the minimum preview, the feedback gain, the largest angle and a given rate
    /// limit must be finite and > 0; the preview time, the course damping, the feed-forward
    /// lead, window and response time and the lag finite and >= 0; the understeer gradient
    /// finite.
    pub fn validate(&self) -> Result<(), DriverError> {
        require_positive("wheelbase_m", self.wheelbase_m)?;
        require_positive("steering_ratio", self.steering_ratio)?;
        require_positive("preview_min_m", self.preview_min_m)?;
        require_non_negative("preview_time_secs", self.preview_time_secs)?;
        require_positive("feedback_gain", self.feedback_gain)?;
        require_non_negative("course_damping", self.course_damping)?;
        require_non_negative("feedforward_lead_secs", self.feedforward_lead_secs)?;
        require_non_negative("feedforward_window_secs", self.feedforward_window_secs)?;
        require_non_negative("response_time_s_per_mps", self.response_time_s_per_mps)?;
        require(
            self.understeer_gradient_rad_per_mps2.is_finite(),
            "understeer_gradient_rad_per_mps2",
            self.understeer_gradient_rad_per_mps2,
            "finite",
        )?;
        require_positive("max_steering_wheel_rad", self.max_steering_wheel_rad)?;
        require_non_negative("lag_time_constant_secs", self.lag_time_constant_secs)?;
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

/// What a [`PreviewDriver`] sees of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewInputs {
    /// Centre of the rear axle in the road plane, m.
    pub rear_axle_xy_m: [f64; 2],
    /// Yaw of the vehicle, rad (counter-clockwise from +x).
    pub yaw_rad: f64,
    /// Forward speed, m/s.
    pub forward_speed_mps: f64,
    /// Speed of the centre of the rear axle along the vehicle's y axis, m/s (positive
    /// left; 0 for a car whose rear wheels do not slip sideways).
    pub lateral_speed_mps: f64,
    /// Yaw rate, rad/s (positive turning left).
    pub yaw_rate_radps: f64,
}

/// The geometry of the last preview update, for recording and drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewReport {
    /// Offset of the rear axle from the path, positive left, m.
    pub lateral_offset_m: f64,
    /// Vehicle yaw minus path heading at the closest point, rad in `(−π, π]`.
    pub heading_error_rad: f64,
    /// Direction of travel of the rear axle minus path heading at the closest point, rad
    /// in `(−π, π]`.
    pub course_error_rad: f64,
    /// Arc length of the rear axle's closest point, m.
    pub arc_length_m: f64,
    /// Preview distance used, m.
    pub preview_m: f64,
    /// Where the rear axle is predicted to be after the preview distance, m.
    pub predicted_xy_m: [f64; 2],
    /// Offset of the predicted point from the path, positive left, m.
    pub predicted_offset_m: f64,
    /// Feed-forward path curvature, 1/m (positive left).
    pub feedforward_curvature_per_m: f64,
    /// Commanded curvature: feed-forward plus feedback, 1/m.
    pub curvature_command_per_m: f64,
    /// Road-wheel angle for the commanded curvature (before clamping), rad.
    pub road_wheel_command_rad: f64,
    /// Steering-wheel command after clamping, before the lag and rate limit, rad.
    pub steering_wheel_command_rad: f64,
}

/// Everything a [`PreviewDriver`] carries from one step to the next. The default is
/// [`PreviewDriver::initial_state`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PreviewState {
    cursor: PathCursor,
    preview_cursor: PathCursor,
    steering_wheel_rad: f64,
    primed: bool,
    report: Option<PreviewReport>,
}

impl PreviewState {
    /// The steering-wheel angle of the last update, rad.
    #[must_use]
    pub fn steering_wheel_rad(&self) -> f64 {
        self.steering_wheel_rad
    }

    /// The geometry of the last update; `None` before the first.
    #[must_use]
    pub fn report(&self) -> Option<PreviewReport> {
        self.report
    }
}

/// A preview-predictive path follower for a car with tire and yaw dynamics, referred to the
/// rear axle. Immutable; its state is a [`PreviewState`], the path is passed to each update.
///
/// # Law
///
/// Each step, with `v` the speed of the rear axle (forward and lateral):
///
/// 1. **Prediction.** The rear axle is predicted along its direction of travel `χ` (the yaw
///    plus the sideslip `atan(v_y / v_x)` of the rear axle), bending with the measured yaw
///    rate `r` (curvature `r / v`), over the preview distance
///    `D = max(preview_min_m, preview_time_secs · v)`: the point it reaches on that
///    constant-curvature arc is the predicted point `P`. The yaw rate is what the car is
///    already doing with the wheel the driver holds, so the prediction does not steer again
///    for a turn that is building up, which damps the loop; the sideslip matters at speed
///    (the rear axle of a car cornering at 5 m/s² runs about 3° outside its heading, a
///    metre over a 20 m preview).
/// 2. **Predicted error.** `e = e_P + c · D · sin(χ − ψ_path)`: the offset `e_P` of `P`
///    from the path (positive left) plus the course error, weighted by the course damping
///    `c`. With `c = 0` this is the classic single-point preview error; `c > 0` adds damping
///    the single point cannot give (for a kinematic car its damping ratio is
///    `(1 + c) √(2k / (1 + k)) / 2`).
/// 3. **Feedback.** The curvature change that would put `P` back on the path over `D` is
///    `−2 e / D²`; the driver asks for `k` times it (`feedback_gain`).
/// 4. **Feed-forward.** The path curvature ahead, from the path heading
///    ([`Path::mean_curvature`]) around the arc length `s + feedforward_lead_secs · v` of the
///    rear axle, over the half-window `h = max(1 m, feedforward_window_secs · v)`: with `κ₋`
///    and `κ₊` the mean curvatures of the halves behind and ahead of that point,
///    `κ_ff = (κ₋ + κ₊) / 2 + τ v (κ₊ − κ₋) / h`, the mean curvature over the window plus
///    the response time `τ = response_time_s_per_mps · v` times the rate at which it
///    changes. This inverts a first-order lag `τ` between the curvature the wheel asks for
///    and the curvature the car drives (the lateral velocity of a car builds up over a time
///    that grows with speed); on a circle or a straight only the mean is left.
/// 5. **Steering.** The commanded curvature `κ = κ_ff + feedback` becomes the road-wheel
///    angle `atan(L κ) + K_us v² κ` (Ackermann plus the understeer gradient), the
///    steering-wheel command `ratio` times that, clamped to `±max_steering_wheel_rad`;
///    the driver's hands follow it through an optional first-order lag (time constant
///    `lag_time_constant_secs`, a neuromuscular delay of about 0.1 s for a human) and an
///    optional rate limit.
///
/// The law is exact in steady state: on a circle with the car on it (a neutral car, or
/// `K_us` matched) `P` lies on the circle, the course is the path heading and the
/// feed-forward is the circle's curvature, so there is no feedback and no offset. A
/// feed-forward mismatch `Δδ` (road wheel) leaves a steady offset of about
/// `Δδ · D² / (2 k L)`.
///
/// # Defaults
///
/// [`PreviewDriverParams::new`], tuned on the airride sedan (2300 kg, 3.3 m wheelbase,
/// ratio 16, Magic Formula tires with 0.5 m relaxation, yaw-rate rise time about 0.25 s)
/// in the ISO 3888-1 double lane change at 60 and 80 km/h, a 1 m lane offset, the 100 m
/// circle up to 85 km/h and straight-line braking and bumps:
///
/// * preview 0.8 s (18 m at 80 km/h), the same at every speed: shorter previews cut less
///   but ring, longer ones cut the lane change and miss the gates;
/// * feedback gain 2 and course damping 0.4: a 1 m lane offset at 80 km/h is taken up in
///   about 1.5 s with a 4 cm undershoot and a 5 cm swing back (a single-point preview,
///   `c = 0`, undershoots by a third and rings for 4 s);
/// * the feed-forward 0.1 s ahead over ±0.35 s, with a response time of 0.0225 s per m/s
///   (0.375 s at 60 km/h, 0.5 s at 80 km/h): without the rate term the car answers a
///   lane change late and short and overshoots the lane after it;
/// * no understeer term (the sedan is near neutral; the feedback takes up the rest, 0.18 m
///   at 5.6 m/s² on the 100 m circle).
///
/// Speed enters through the distances (preview, lead and window all grow with `v`) and the
/// response time `τ ∝ v`; the gains themselves are not scheduled. A car that answers the
/// wheel at once (a kinematic model) wants `feedforward_lead_secs` and
/// `response_time_s_per_mps` at 0: with the defaults it turns in early and overshoots.
///
/// Forward driving only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewDriver {
    params: PreviewDriverParams,
}

impl PreviewDriver {
    /// A follower with `params`.
    ///
    /// # Errors
    ///
    /// The first field out of range ([`PreviewDriverParams::validate`]).
    pub fn new(params: PreviewDriverParams) -> Result<Self, DriverError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &PreviewDriverParams {
        &self.params
    }

    /// Steering wheel centred, no path hint.
    #[must_use]
    pub fn initial_state(&self) -> PreviewState {
        PreviewState::default()
    }

    /// Preview distance at speed `speed_mps`, m.
    #[must_use]
    pub fn preview_m(&self, speed_mps: f64) -> f64 {
        (self.params.preview_time_secs * speed_mps.abs()).max(self.params.preview_min_m)
    }

    /// The feed-forward curvature at speed `speed_mps` for a rear axle at arc length
    /// `arc_length_m` of `path`, 1/m (step 4 of the law).
    #[must_use]
    pub fn feedforward_curvature(&self, path: &Path, arc_length_m: f64, speed_mps: f64) -> f64 {
        let p = &self.params;
        let v = speed_mps.abs();
        let centre = arc_length_m + p.feedforward_lead_secs * v;
        let half = (p.feedforward_window_secs * v).max(FEEDFORWARD_WINDOW_MIN_M);
        let behind = path.mean_curvature(centre - half, centre);
        let ahead = path.mean_curvature(centre, centre + half);
        let response_secs = p.response_time_s_per_mps * v;
        0.5 * (behind + ahead) + response_secs * v * (ahead - behind) / half
    }

    /// Advances the follower by `dt_secs` and returns the steering-wheel angle, rad
    /// (positive left).
    ///
    /// The first update after [`PreviewDriver::initial_state`] takes the command as it is
    /// (the driver starts with the hands where the path wants them), computed as if the car
    /// already turned at the commanded curvature (so a car put on a circle without yaw rate
    /// starts with the circle's curvature); later ones go through the lag and the rate
    /// limit. A `dt_secs` that is not > 0 updates the geometry but
    /// leaves the steering wheel where it was.
    pub fn update(
        &self,
        path: &Path,
        state: &mut PreviewState,
        inputs: &PreviewInputs,
        dt_secs: f64,
    ) -> f64 {
        let p = &self.params;
        let rear = inputs.rear_axle_xy_m;
        let vx = inputs.forward_speed_mps.abs();
        let vy = inputs.lateral_speed_mps;
        let speed = vx.hypot(vy);
        let course = inputs.yaw_rad + vy.atan2(vx);

        let here = path.project(rear, &mut state.cursor);
        let preview = self.preview_m(speed);
        let turn = (inputs.yaw_rate_radps * preview / speed.max(PREDICTION_SPEED_FLOOR_MPS))
            .clamp(-FRAC_PI_2, FRAC_PI_2);
        let (along, left) = arc_displacement(preview, turn);
        let (sin_c, cos_c) = course.sin_cos();
        let predicted = [
            rear[0] + cos_c * along - sin_c * left,
            rear[1] + sin_c * along + cos_c * left,
        ];
        let there = path.project(predicted, &mut state.preview_cursor);
        let course_error = wrap_angle(course - here.heading_rad);
        let error = there.lateral_offset_m + p.course_damping * preview * course_error.sin();

        let feedforward = self.feedforward_curvature(path, here.arc_length_m, speed);
        let mut curvature = feedforward - p.feedback_gain * 2.0 * error / (preview * preview);
        if !state.primed {
            // The first command is the one the law settles on when the car already turns at
            // it: the predicted offset grows by D²/2 per unit of curvature, so a yaw rate of
            // `v κ` instead of the measured one takes `k` times the difference off the
            // command. A car that starts on a circle without yaw rate starts with the
            // circle's curvature rather than with the correction for driving straight on.
            let measured = inputs.yaw_rate_radps / speed.max(PREDICTION_SPEED_FLOOR_MPS);
            curvature = (curvature + p.feedback_gain * measured) / (1.0 + p.feedback_gain);
        }
        let road_wheel = (p.wheelbase_m * curvature).atan()
            + p.understeer_gradient_rad_per_mps2 * speed * speed * curvature;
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
                p.lag_time_constant_secs,
                p.max_steering_wheel_rate_radps,
                p.max_steering_wheel_rad,
            );
        }
        state.report = Some(PreviewReport {
            lateral_offset_m: here.lateral_offset_m,
            heading_error_rad: wrap_angle(inputs.yaw_rad - here.heading_rad),
            course_error_rad: course_error,
            arc_length_m: here.arc_length_m,
            preview_m: preview,
            predicted_xy_m: predicted,
            predicted_offset_m: there.lateral_offset_m,
            feedforward_curvature_per_m: feedforward,
            curvature_command_per_m: curvature,
            road_wheel_command_rad: road_wheel,
            steering_wheel_command_rad: command,
        });
        state.steering_wheel_rad
    }
}

/// The driver's hands: moves the steering wheel from `current` towards `command` over
/// `dt_secs` through a first-order lag of time constant `lag_secs` (none if 0) and a rate
/// limit (none if `None`), and keeps it within `±max_rad`.
fn steer_towards(
    current: f64,
    command: f64,
    dt_secs: f64,
    lag_secs: f64,
    max_rate_radps: Option<f64>,
    max_rad: f64,
) -> f64 {
    let mut change = command - current;
    if lag_secs > 0.0 {
        change *= -(-dt_secs / lag_secs).exp_m1();
    }
    if let Some(rate) = max_rate_radps {
        change = change.clamp(-rate * dt_secs, rate * dt_secs);
    }
    (current + change).clamp(-max_rad, max_rad)
}

/// Displacement `(along, left)` in the frame of the start direction after running `length`
/// on an arc that turns by `turn` rad (a straight for `turn = 0`).
fn arc_displacement(length: f64, turn: f64) -> (f64, f64) {
    if turn.abs() < 1e-6 {
        // Series of sin(θ)/θ and (1 − cos θ)/θ, exact to rounding here.
        (length * (1.0 - turn * turn / 6.0), 0.5 * length * turn)
    } else {
        let half = 0.5 * turn;
        (
            length * turn.sin() / turn,
            2.0 * length * half.sin() * half.sin() / turn,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Turn;

    const L: f64 = 3.0;
    const RATIO: f64 = 16.0;

    fn driver(lag: f64, rate: Option<f64>) -> PreviewDriver {
        PreviewDriver::new(PreviewDriverParams {
            lag_time_constant_secs: lag,
            max_steering_wheel_rate_radps: rate,
            ..PreviewDriverParams::new(L, RATIO)
        })
        .unwrap()
    }

    /// A rear axle on the left circle of radius `r` about the origin's `(0, r)`, at polar
    /// angle `theta` from the bottom, running at `v` along it with the sideslip `beta`
    /// (the car's nose points `beta` inside the course when `beta` < 0).
    fn on_circle(r: f64, theta: f64, v: f64, beta: f64) -> PreviewInputs {
        let (s, c) = theta.sin_cos();
        PreviewInputs {
            rear_axle_xy_m: [r * s, r - r * c],
            yaw_rad: theta - beta,
            forward_speed_mps: v * beta.cos(),
            lateral_speed_mps: v * beta.sin(),
            yaw_rate_radps: v / r,
        }
    }

    #[test]
    fn steady_on_a_circle_the_command_is_the_circle_curvature() {
        let r = 80.0;
        let path = Path::circle([0.0, r], r, Turn::Left).unwrap();
        let d = driver(0.0, None);
        let want = RATIO * (L / r).atan();
        // Kinematic (no sideslip) and with the rear axle running 3° outside the heading.
        for beta in [0.0, (-3.0_f64).to_radians()] {
            let mut state = d.initial_state();
            let inputs = on_circle(r, 0.7, 20.0, beta);
            let sw = d.update(&path, &mut state, &inputs, 0.001);
            let report = state.report().unwrap();
            assert!(report.lateral_offset_m.abs() < 1e-9, "{report:?}");
            assert!(report.course_error_rad.abs() < 1e-12, "{report:?}");
            assert!(
                (report.heading_error_rad + beta).abs() < 1e-12,
                "{report:?}"
            );
            assert!(report.predicted_offset_m.abs() < 1e-9, "{report:?}");
            assert!((report.feedforward_curvature_per_m - 1.0 / r).abs() < 1e-15);
            assert!((sw - want).abs() < 1e-9, "beta {beta}: {sw} vs {want}");
            // Later steps agree (no lag here).
            let sw = d.update(&path, &mut state, &inputs, 0.001);
            assert!((sw - want).abs() < 1e-9, "beta {beta}: {sw} vs {want}");
        }
    }

    #[test]
    fn the_first_command_assumes_the_car_already_turns() {
        // On the circle, heading along it, but without yaw rate yet: the first command is
        // still the circle's; the next, seeing no yaw rate, asks for more.
        let r = 80.0;
        let path = Path::circle([0.0, r], r, Turn::Left).unwrap();
        let d = driver(0.0, None);
        let mut state = d.initial_state();
        let mut inputs = on_circle(r, 0.0, 20.0, 0.0);
        inputs.yaw_rate_radps = 0.0;
        let first = d.update(&path, &mut state, &inputs, 0.001);
        let want = RATIO * (L / r).atan();
        assert!((first - want).abs() < 0.02 * want, "{first} vs {want}");
        let second = d.update(&path, &mut state, &inputs, 0.001);
        assert!(second > 2.0 * want, "{second}");
    }

    #[test]
    fn steers_back_to_a_line_and_damps_with_the_course() {
        let path = Path::line([0.0, 0.0], 0.0).unwrap();
        let d = driver(0.0, None);
        let straight = |y: f64, yaw: f64, vy: f64| PreviewInputs {
            rear_axle_xy_m: [0.0, y],
            yaw_rad: yaw,
            forward_speed_mps: 20.0,
            lateral_speed_mps: vy,
            yaw_rate_radps: 0.0,
        };
        let mut state = d.initial_state();
        // 1 m to the left of the lane: steer right.
        assert!(d.update(&path, &mut state, &straight(1.0, 0.0, 0.0), 0.001) < 0.0);
        // On the lane but heading 2° right of it: steer left, the course error counting as
        // a preview 1.4 times as long (the second update, past the priming of the first).
        let mut state = d.initial_state();
        d.update(&path, &mut state, &straight(0.0, -0.035, 0.0), 0.001);
        let sw = d.update(&path, &mut state, &straight(0.0, -0.035, 0.0), 0.001);
        assert!(sw > 0.0);
        let report = state.report().unwrap();
        let preview = d.preview_m(20.0);
        assert!((report.preview_m - preview).abs() < 1e-12);
        let expected_error = report.predicted_offset_m + 0.4 * preview * (-0.035_f64).sin();
        let error = -(report.curvature_command_per_m - report.feedforward_curvature_per_m)
            * preview
            * preview
            / 4.0;
        assert!(
            (error - expected_error).abs() < 1e-12,
            "{error} vs {expected_error}"
        );
        // The same heading error with the rear axle drifting back by the same angle is no
        // course error: the car is travelling along the lane.
        let mut state = d.initial_state();
        let vy = 20.0 * 0.035_f64.tan();
        let sw = d.update(&path, &mut state, &straight(0.0, -0.035, vy), 0.001);
        assert!(sw.abs() < 1e-9, "{sw}");
    }

    #[test]
    fn feedforward_leads_a_curve_by_the_response_time() {
        // A straight, then a left quarter circle of radius 50 m in 1 m chords from x = 100.
        let r = 50.0;
        let mut points = vec![[0.0, 0.0]];
        let n = (0.5 * std::f64::consts::PI * r).round() as usize;
        for k in 0..=n {
            let a = (k as f64) / (n as f64) * FRAC_PI_2;
            points.push([100.0 + r * a.sin(), r - r * a.cos()]);
        }
        let path = Path::polyline(points).unwrap();
        let d = driver(0.1, None);
        let v = 20.0;
        // Far before and deep inside the curve: 0 and 1/R.
        assert_eq!(d.feedforward_curvature(&path, 50.0, v), 0.0);
        let inside = d.feedforward_curvature(&path, 130.0, v);
        assert!((inside - 1.0 / r).abs() < 1e-3 / r, "{inside}");
        // Just before the curve the rate term asks for more than the curve itself, the
        // mean over the window alone being less.
        let near = d.feedforward_curvature(&path, 97.0, v);
        assert!(near > 1.0 / r, "{near}");
        let no_lead = PreviewDriver::new(PreviewDriverParams {
            response_time_s_per_mps: 0.0,
            ..*d.params()
        })
        .unwrap();
        let mean = no_lead.feedforward_curvature(&path, 97.0, v);
        assert!(mean > 0.0 && mean < 0.5 / r, "{mean}");
        // At a standstill the window is 1 m and the lead vanishes.
        assert_eq!(d.feedforward_curvature(&path, 90.0, 0.0), 0.0);
    }

    #[test]
    fn lag_and_rate_limit() {
        // First update primes the wheel at the command; then the lag or the rate limit.
        let r = 60.0;
        let path = Path::circle([0.0, r], r, Turn::Left).unwrap();
        let line = Path::line([0.0, 0.0], 0.0).unwrap();
        let inputs = on_circle(r, 0.0, 15.0, 0.0);
        let want = RATIO * (L / r).atan();
        // Lag 0.1 s, no rate limit: after 100 ms the wheel has made 1 − 1/e of the way.
        let d = driver(0.1, None);
        let mut s = d.initial_state();
        let mut straight = inputs;
        straight.yaw_rate_radps = 0.0;
        d.update(&line, &mut s, &straight, 0.001);
        assert_eq!(s.steering_wheel_rad(), 0.0);
        let mut sw = 0.0;
        for _ in 0..100 {
            sw = d.update(&path, &mut s, &inputs, 0.001);
        }
        assert!(
            (sw / want - (1.0 - (-1.0_f64).exp())).abs() < 1e-9,
            "{}",
            sw / want
        );
        // Rate limit 1 rad/s, no lag: 0.1 rad after 100 ms.
        let d = driver(0.0, Some(1.0));
        let mut s = d.initial_state();
        d.update(&line, &mut s, &straight, 0.001);
        for _ in 0..100 {
            sw = d.update(&path, &mut s, &inputs, 0.001);
        }
        assert!((sw - 0.1).abs() < 1e-9, "{sw}");
        // A step that is not > 0 leaves the wheel where it was.
        assert_eq!(d.update(&line, &mut s, &straight, 0.0), sw);
        assert_eq!(s.steering_wheel_rad(), sw);
    }

    #[test]
    fn arc_displacement_is_continuous_at_zero() {
        for turn in [1e-7, -1e-7, 2e-6, -2e-6] {
            let (a0, l0) = arc_displacement(20.0, turn);
            let half = 0.5 * turn;
            let (a1, l1) = (
                20.0 * turn.sin() / turn,
                2.0 * 20.0 * half.sin() * half.sin() / turn,
            );
            assert!((a0 - a1).abs() < 1e-10 && (l0 - l1).abs() < 1e-10, "{turn}");
        }
        let (a, l) = arc_displacement(10.0, FRAC_PI_2);
        let radius = 10.0 / FRAC_PI_2;
        assert!((a - radius).abs() < 1e-12 && (l - radius).abs() < 1e-12);
    }

    #[test]
    fn validation_names_the_field() {
        let e = PreviewDriver::new(PreviewDriverParams::new(0.0, 16.0)).unwrap_err();
        assert_eq!(e.field(), "wheelbase_m");
        for (params, field) in [
            (
                PreviewDriverParams {
                    feedback_gain: 0.0,
                    ..PreviewDriverParams::new(3.0, 16.0)
                },
                "feedback_gain",
            ),
            (
                PreviewDriverParams {
                    course_damping: -0.1,
                    ..PreviewDriverParams::new(3.0, 16.0)
                },
                "course_damping",
            ),
            (
                PreviewDriverParams {
                    understeer_gradient_rad_per_mps2: f64::NAN,
                    ..PreviewDriverParams::new(3.0, 16.0)
                },
                "understeer_gradient_rad_per_mps2",
            ),
            (
                PreviewDriverParams {
                    max_steering_wheel_rate_radps: Some(0.0),
                    ..PreviewDriverParams::new(3.0, 16.0)
                },
                "max_steering_wheel_rate_radps",
            ),
        ] {
            assert_eq!(PreviewDriver::new(params).unwrap_err().field(), field);
        }
    }
}
