use crate::error::{ParamError, positive};
use crate::orifice::{FlowRegime, Nozzle};
use crate::params::{AirSpringParams, ValveFlow};

/// What advances in time in one corner's air spring.
///
/// The air masses are the state; pressures are algebraic functions of mass and volume and
/// are never integrated, so the closed spring has no drift. The total mass is stored and the
/// auxiliary mass derived from it, so the air in the spring is conserved bit for bit: the
/// valve only moves mass between the chambers (there is no levelling compressor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirSpringState {
    main_mass_kg: f64,
    total_mass_kg: f64,
    /// Flow-area fraction of the valve, 0 (closed) to 1 (open).
    valve_opening: f64,
    valve_commanded_open: bool,
}

impl AirSpringState {
    /// A state with the given chamber masses and a valve at rest, fully open or closed.
    pub fn from_masses(main_mass_kg: f64, aux_mass_kg: f64, valve_open: bool) -> Self {
        Self {
            main_mass_kg,
            total_mass_kg: main_mass_kg + aux_mass_kg,
            valve_opening: if valve_open { 1.0 } else { 0.0 },
            valve_commanded_open: valve_open,
        }
    }

    /// Air mass in the main chamber [kg].
    pub fn main_mass_kg(&self) -> f64 {
        self.main_mass_kg
    }

    /// Air mass in the auxiliary chamber [kg].
    pub fn aux_mass_kg(&self) -> f64 {
        self.total_mass_kg - self.main_mass_kg
    }

    /// Air mass in the whole spring [kg]; constant over the spring's life.
    pub fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }

    /// The valve's flow-area fraction: 0 closed, 1 open, in between while it travels.
    pub fn valve_opening(&self) -> f64 {
        self.valve_opening
    }

    /// The last valve command: true for open (soft).
    pub fn valve_commanded_open(&self) -> bool {
        self.valve_commanded_open
    }
}

/// One corner's multichamber air spring, compiled from validated parameters and the static
/// corner load. Immutable; the changing part is [`AirSpringState`].
///
/// Gas law: both chambers follow p = p₀ (ρ/ρ₀)ⁿ with one common reference state (p₀, ρ₀), the
/// static pressure that carries the corner load at zero stroke with the valve open. This makes
/// the soft map unique whatever the switching history (the heat of throttling is taken as
/// exchanged with the walls). Force: F = (p_main − p_atm)·A, positive pushing body and wheel
/// apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirSpring {
    params: AirSpringParams,
    static_load_n: f64,
    reference_pressure_pa: f64,
    reference_density_kg_per_m3: f64,
    valve_area_m2: f64,
    /// ln(√p₀ · ρ₀^(−n/2)), the constant part of the nozzle prefactor √(p_up ρ_up).
    ln_prefactor: f64,
    nozzle: Nozzle,
}

impl AirSpring {
    /// Validates `params` and sets the reference state so that the spring carries
    /// `static_load_n` [N] at zero stroke: p₀ = W/A + p_atm, at the reference temperature.
    pub fn new(params: AirSpringParams, static_load_n: f64) -> Result<Self, ParamError> {
        params.validate()?;
        positive("static_load_n", static_load_n)?;
        let reference_pressure_pa =
            static_load_n / params.piston_area_m2 + params.atmospheric_pressure_pa;
        let reference_density_kg_per_m3 = reference_pressure_pa
            / (params.gas_constant_j_per_kg_k * params.reference_temperature_k);
        Ok(Self {
            params,
            static_load_n,
            reference_pressure_pa,
            reference_density_kg_per_m3,
            valve_area_m2: params.valve.effective_area_m2(),
            ln_prefactor: 0.5 * reference_pressure_pa.ln()
                - 0.5 * params.polytropic_index * reference_density_kg_per_m3.ln(),
            nozzle: Nozzle::new(
                params.valve.heat_capacity_ratio,
                params.valve.laminar_pressure_ratio,
            ),
        })
    }

    /// The parameters this spring was built from.
    pub fn params(&self) -> &AirSpringParams {
        &self.params
    }

    /// The corner load the spring carries at zero stroke [N].
    pub fn static_load_n(&self) -> f64 {
        self.static_load_n
    }

    /// Static absolute pressure p₀ [Pa].
    pub fn reference_pressure_pa(&self) -> f64 {
        self.reference_pressure_pa
    }

    /// Air density at p₀ and the reference temperature [kg/m³].
    pub fn reference_density_kg_per_m3(&self) -> f64 {
        self.reference_density_kg_per_m3
    }

