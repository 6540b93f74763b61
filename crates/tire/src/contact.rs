//! One tire–road contact advanced in time: inputs, outputs and [`step`].

use crate::magic_formula::LoadPoint;
use crate::params::TireParams;
use crate::relaxation::{TireState, advance, limit_to_sliding, low_speed_weight};
use crate::rolling_resistance::rolling_resistance_moment_nm;
use crate::vertical::{effective_rolling_radius_m, radial_load_n};

/// Kinematics of the contact for one step, in the wheel's road-plane frame (ISO: x along
/// the wheel heading, y to the left, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput {
    /// Forward velocity of the contact point (the wheel centre projected on the road) along
    /// the wheel heading, in the road plane, m/s. Positive forward; may be negative
    /// (reversing).
    pub longitudinal_velocity_mps: f64,
    /// Velocity of the contact point along the wheel's lateral axis in the road plane, m/s,
    /// positive to the left. This is the lateral slip velocity Vsy.
    pub lateral_velocity_mps: f64,
    /// Wheel angular velocity about its axle (ISO +y), rad/s, positive when rolling forward.
    pub spin_rate_radps: f64,
    /// Radial overlap of the unloaded tire with the road, m, positive into the road.
    pub penetration_m: f64,
    /// Rate of that overlap, m/s, positive while compressing.
    pub penetration_rate_mps: f64,
    /// Inclination of the wheel plane, rad, positive for rotation about +x (top of the
    /// wheel leaning to the right).
    pub camber_rad: f64,
    /// Road friction relative to the surface the Magic Formula set was measured on
    /// (1 = as measured, ≈ 0.1 ice); multiplies the peak friction.
    pub road_friction: f64,
}

impl Default for ContactInput {
    /// At rest, not touching the road, on a nominal (μ = 1) surface.
    fn default() -> Self {
        ContactInput {
            longitudinal_velocity_mps: 0.0,
            lateral_velocity_mps: 0.0,
            spin_rate_radps: 0.0,
            penetration_m: 0.0,
            penetration_rate_mps: 0.0,
            camber_rad: 0.0,
            road_friction: 1.0,
        }
    }
}

/// What the road does to the tire during one step (ISO axes of the contact).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TireForces {
    /// Longitudinal force, N, positive forward.
    pub fx_n: f64,
    /// Lateral force, N, positive to the left.
    pub fy_n: f64,
    /// Vertical load, N, ≥ 0, pushing the wheel up.
    pub fz_n: f64,
    /// Rolling-resistance moment about the spin axis (ISO +y), N·m; opposes rolling.
    pub rolling_resistance_moment_nm: f64,
    /// Slip ratio the forces were evaluated at: the relaxed slip κ' plus the low-speed
    /// damping term (equal to κ' above the damping fade speed). Positive when driving.
    pub slip_ratio: f64,
    /// Slip angle the forces were evaluated at, rad: atan of the relaxed slip tangent plus
    /// the low-speed damping term. Positive when the contact slides to the left.
    pub slip_angle_rad: f64,
}

/// Advances the relaxation state by `dt_secs` and returns the contact forces at the end of
/// the step.
///
/// The load comes from [`radial_load_n`]; without load (tire off the road, or the damper
/// fully unloading it) all outputs are zero and the state is reset to relaxed, since an
/// unloaded tread carries no deflection. Otherwise the deflections are advanced exactly
/// with the step's velocities held (stable for any `dt_secs` and speed, see
/// [`TireState`]), and the Magic Formula is evaluated at the transient slips.
/// A non-positive or NaN `dt_secs` leaves the state unchanged.
///
/// Allocation-free; the outputs are finite for finite inputs.
pub fn step(
    params: &TireParams,
    state: &mut TireState,
    input: &ContactInput,
    dt_secs: f64,
) -> TireForces {
    let fz = radial_load_n(params, input.penetration_m, input.penetration_rate_mps);
    let Some(point) = LoadPoint::new(
        &params.magic_formula,
        fz,
        input.camber_rad,
        input.road_friction,
    ) else {
        *state = TireState::default();
        return TireForces::default();
    };
    let dt = if dt_secs > 0.0 { dt_secs } else { 0.0 };

    let vx = input.longitudinal_velocity_mps;
    let speed = vx.abs();
    let re = effective_rolling_radius_m(params, input.penetration_m);
    let vsx = vx - input.spin_rate_radps * re;
    let vsy = input.lateral_velocity_mps;
    let sigma_kappa = params.relaxation_length_longitudinal_m;
    let sigma_alpha = params.relaxation_length_lateral_m;

    let u = advance(
        state.longitudinal_deflection_m,
        -vsx,
        speed,
        sigma_kappa,
        dt,
    );
    let (peak_x, stiffness_x) = point.longitudinal_peak_and_stiffness();
    let u = limit_to_sliding(u, -vsx, speed, sigma_kappa, peak_x, stiffness_x);
    let v = advance(state.lateral_deflection_m, vsy, speed, sigma_alpha, dt);
    let (peak_y, stiffness_y) = point.lateral_peak_and_stiffness();
    let v = limit_to_sliding(v, vsy, speed, sigma_alpha, peak_y, stiffness_y);
    state.longitudinal_deflection_m = u;
    state.lateral_deflection_m = v;

    let mut kappa = u * (1.0 / sigma_kappa);
    let mut tan_alpha = v * (1.0 / sigma_alpha);
    let weight = low_speed_weight(speed, params.low_speed_damping_speed_mps);
    if weight > 0.0 {
        let kx = point.longitudinal_stiffness_n();
        if kx > 0.0 {
            kappa -= weight * params.low_speed_damping_longitudinal_n_s_per_m * vsx / kx;
        }
        let ky = point.cornering_stiffness_n();
        if ky > 0.0 {
            tan_alpha += weight * params.low_speed_damping_lateral_n_s_per_m * vsy / ky;
        }
    }

    let forces = point.forces(kappa, tan_alpha);
    TireForces {
        fx_n: forces.fx_n,
        fy_n: forces.fy_n,
        fz_n: fz,
        rolling_resistance_moment_nm: rolling_resistance_moment_nm(
            params,
            fz,
            input.spin_rate_radps,
            input.penetration_m,
        ),
        slip_ratio: kappa,
        slip_angle_rad: tan_alpha.atan(),
    }
}
