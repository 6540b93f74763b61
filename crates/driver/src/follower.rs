//! The path followers a [`Driver`](crate::Driver) can steer with, and the driver's hands
//! they share.

use crate::driver::VehicleObservation;
use crate::path::Path;
use crate::preview::{PreviewDriver, PreviewInputs, PreviewState};
use crate::pursuit::{PurePursuit, PursuitInputs, PursuitState};

/// A path-following steering law: the preview-predictive driver (the one to use on a
/// dynamic car) or pure pursuit (a geometric law for a kinematic one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathFollower {
    /// Pure pursuit of a goal point on the path ([`PurePursuit`]).
    PurePursuit(PurePursuit),
    /// Preview-predictive following ([`PreviewDriver`]).
    Preview(PreviewDriver),
}

impl From<PurePursuit> for PathFollower {
    fn from(follower: PurePursuit) -> Self {
        Self::PurePursuit(follower)
    }
}

impl From<PreviewDriver> for PathFollower {
    fn from(follower: PreviewDriver) -> Self {
        Self::Preview(follower)
    }
}

/// Everything a [`PathFollower`] carries from one step to the next: the state of the
/// follower it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FollowerState {
    /// Of a [`PathFollower::PurePursuit`].
    PurePursuit(PursuitState),
    /// Of a [`PathFollower::Preview`].
    Preview(PreviewState),
}

impl Default for FollowerState {
    /// The initial state of a preview driver.
    fn default() -> Self {
        Self::Preview(PreviewState::default())
    }
}

impl FollowerState {
    /// The steering-wheel angle of the last update, rad (0 before the first).
    #[must_use]
    pub fn steering_wheel_rad(&self) -> f64 {
        match self {
            Self::PurePursuit(s) => s.steering_wheel_rad(),
            Self::Preview(s) => s.steering_wheel_rad(),
        }
    }

    /// The pure-pursuit state, if this is one.
    #[must_use]
    pub fn pursuit(&self) -> Option<&PursuitState> {
        match self {
            Self::PurePursuit(s) => Some(s),
            Self::Preview(_) => None,
        }
    }

    /// The preview driver's state, if this is one.
    #[must_use]
    pub fn preview(&self) -> Option<&PreviewState> {
        match self {
            Self::Preview(s) => Some(s),
            Self::PurePursuit(_) => None,
        }
    }

    /// Offset of the rear axle from the path at the last update, positive left, m; `None`
    /// before the first.
    #[must_use]
    pub fn lateral_offset_m(&self) -> Option<f64> {
        match self {
            Self::PurePursuit(s) => s.report().map(|r| r.lateral_offset_m),
            Self::Preview(s) => s.report().map(|r| r.lateral_offset_m),
        }
    }
}

impl PathFollower {
    /// Steering wheel centred, no path hint.
    #[must_use]
    pub fn initial_state(&self) -> FollowerState {
        match self {
            Self::PurePursuit(f) => FollowerState::PurePursuit(f.initial_state()),
            Self::Preview(f) => FollowerState::Preview(f.initial_state()),
        }
    }

    /// Advances the follower by `dt_secs` from what it sees in `obs` and returns the
    /// steering-wheel angle, rad (positive left). A `state` of the other kind of follower is
    /// replaced by this one's initial state first.
    pub fn update(
        &self,
        path: &Path,
        state: &mut FollowerState,
        obs: &VehicleObservation,
        dt_secs: f64,
    ) -> f64 {
        match self {
            Self::PurePursuit(f) => {
                let inputs = PursuitInputs {
                    rear_axle_xy_m: obs.rear_axle_position_xy_m,
                    yaw_rad: obs.yaw_rad,
                    forward_speed_mps: obs.forward_speed_mps,
                };
                if let FollowerState::PurePursuit(s) = state {
                    return f.update(path, s, &inputs, dt_secs);
                }
                let mut s = f.initial_state();
                let steering = f.update(path, &mut s, &inputs, dt_secs);
                *state = FollowerState::PurePursuit(s);
                steering
            }
            Self::Preview(f) => {
                let inputs = PreviewInputs {
                    rear_axle_xy_m: obs.rear_axle_position_xy_m,
                    yaw_rad: obs.yaw_rad,
                    forward_speed_mps: obs.forward_speed_mps,
                    lateral_speed_mps: obs.lateral_speed_mps,
                    yaw_rate_radps: obs.yaw_rate_radps,
                };
                if let FollowerState::Preview(s) = state {
                    return f.update(path, s, &inputs, dt_secs);
                }
                let mut s = f.initial_state();
                let steering = f.update(path, &mut s, &inputs, dt_secs);
                *state = FollowerState::Preview(s);
                steering
            }
        }
    }
}

/// The driver's hands: moves the steering wheel from `current` towards `command` over
/// `dt_secs` through a first-order lag of time constant `lag_s` (none if 0) and a rate
/// limit (none if `None`), and keeps it within `±max_rad`.
pub(crate) fn steer_towards(
    current: f64,
    command: f64,
    dt_secs: f64,
    lag_s: f64,
    max_rate_radps: Option<f64>,
    max_rad: f64,
) -> f64 {
    let mut change = command - current;
    if lag_s > 0.0 {
        change *= -(-dt_secs / lag_s).exp_m1();
    }
    if let Some(rate) = max_rate_radps {
        change = change.clamp(-rate * dt_secs, rate * dt_secs);
    }
    (current + change).clamp(-max_rad, max_rad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preview::PreviewDriverParams;
    use crate::pursuit::PurePursuitParams;

    #[test]
    fn a_state_of_the_other_follower_is_replaced() {
        let path = Path::line([0.0, 1.0], 0.0).unwrap();
        let obs = VehicleObservation {
            time_s: 0.0,
            rear_axle_position_xy_m: [0.0, 0.0],
            yaw_rad: 0.0,
            forward_speed_mps: 20.0,
            lateral_speed_mps: 0.0,
            yaw_rate_radps: 0.0,
        };
        let pursuit: PathFollower = PurePursuit::new(PurePursuitParams::new(3.0, 16.0))
            .unwrap()
            .into();
        let preview: PathFollower = PreviewDriver::new(PreviewDriverParams::new(3.0, 16.0))
            .unwrap()
            .into();
        for (follower, other) in [(pursuit, preview), (preview, pursuit)] {
            let mut state = other.initial_state();
            let steering = follower.update(&path, &mut state, &obs, 0.001);
            assert_eq!(state, {
                let mut fresh = follower.initial_state();
                follower.update(&path, &mut fresh, &obs, 0.001);
                fresh
            });
            assert_eq!(state.steering_wheel_rad(), steering);
            assert_eq!(state.lateral_offset_m(), Some(-1.0));
        }
    }
}