    /// The nozzle constants of the valve port.
    pub fn nozzle(&self) -> &Nozzle {
        &self.nozzle
    }

    /// Main-chamber volume at `stroke_m` [m³]: V_m0 − A·z, floored at the minimum volume.
    pub fn main_volume_m3(&self, stroke_m: f64) -> f64 {
        (self.params.main_volume_m3 - self.params.piston_area_m2 * stroke_m)
            .max(self.params.min_main_volume_m3)
    }

    /// The static state: both chambers at p₀ at zero stroke, the valve open or closed. Starting
    /// closed this way gives no kick at the first opening.
    pub fn static_state(&self, valve_open: bool) -> AirSpringState {
        let rho = self.reference_density_kg_per_m3;
        AirSpringState::from_masses(
            rho * self.params.main_volume_m3,
            rho * self.params.aux_volume_m3,
            valve_open,
        )
    }

    /// Absolute pressure [Pa] of air at `density` on the common polytrope.
    pub fn pressure_pa(&self, density_kg_per_m3: f64) -> f64 {
        self.reference_pressure_pa
            * (density_kg_per_m3 / self.reference_density_kg_per_m3)
                .powf(self.params.polytropic_index)
    }

    /// Density [kg/m³] at absolute pressure `pressure_pa` on the common polytrope.
    pub fn density_kg_per_m3(&self, pressure_pa: f64) -> f64 {
        self.reference_density_kg_per_m3
            * (pressure_pa / self.reference_pressure_pa).powf(1.0 / self.params.polytropic_index)
    }

    /// Absolute main-chamber pressure [Pa] at `stroke_m`.
    pub fn main_pressure_pa(&self, state: &AirSpringState, stroke_m: f64) -> f64 {
        self.pressure_pa(state.main_mass_kg / self.main_volume_m3(stroke_m))
    }

    /// Absolute auxiliary-chamber pressure [Pa].
    pub fn aux_pressure_pa(&self, state: &AirSpringState) -> f64 {
        self.pressure_pa(state.aux_mass_kg() / self.params.aux_volume_m3)
    }

    /// Spring force [N] at `stroke_m`, positive pushing body and wheel apart:
    /// F = (p_main − p_atm)·A. Only the main chamber acts on the piston.
    pub fn force_n(&self, state: &AirSpringState, stroke_m: f64) -> f64 {
        (self.main_pressure_pa(state, stroke_m) - self.params.atmospheric_pressure_pa)
            * self.params.piston_area_m2
    }

    /// Signed mass flow through the valve [kg/s], positive from main to auxiliary, for the
    /// given chamber masses, main volume and valve opening fraction.
    pub fn mass_flow_kgps(
        &self,
        main_mass_kg: f64,
        aux_mass_kg: f64,
        main_volume_m3: f64,
        valve_opening: f64,
    ) -> f64 {
        let rho_main = main_mass_kg / main_volume_m3;
        let rho_aux = aux_mass_kg / self.params.aux_volume_m3;
        if rho_main == rho_aux || valve_opening <= 0.0 {
            return 0.0;
        }
        let (rho_up, rho_down, sign) = if rho_main > rho_aux {
            (rho_main, rho_aux, 1.0)
        } else {
            (rho_aux, rho_main, -1.0)
        };
        // Common polytrope: p_dn/p_up = (ρ_dn/ρ_up)ⁿ, and p_up = p₀ (ρ_up/ρ₀)ⁿ so the nozzle
        // prefactor √(p_up ρ_up) = √p₀ · ρ₀^(−n/2) · ρ_up^((n+1)/2): two logarithms and two
        // exponentials per evaluation, no powf or sqrt on the hot path.
        let n = self.params.polytropic_index;
        let ln_up = rho_up.ln();
        let ln_r = n * (rho_down.ln() - ln_up);
        let ratio = ln_r.exp();
        let root_p_rho = (self.ln_prefactor + 0.5 * (n + 1.0) * ln_up).exp();
        let area = self.valve_area_m2 * valve_opening;
        sign * area * root_p_rho * self.nozzle.psi_from_log(ratio, ln_r)
    }

    /// The branch of the nozzle formula the valve would be in at `stroke_m` if it opened now.
    pub fn flow_regime(&self, state: &AirSpringState, stroke_m: f64) -> FlowRegime {
        let p_main = self.main_pressure_pa(state, stroke_m);
        let p_aux = self.aux_pressure_pa(state);
        self.nozzle.regime(p_main.min(p_aux) / p_main.max(p_aux))
    }

