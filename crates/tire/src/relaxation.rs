//! First-order (stretched-string) relaxation of the contact slips; see [`TireState`].

/// Relaxation state of one tire: slip-equivalent tread deflections, m.
///
/// Plain `Copy` data, part of the simulator state. `Default` is the relaxed tire.
///
/// The tread is represented by one slip-equivalent deflection per direction, u
/// (longitudinal) and v (lateral), obeying the first-order single-contact-point model
/// (Pacejka 2006, ch. 7)
///
/// ```text
/// σκ du/dt + |Vx| u = −σκ Vsx        κ'     = u / σκ
/// σα dv/dt + |Vx| v =  σα Vsy        tan α' = v / σα
/// ```
///
/// with Vsx = Vx − Ω Re and Vsy the slip velocities of the contact point. In steady state
/// κ' = −Vsx / |Vx| and tan α' = Vsy / |Vx|, the kinematic slips; at standstill the
/// equations become pure integrators, so the deflection (and with it the force) acts like
/// a spring holding a parked vehicle.
///
/// Each step is the exact solution over `dt` with the velocities held,
/// `q ← q e^(−x) + w dt (1 − e^(−x)) / x` with `x = |Vx| dt / σ`: unconditionally stable
/// and equal to the explicit integrator `q ← q + w dt` at `Vx = 0`.
///
/// Two additions make the model behave at and near standstill:
///
/// * **Sliding limit.** A real tread cannot store more deflection than the friction force
///   can hold; beyond that the contact slides. The deflection is therefore bounded by
///   `σ · max(s_sat, |kinematic slip|)`, where `s_sat = 3 |D| / K` (B·s = 3 / C, at or
///   just past the peak of the curve) is the slip at which the force is saturated. While the wheel is being dragged the kinematic slip is large and
///   the bound inactive; once the sliding stops, the stored deflection drops to the
///   saturated one, so a tire pushed sideways at standstill does not spring back by the
///   whole distance it slid.
/// * **Low-speed damping.** At standstill the deflection is an undamped spring. Below
///   `low_speed_damping_speed_mps` a damping force `−c w(Vx) Vs` is added through the slip,
///   `κ'' = κ' − c w Vsx / Kxκ`, `tan α'' = tan α' + c w Vsy / |Kyα|`, with the fade
///   `w = (1 + cos(π |Vx| / V_low)) / 2`. Passing it through the Magic Formula bounds it by
///   the friction force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TireState {
    /// u, m: the transient slip ratio is `u / relaxation_length_longitudinal_m`.
    /// Positive after drive slip (the force it produces points forward).
    pub longitudinal_deflection_m: f64,
    /// v, m: the transient slip-angle tangent is `v / relaxation_length_lateral_m`.
    /// Positive after the contact point slid to the left (the force it produces points
    /// to the right).
    pub lateral_deflection_m: f64,
}

/// Advances `σ dq/dt + speed q = σ drive` by `dt` exactly, with `speed ≥ 0` and `drive`
/// held constant over the step.
pub(crate) fn advance(q: f64, drive_mps: f64, speed_mps: f64, length_m: f64, dt_secs: f64) -> f64 {
    let x = speed_mps * dt_secs * (1.0 / length_m);
    // gain = (1 − e^(−x)) / x, decay = e^(−x).
    let (decay, gain) = if x < 0.125 {
        // Usual simulation steps (x = |Vx| dt / σ ≈ 0.08 at 25 m/s, 1 ms, σ = 0.3 m):
        // Taylor series of the gain to x¹⁰ (next term < 1e-18); no cancellation in the decay.
        let gain = x_phi_series(x);
        (1.0 - x * gain, gain)
    } else {
        let decay_minus_one = (-x).exp_m1();
        (1.0 + decay_minus_one, -decay_minus_one / x)
    };
    q * decay + drive_mps * dt_secs * gain
}

/// (1 − e^(−x)) / x = Σ (−x)ⁿ / (n + 1)! for 0 ≤ x < 0.125, to n = 10 (Estrin's scheme).
fn x_phi_series(x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    (1.0 - x * (1.0 / 2.0))
        + x2 * (1.0 / 6.0 - x * (1.0 / 24.0))
        + x4 * ((1.0 / 120.0 - x * (1.0 / 720.0)) + x2 * (1.0 / 5040.0 - x * (1.0 / 40320.0)))
        + x8 * ((1.0 / 362880.0 - x * (1.0 / 3628800.0)) + x2 * (1.0 / 39916800.0))
}

/// Saturation slip as a multiple of |D| / |K| (the slip at which a linear curve would
/// reach the peak force): 3 |D| / K puts B·s = 3 / C at or just past the peak of the
/// pure-slip curves for usual shape factors (C = 1.2 … 1.7).
const SATURATION_FACTOR: f64 = 3.0;

