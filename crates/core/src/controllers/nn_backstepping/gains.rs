//! Design parameters (eq. 43), plant constants the law needs (u₀, M_uuδs), and the options
//! that choose between the paper's printed law and its completed form.

use super::basis::Basis;
use crate::vehicles::ParamError;

/// Which terms of the stabilizing-function derivatives α̇₁, α̇₂ the law uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum DerivativeMode {
    /// Exactly the printed terms: α̇₁ ≈ (∂α₁/∂z_d)ż_d − (∂α₁/∂z)u₀θ in α₂ (eq. 20) and
    /// b₃ = (∂α₂/∂z_d)ż_d − (∂α₂/∂z)u₀θ + (∂α₂/∂θ)q (eq. 5).
    #[default]
    Paper,
    /// Every known term the paper drops: the reference derivatives z̈_d (and z⃛_d in b₃), the
    /// estimate rates ∂α/∂ĉ·ĉ̇, and ∂α₁/∂θ·q through φ_Δz, with the matching terms in b₃.
    Complete,
}

impl DerivativeMode {
    /// Both modes.
    pub const ALL: [Self; 2] = [Self::Paper, Self::Complete];

    /// `paper` or `complete`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Complete => "complete",
        }
    }
}

/// The form of the bounding functions φ_Δz and φ_q (φ_b is the constant
/// [`NnBacksteppingGains::phi_b`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Bounding {
    /// The paper's choices (sec. 4.2): φ_Δz = u₀θ − u·sinθ, φ_q = (∂α₂/∂z)φ_Δz (signed).
    #[default]
    Paper,
    /// The same with absolute values, |u₀θ − u·sinθ| and |(∂α₂/∂z)φ_Δz|, which honours
    /// Assumption 2 (φ ≥ 0). Every term is even in φ, so the law is identical.
    Abs,
}

/// Numbers of the law. `Default` is eq. (43) with the REMUS 100 fin coefficient and the
/// paper's u₀; every departure from eq. (43) is a field documented as not in the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct NnBacksteppingGains {
    /// k₁ > 0, eq. (11) [1/s]. Eq. (43): 0.3.
    pub k1: f64,
    /// k₂ > 0, eq. (20) [1/s]. Eq. (43): 0.5.
    pub k2: f64,
    /// k₃ > 0, eq. (28) [N·m·s/rad]. Eq. (43): 0.5.
    pub k3: f64,
    /// γ_z > 0, eq. (17). Eq. (43): 1.
    pub gamma_z: f64,
    /// γ_z2 > 0, eq. (25). Eq. (43): 1.
    pub gamma_z2: f64,
    /// γ_b > 0, eq. (30). Eq. (43): 1.
    pub gamma_b: f64,
    /// γ_q > 0, eq. (30). Eq. (43): 1.
    pub gamma_q: f64,
    /// Γ = γ_W·I > 0, eq. (30). Eq. (43): 20.
    pub gamma_w: f64,
    /// a_z ≥ 0 (σ-modification), eq. (17). Eq. (43): 0.3.
    pub a_z: f64,
    /// a_z2 ≥ 0, eq. (25). Eq. (43): 0.3.
    pub a_z2: f64,
    /// a_b ≥ 0, eq. (30). Eq. (43): 0.3.
    pub a_b: f64,
    /// a_q ≥ 0, eq. (30). Eq. (43): 0.3.
    pub a_q: f64,
    /// a_W ≥ 0, eq. (30). Eq. (43): 0.005.
    pub a_w: f64,
    /// σ_z > 0, eq. (11) [m²/s]. Eq. (43): 5.
    pub sigma_z: f64,
    /// σ_z2 > 0, eq. (20). Eq. (43): 5.
    pub sigma_z2: f64,
    /// σ_b > 0, eq. (28). Eq. (43): 5.
    pub sigma_b: f64,
    /// σ_q > 0, eq. (28). Eq. (43): 5.
    pub sigma_q: f64,
    /// c_z0 ≥ 0, prior of c_z (and of ĉ_z2), eqs. (17, 25); also ĉ_z(0) = ĉ_z2(0). Not in the
    /// paper: 0 (our default).
    pub c_z0: f64,
    /// c_b0 ≥ 0, prior and initial value of ĉ_b. Not in the paper: 0.
    pub c_b0: f64,
    /// c_q0 ≥ 0, prior and initial value of ĉ_q. Not in the paper: 0.
    pub c_q0: f64,
    /// φ_b > 0, the bounding function of d(b⁻¹)/dt (Assumption 1), a constant. Sec. 4.2: 1.
    pub phi_b: f64,
    /// u₀ > 0, the constant forward speed of the design model (eq. 2) [m/s]. Sec. 4.2: 1.5.
    pub u0: f64,
    /// Floor on the measured u in δs = τ_q/(M_uuδs·u²) (eq. 42) [m/s]: the inversion blows up
    /// as the vehicle slows. Not in the paper: 0.5.
    pub u_floor: f64,
    /// M_uuδs ≠ 0, the stern-plane moment coefficient [kg/rad] (eq. 40/42). REMUS 100
    /// (Prestero): −6.15.
    pub m_uu_delta_s: f64,
    /// Optional stern-plane limit \[rad\] that saturates δs and sets the `saturated` flag.
    /// The paper states none: `None`.
    pub fin_limit: Option<f64>,
    /// Time constant of the first-order low-pass on the v̇ estimate \[s\]; 0 = the raw
    /// one-step-old difference quotient. Not in the paper: 0.
    pub nu_dot_filter_tc: f64,
}