    /// Advances the spring over one step of `dt_secs` at the step's final `stroke_m`, with the
    /// controller's valve command. Returns the air mass moved from main to auxiliary [kg]
    /// (negative: the other way).
    ///
    /// Order inside the step (the stroke is the one after the mechanics were integrated):
    /// the valve travels towards the command, then air flows. The orifice update is implicit
    /// Euler, δ = dt·q(m_main − δ, m_aux + δ), solved on the bracket between no transfer and
    /// full equalisation: unconditionally stable, the pressure difference never changes sign,
    /// and the transfer is subtracted from one chamber and added to the other.
    pub fn step(
        &self,
        state: &mut AirSpringState,
        stroke_m: f64,
        valve_open: bool,
        dt_secs: f64,
    ) -> f64 {
        state.valve_commanded_open = valve_open;
        let target = if valve_open { 1.0 } else { 0.0 };
        let response = self.params.valve.response_time_secs;
        let remaining = target - state.valve_opening;
        let travel = if response > 0.0 {
            dt_secs / response
        } else {
            f64::INFINITY
        };
        // Snap to the end when the last bit of travel is within rounding of one step's travel.
        state.valve_opening = if remaining.abs() <= travel * (1.0 + 1e-9) {
            target
        } else {
            state.valve_opening + travel.copysign(remaining)
        };
        if state.valve_opening <= 0.0 {
            return 0.0;
        }

        let main_volume = self.main_volume_m3(stroke_m);
        let total = state.total_mass_kg;
        let main = state.main_mass_kg;
        let main_at_equal_pressure =
            total * main_volume / (main_volume + self.params.aux_volume_m3);
        let transfer = match self.params.valve.flow {
            ValveFlow::Instantaneous => main - main_at_equal_pressure,
            ValveFlow::Orifice => self.implicit_transfer(
                main,
                total,
                main_volume,
                main - main_at_equal_pressure,
                state.valve_opening,
                dt_secs,
            ),
        };
        state.main_mass_kg = main - transfer;
        transfer
    }

    /// Solves g(δ) = δ − dt·q(m_main − δ, m_aux + δ) = 0 for δ between 0 and the equalising
    /// transfer `to_equal`. With u = |δ|, h(u) = u − dt·|q| is increasing, h(0) = −dt·|q₀| ≤ 0
    /// and h(|to_equal|) = |to_equal| ≥ 0 (no flow at equal pressures), so both ends are known
    /// without evaluating the flow. The Illinois variant of regula falsi keeps the bracket and
    /// converges superlinearly; it needs 1–3 flow evaluations near equalisation, where the
    /// laminar branch makes h almost linear.
    fn implicit_transfer(
        &self,
        main: f64,
        total: f64,
        main_volume: f64,
        to_equal: f64,
        opening: f64,
        dt: f64,
    ) -> f64 {
        let span = to_equal.abs();
        if span == 0.0 {
            return 0.0;
        }
        let sign = to_equal.signum();
        let h = |u: f64| {
            let delta = sign * u;
            u - dt
                * sign
                * self.mass_flow_kgps(main - delta, total - main + delta, main_volume, opening)
        };
        // Mass resolution: 1e-9 of the spring's air, ~1.7e-11 kg, which is ~1.5 mPa of chamber
        // pressure (dp/dm = n p/m ≈ 9e7 Pa/kg): 20 µN of force. The masses stay exactly
        // conserved whatever the tolerance: δ leaves one chamber and enters the other.
        let tolerance = 1e-9 * total;
        let (mut lo, mut h_lo) = (0.0, h(0.0));
        let (mut hi, mut h_hi) = (span, span);
        if h_lo >= 0.0 {
            return 0.0;
        }
        let mut last_side = 0_i8;
        let mut u = span;
        for _ in 0..100 {
            u = (lo * h_hi - hi * h_lo) / (h_hi - h_lo);
            if !(u > lo && u < hi) {
                u = 0.5 * (lo + hi);
            }
            let h_u = h(u);
            if h_u.abs() <= tolerance || hi - lo <= tolerance {
                break;
            }
            if h_u < 0.0 {
                lo = u;
                h_lo = h_u;
                if last_side == -1 {
                    h_hi *= 0.5;
                }
                last_side = -1;
            } else {
                hi = u;
                h_hi = h_u;
                if last_side == 1 {
                    h_lo *= 0.5;
                }
                last_side = 1;
            }
        }
        sign * u
    }

