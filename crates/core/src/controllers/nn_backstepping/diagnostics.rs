//! Per-step telemetry of [`super::NnBackstepping`].

use crate::controllers::Diagnostics;

/// What one step computed. Estimates are the ones the command used (before the step's
/// Euler update).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NnBacksteppingDiagnostics {
    /// x₁ = z − z_d \[m\].
    pub x1: f64,
    /// x₂ = θ − α₁ \[rad\].
    pub x2: f64,
    /// x₃ = q − α₂ [rad/s].
    pub x3: f64,
    /// α₁, eq. (11) \[rad\].
    pub alpha1: f64,
    /// α₂, eq. (20) [rad/s].
    pub alpha2: f64,
    /// b₃, eq. (5) [rad/s²].
    pub b3: f64,
    /// τ_q, eq. (28) [N·m].
    pub tau_q: f64,
    /// ŴᵀΦ [N·m].
    pub w_phi: f64,
    /// ĉ_z.
    pub c_hat_z: f64,
    /// ĉ_z2.
    pub c_hat_z2: f64,
    /// ĉ_b.
    pub c_hat_b: f64,
    /// ĉ_q.
    pub c_hat_q: f64,
    /// ‖Ŵ‖₂.
    pub w_hat_norm: f64,
    /// 1 when the optional fin limit clipped δs, else 0.
    pub saturated: f64,
    /// The computable error part of V₃ (eq. 31): ½(x₁² + x₂² + x₃²). (V₃ itself weighs x₃²
    /// by the unknown b⁻¹ and adds the estimation errors of unknown constants.)
    pub v_err: f64,
    /// φ_Δz [m/s].
    pub phi_dz: f64,
    /// φ_q = (∂α₂/∂z)φ_Δz.
    pub phi_q: f64,
    /// δs before the optional fin limit, eq. (42) \[rad\].
    pub delta_s_unsat: f64,
}

impl Diagnostics for NnBacksteppingDiagnostics {
    const NAMES: &'static [&'static str] = &[
        "x1",
        "x2",
        "x3",
        "alpha1",
        "alpha2",
        "b3",
        "tau_q",
        "w_phi",
        "c_hat_z",
        "c_hat_z2",
        "c_hat_b",
        "c_hat_q",
        "w_hat_norm",
        "saturated",
        "v_err",
        "phi_dz",
        "phi_q",
        "delta_s_unsat",
    ];

    fn write_values(&self, out: &mut [f64]) {
        let v = self.values();
        out[..v.len()].copy_from_slice(&v);
    }

    fn all_finite(&self) -> bool {
        self.values().iter().all(|v| v.is_finite())
    }
}

impl NnBacksteppingDiagnostics {
    /// The values in the order of [`Diagnostics::NAMES`].
    pub fn values(&self) -> [f64; 18] {
        [
            self.x1,
            self.x2,
            self.x3,
            self.alpha1,
            self.alpha2,
            self.b3,
            self.tau_q,
            self.w_phi,
            self.c_hat_z,
            self.c_hat_z2,
            self.c_hat_b,
            self.c_hat_q,
            self.w_hat_norm,
            self.saturated,
            self.v_err,
            self.phi_dz,
            self.phi_q,
            self.delta_s_unsat,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_values() {
        let d = NnBacksteppingDiagnostics {
            x3: 3.0,
            delta_s_unsat: 18.0,
            ..Default::default()
        };
        let mut out = [0.0; 18];
        d.write_values(&mut out);
        assert_eq!(NnBacksteppingDiagnostics::NAMES.len(), out.len());
        assert_eq!(out[2], 3.0);
        assert_eq!(out[17], 18.0);
    }
}