/// Applies the sliding limit `|q| ≤ σ max(s_sat, |drive| / speed)` with
/// `s_sat = 3 |D| / |K|` from the curve's peak force and slip stiffness (see
/// [`TireState`]). Never panics, whatever the inputs; no limit when the stiffness is 0.
pub(crate) fn limit_to_sliding(
    q: f64,
    drive_mps: f64,
    speed_mps: f64,
    length_m: f64,
    peak_force_n: f64,
    stiffness_n: f64,
) -> f64 {
    // |q| / σ ≤ 3 |D| / |K|, tested without a division on the common path.
    let saturated_force = SATURATION_FACTOR * peak_force_n.abs() * length_m;
    let stiffness = stiffness_n.abs();
    if q.abs() * stiffness > saturated_force {
        let saturated = saturated_force / stiffness;
        let kinematic = if drive_mps == 0.0 {
            0.0
        } else if speed_mps > 0.0 {
            length_m * drive_mps.abs() / speed_mps
        } else {
            f64::INFINITY
        };
        let bound = saturated.max(kinematic);
        q.max(-bound).min(bound)
    } else {
        // Within the saturated deflection, or NaN somewhere: unchanged.
        q
    }
}

/// Weight of the low-speed damping: 1 at standstill, 0 from `fade_speed_mps` up, with a
/// raised-cosine transition.
pub(crate) fn low_speed_weight(speed_mps: f64, fade_speed_mps: f64) -> f64 {
    if speed_mps < fade_speed_mps {
        0.5 * (1.0 + (std::f64::consts::PI * speed_mps / fade_speed_mps).cos())
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_update_matches_the_analytic_solution() {
        // q(t) = q_ss + (q0 − q_ss) e^(−V t / σ), q_ss = σ w / V.
        let (sigma, v, w, q0) = (0.5, 20.0, 0.7, -0.1);
        let q_ss = sigma * w / v;
        let mut q = q0;
        for _ in 0..10 {
            q = advance(q, w, v, sigma, 0.001);
        }
        let exact = q_ss + (q0 - q_ss) * (-v * 0.01 / sigma).exp();
        assert!((q - exact).abs() < 1e-14);
    }

    #[test]
    fn update_is_an_integrator_at_standstill_and_stable_for_huge_steps() {
        assert_eq!(advance(0.25, 2.0, 0.0, 0.3, 0.5), 1.25);
        // Huge step: lands on the steady state.
        let q = advance(123.0, 1.0, 30.0, 0.3, 1e6);
        assert!((q - 0.3 / 30.0).abs() < 1e-12);
        // Tiny speed: still finite and close to the integrator.
        let q = advance(0.0, 1.0, 1e-300, 0.3, 0.001);
        assert!((q - 0.001).abs() < 1e-15);
    }

    #[test]
    fn series_branch_matches_the_library() {
        for i in 0..=1300 {
            let x = f64::from(i) * 1e-4;
            let exact = if x > 0.0 { -(-x).exp_m1() / x } else { 1.0 };
            assert!((x_phi_series(x) - exact).abs() <= 2.0 * f64::EPSILON, "{x}");
            let decay = 1.0 - x * x_phi_series(x);
            assert!((decay - (-x).exp()).abs() <= 2.0 * f64::EPSILON, "{x}");
        }
    }

    #[test]
    fn sliding_limit() {
        // Saturation slip 3 · 1000 / 15000 = 0.2, saturated deflection 0.5 · 0.2 = 0.1 m.
        let (d, k) = (1000.0, 15000.0);
        // Being dragged at standstill: no limit.
        assert_eq!(limit_to_sliding(5.0, 1.0, 0.0, 0.5, d, k), 5.0);
        // Sliding stopped: back to the saturated deflection.
        assert!((limit_to_sliding(5.0, 0.0, 0.0, 0.5, d, k) - 0.1).abs() < 1e-15);
        assert!((limit_to_sliding(-5.0, 0.0, 3.0, 0.5, -d, -k) + 0.1).abs() < 1e-15);
        // At speed the kinematic slip sets the bound.
        assert_eq!(limit_to_sliding(5.0, 10.0, 10.0, 0.5, d, k), 0.5);
        // Inside the bound: unchanged.
        assert_eq!(limit_to_sliding(0.05, 0.0, 0.0, 0.5, d, k), 0.05);
        // No stiffness: no limit. NaN must not panic.
        assert_eq!(limit_to_sliding(5.0, 0.0, 0.0, 0.5, d, 0.0), 5.0);
        assert_eq!(limit_to_sliding(0.05, 0.0, 0.0, 0.5, f64::NAN, k), 0.05);
    }

    #[test]
    fn low_speed_weight_fades_out() {
        assert_eq!(low_speed_weight(0.0, 1.0), 1.0);
        assert!((low_speed_weight(0.5, 1.0) - 0.5).abs() < 1e-15);
        assert_eq!(low_speed_weight(1.0, 1.0), 0.0);
        assert_eq!(low_speed_weight(30.0, 1.0), 0.0);
    }
}