    /// The kick force [N] an opening would give now at `stroke_m`: the force once the chambers
    /// have equalised (same stroke, same total air) minus the force now. Zero when the stroke is
    /// back at the closing stroke (`docs/model/air-spring.md`, section "Kick force at opening");
    /// negative when the corner is more compressed than when it closed.
    pub fn kick_if_opened_n(&self, state: &AirSpringState, stroke_m: f64) -> f64 {
        self.force_on_soft_map(state.total_mass_kg, stroke_m) - self.force_n(state, stroke_m)
    }

    /// The soft map [N]: the force at `stroke_m` with the valve open and the chambers at equal
    /// pressure, for the static air mass. The same curve whatever the switching history.
    pub fn soft_force_n(&self, stroke_m: f64) -> f64 {
        let total = self.reference_density_kg_per_m3
            * (self.params.main_volume_m3 + self.params.aux_volume_m3);
        self.force_on_soft_map(total, stroke_m)
    }

    /// The hard map [N]: the force at `stroke_m` with the valve closed at `closing_stroke_m`
    /// after it had been open (on the soft map) before closing.
    pub fn hard_force_n(&self, stroke_m: f64, closing_stroke_m: f64) -> f64 {
        let state = self.closed_at(closing_stroke_m);
        self.force_n(&state, stroke_m)
    }

    /// The state of a spring that sat open at `closing_stroke_m` and was closed there.
    pub fn closed_at(&self, closing_stroke_m: f64) -> AirSpringState {
        let static_state = self.static_state(true);
        let total = static_state.total_mass_kg();
        let main_volume = self.main_volume_m3(closing_stroke_m);
        let main = total * main_volume / (main_volume + self.params.aux_volume_m3);
        AirSpringState::from_masses(main, total - main, false)
    }

    fn force_on_soft_map(&self, total_mass_kg: f64, stroke_m: f64) -> f64 {
        let volume = self.main_volume_m3(stroke_m) + self.params.aux_volume_m3;
        (self.pressure_pa(total_mass_kg / volume) - self.params.atmospheric_pressure_pa)
            * self.params.piston_area_m2
    }

    /// Linearised stiffness of the open (soft) spring at the design point [N/m]:
    /// k = n p₀ A² / (V_m0 + V_a).
    pub fn soft_stiffness_n_per_m(&self) -> f64 {
        let p = &self.params;
        p.polytropic_index * self.reference_pressure_pa * p.piston_area_m2.powi(2)
            / (p.main_volume_m3 + p.aux_volume_m3)
    }

    /// Linearised stiffness of the closed (hard) spring at the design point [N/m]:
    /// k = n p₀ A² / V_m0.
    pub fn hard_stiffness_n_per_m(&self) -> f64 {
        let p = &self.params;
        p.polytropic_index * self.reference_pressure_pa * p.piston_area_m2.powi(2)
            / p.main_volume_m3
    }

    /// Local linearised stiffness dF/dz [N/m] of this state at `stroke_m`: n p A²/V with the
    /// main volume if the valve is closed, or the total volume and the equalised pressure if
    /// it is open (the orifice's quasi-static limit; a finite port is stiffer above ~5 Hz).
    pub fn stiffness_n_per_m(&self, state: &AirSpringState, stroke_m: f64) -> f64 {
        let p = &self.params;
        let (mass, volume) = if state.valve_opening > 0.0 {
            (
                state.total_mass_kg,
                self.main_volume_m3(stroke_m) + p.aux_volume_m3,
            )
        } else {
            (state.main_mass_kg, self.main_volume_m3(stroke_m))
        };
        p.polytropic_index * self.pressure_pa(mass / volume) * p.piston_area_m2.powi(2) / volume
    }

    /// The stroke [m] at which this state's map gives `force_n`: the closed map of the trapped
    /// main mass, or the soft map of the whole mass if the valve is open (at equal pressure).
    /// `None` when no stroke gives that force (below −p_atm·A, or a volume out of range).
    pub fn stroke_at_force_m(&self, state: &AirSpringState, force_n: f64) -> Option<f64> {
        let p = &self.params;
        let pressure = force_n / p.piston_area_m2 + p.atmospheric_pressure_pa;
        if !(pressure > 0.0) {
            return None;
        }
        let density = self.density_kg_per_m3(pressure);
        let main_volume = if state.valve_opening > 0.0 {
            state.total_mass_kg / density - p.aux_volume_m3
        } else {
            state.main_mass_kg / density
        };
        (main_volume > p.min_main_volume_m3)
            .then(|| (p.main_volume_m3 - main_volume) / p.piston_area_m2)
    }
}