impl Default for NnBacksteppingGains {
    fn default() -> Self {
        Self {
            k1: 0.3,
            k2: 0.5,
            k3: 0.5,
            gamma_z: 1.0,
            gamma_z2: 1.0,
            gamma_b: 1.0,
            gamma_q: 1.0,
            gamma_w: 20.0,
            a_z: 0.3,
            a_z2: 0.3,
            a_b: 0.3,
            a_q: 0.3,
            a_w: 0.005,
            sigma_z: 5.0,
            sigma_z2: 5.0,
            sigma_b: 5.0,
            sigma_q: 5.0,
            c_z0: 0.0,
            c_b0: 0.0,
            c_q0: 0.0,
            phi_b: 1.0,
            u0: 1.5,
            u_floor: 0.5,
            m_uu_delta_s: -6.15,
            fin_limit: None,
            nu_dot_filter_tc: 0.0,
        }
    }
}

impl NnBacksteppingGains {
    /// Check every value finite and in range; the error names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("gamma_z", self.gamma_z),
            ("gamma_z2", self.gamma_z2),
            ("gamma_b", self.gamma_b),
            ("gamma_q", self.gamma_q),
            ("gamma_w", self.gamma_w),
            ("sigma_z", self.sigma_z),
            ("sigma_z2", self.sigma_z2),
            ("sigma_b", self.sigma_b),
            ("sigma_q", self.sigma_q),
            ("phi_b", self.phi_b),
            ("u0", self.u0),
            ("u_floor", self.u_floor),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("a_z", self.a_z),
            ("a_z2", self.a_z2),
            ("a_b", self.a_b),
            ("a_q", self.a_q),
            ("a_w", self.a_w),
            ("c_z0", self.c_z0),
            ("c_b0", self.c_b0),
            ("c_q0", self.c_q0),
            ("nu_dot_filter_tc", self.nu_dot_filter_tc),
        ] {
            ParamError::non_negative(name, v)?;
        }
        ParamError::finite("m_uu_delta_s", self.m_uu_delta_s)?;
        if self.m_uu_delta_s == 0.0 {
            return Err(ParamError {
                name: "m_uu_delta_s",
                value: self.m_uu_delta_s,
                requirement: "finite and != 0",
            });
        }
        if let Some(limit) = self.fin_limit {
            ParamError::positive("fin_limit", limit)?;
        }
        Ok(())
    }
}

/// Structural choices of the law.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NnBacksteppingOptions {
    /// Which derivative terms (default: the paper's).
    pub mode: DerivativeMode,
    /// Signed or absolute bounding functions (default: the paper's, signed).
    pub bounding: Bounding,
    /// The basis Φ (default: `paper-69`, eq. 41 literally).
    pub basis: Basis,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_each_bad_field_is_named() {
        NnBacksteppingGains::default().validate().unwrap();
        type Case = (&'static str, fn(&mut NnBacksteppingGains));
        let cases: [Case; 9] = [
            ("k1", |g| g.k1 = 0.0),
            ("gamma_w", |g| g.gamma_w = -1.0),
            ("sigma_q", |g| g.sigma_q = f64::NAN),
            ("a_w", |g| g.a_w = -1e-3),
            ("u0", |g| g.u0 = f64::INFINITY),
            ("u_floor", |g| g.u_floor = 0.0),
            ("m_uu_delta_s", |g| g.m_uu_delta_s = 0.0),
            ("fin_limit", |g| g.fin_limit = Some(0.0)),
            ("nu_dot_filter_tc", |g| g.nu_dot_filter_tc = f64::NAN),
        ];
        for (name, set) in cases {
            let mut g = NnBacksteppingGains::default();
            set(&mut g);
            assert_eq!(g.validate().unwrap_err().name, name);
        }
    }
}
