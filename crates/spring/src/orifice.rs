//! Compressible flow through the valve port: the isentropic nozzle, subsonic or choked, with
//! the ISO 6358 laminar band near equal pressures.
//!
//! With up = the chamber at the higher pressure and r = p_dn / p_up ∈ (0, 1]:
//! ```text
//! q = Cd·A_o · p_up / √(R T_up) · Ψ(r)
//! Ψ(r) = √( 2γ/(γ−1) · (r^(2/γ) − r^((γ+1)/γ)) )     r_cr < r ≤ r_lam  (subsonic)
//! Ψ(r) = Ψ_cr = √( γ (2/(γ+1))^((γ+1)/(γ−1)) )        r ≤ r_cr          (choked)
//! Ψ(r) = Ψ(r_lam) · (1 − r)/(1 − r_lam)                 r > r_lam         (laminar)
//! ```
//! Since T_up = p_up/(R ρ_up), the prefactor is p_up/√(R T_up) = √(p_up ρ_up).

/// Critical pressure ratio r_cr = (2/(γ+1))^(γ/(γ−1)) below which the port chokes.
pub fn critical_pressure_ratio(gamma: f64) -> f64 {
    (2.0 / (gamma + 1.0)).powf(gamma / (gamma - 1.0))
}

/// Which branch of the nozzle formula a pressure ratio falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlowRegime {
    /// r ≤ r_cr: sonic at the throat, flow independent of the downstream pressure.
    Choked,
    /// r_cr < r ≤ r_lam: the isentropic subsonic nozzle.
    Subsonic,
    /// r > r_lam: linear in Δp (regularises the √Δp singularity at equal pressures).
    Laminar,
}

/// The nozzle constants that depend only on γ and r_lam, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nozzle {
    gamma: f64,
    critical_ratio: f64,
    psi_critical: f64,
    laminar_ratio: f64,
    psi_laminar: f64,
    /// 2γ/(γ−1)
    subsonic_factor: f64,
}

impl Nozzle {
    /// Constants for heat-capacity ratio `gamma` and laminar ratio `laminar_ratio`.
    /// Both must have been validated ([`crate::ValveParams::validate`]).
    pub fn new(gamma: f64, laminar_ratio: f64) -> Self {
        let critical_ratio = critical_pressure_ratio(gamma);
        let psi_critical =
            (gamma * (2.0 / (gamma + 1.0)).powf((gamma + 1.0) / (gamma - 1.0))).sqrt();
        let subsonic_factor = 2.0 * gamma / (gamma - 1.0);
        let mut nozzle = Self {
            gamma,
            critical_ratio,
            psi_critical,
            laminar_ratio,
            psi_laminar: 0.0,
            subsonic_factor,
        };
        nozzle.psi_laminar = nozzle.psi_subsonic(laminar_ratio);
        nozzle
    }

    /// Critical pressure ratio r_cr.
    pub fn critical_ratio(&self) -> f64 {
        self.critical_ratio
    }

    /// Ψ at the choke, Ψ_cr (0.68473 for γ = 1.4).
    pub fn psi_critical(&self) -> f64 {
        self.psi_critical
    }

    /// The branch that the pressure ratio `r` = p_dn/p_up ∈ (0, 1] falls in.
    pub fn regime(&self, r: f64) -> FlowRegime {
        if r <= self.critical_ratio {
            FlowRegime::Choked
        } else if r <= self.laminar_ratio {
            FlowRegime::Subsonic
        } else {
            FlowRegime::Laminar
        }
    }

    fn psi_subsonic(&self, r: f64) -> f64 {
        self.psi_subsonic_from_log(r.ln())
    }

    fn psi_subsonic_from_log(&self, ln_r: f64) -> f64 {
        let a = (ln_r * 2.0 / self.gamma).exp();
        let b = a * (ln_r * (self.gamma - 1.0) / self.gamma).exp();
        (self.subsonic_factor * (a - b)).max(0.0).sqrt()
    }

    /// The dimensionless flow function Ψ(r), continuous over all three branches.
    pub fn psi(&self, r: f64) -> f64 {
        self.psi_from_log(r, r.ln())
    }

    /// Mass flow magnitude [kg/s] from the upstream pressure and density, the pressure ratio
    /// and the effective area Cd·A [m²].
    pub fn mass_flow_kgps(&self, cd_area_m2: f64, p_up_pa: f64, rho_up: f64, r: f64) -> f64 {
        cd_area_m2 * (p_up_pa * rho_up).sqrt() * self.psi(r)
    }

    /// Ψ(r) with ln r already known (saves a logarithm on the hot path of the implicit valve
    /// update).
    pub(crate) fn psi_from_log(&self, r: f64, ln_r: f64) -> f64 {
        match self.regime(r) {
            FlowRegime::Choked => self.psi_critical,
            FlowRegime::Subsonic => self.psi_subsonic_from_log(ln_r),
            FlowRegime::Laminar => {
                self.psi_laminar * (1.0 - r).max(0.0) / (1.0 - self.laminar_ratio)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_for_air_match_the_documented_values() {
        let nozzle = Nozzle::new(1.4, 0.999);
        assert!((nozzle.critical_ratio() - 0.52828).abs() < 1e-5);
        assert!((nozzle.psi_critical() - 0.68473).abs() < 1e-5);
        assert!((nozzle.psi(0.999) - 0.044697).abs() < 1e-6);
    }

    #[test]
    fn psi_is_continuous_at_both_branch_points() {
        let nozzle = Nozzle::new(1.4, 0.999);
        let eps = 1e-12;
        let r_cr = nozzle.critical_ratio();
        assert!((nozzle.psi(r_cr - eps) - nozzle.psi(r_cr + eps)).abs() < 1e-6);
        assert!((nozzle.psi(0.999 - eps) - nozzle.psi(0.999 + eps)).abs() < 1e-6);
        assert_eq!(nozzle.psi(1.0), 0.0);
    }

    #[test]
    fn subsonic_psi_peaks_at_the_critical_ratio() {
        // dΨ/dr = 0 at r_cr for the isentropic nozzle: the choked value is the maximum.
        let nozzle = Nozzle::new(1.4, 0.999);
        let r_cr = nozzle.critical_ratio();
        for r in [0.6, 0.7, 0.8, 0.9, 0.99] {
            assert!(nozzle.psi(r) < nozzle.psi_critical());
            assert!(nozzle.psi(r) > nozzle.psi(r + 0.005));
        }
        assert_eq!(nozzle.regime(r_cr * 0.99), FlowRegime::Choked);
        assert_eq!(nozzle.regime(0.9), FlowRegime::Subsonic);
        assert_eq!(nozzle.regime(0.9995), FlowRegime::Laminar);
    }
}
