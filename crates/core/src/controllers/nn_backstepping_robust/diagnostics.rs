//! Per-step telemetry of [`super::NnBacksteppingRobust`]. Estimates are the ones the command
//! used (before the step's update). No `health` column: the simulator records health.

use crate::controllers::Diagnostics;

macro_rules! diagnostics {
    ($(#[$doc:meta] $field:ident),* $(,)?) => {
        /// What one step computed.
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        pub struct NnBacksteppingRobustDiagnostics {
            $(#[$doc] pub $field: f64,)*
        }

        impl Diagnostics for NnBacksteppingRobustDiagnostics {
            const NAMES: &'static [&'static str] = &[$(stringify!($field)),*];
            fn write_values(&self, out: &mut [f64]) {
                let v = self.values();
                out[..v.len()].copy_from_slice(&v);
            }

            fn all_finite(&self) -> bool {
                crate::math::all_finite_values(&self.values())
            }
        }

        impl NnBacksteppingRobustDiagnostics {
            /// Number of columns.
            pub const LEN: usize = [$(stringify!($field)),*].len();

            /// The values in the order of [`Diagnostics::NAMES`].
            pub fn values(&self) -> [f64; Self::LEN] {
                [$(self.$field),*]
            }
        }
    };
}

diagnostics! {
    /// z − z_d, the true depth error \[m\].
    x1,
    /// z_r, the prefiltered reference \[m\].
    z_r,
    /// ż_r [m/s].
    z_r_dot,
    /// x̃₁ = z − z_r \[m\].
    x1_r,
    /// x̃₂ = θ − θ_c \[rad\].
    x2,
    /// x̃₃ = q − q_c [rad/s].
    x3,
    /// v̄₁ = x̃₁ − ξ₁, compensated depth error \[m\].
    v1,
    /// v̄₂ = x̃₂ − ξ₂ \[rad\].
    v2,
    /// v̄₃ = x̃₃ − ξ₃ [rad/s].
    v3,
    /// ξ₁ \[m\].
    xi1,
    /// ξ₂ \[rad\].
    xi2,
    /// ξ₃ [rad/s].
    xi3,
    /// α₁⁰, the raw virtual pitch (before the pitch limit and filter) \[rad\].
    alpha1_raw,
    /// θ_lim(u), the speed-aware pitch limit \[rad\].
    theta_lim,
    /// θ_c, the filtered, limited pitch command \[rad\].
    theta_c,
    /// θ̇_c [rad/s].
    theta_c_dot,
    /// α₂⁰, the raw virtual pitch rate [rad/s].
    alpha2_raw,
    /// q_c [rad/s].
    q_c,
    /// q̇_c (= b₃ in Φ) [rad/s²].
    q_c_dot,
    /// τ_q⁰, the designed pitch moment [N·m].
    tau_q_raw,
    /// τ_q, the moment of the limited fin command [N·m].
    tau_q,
    /// ŴᵀΦ [N·m].
    w_phi,
    /// ĉ_z.
    c_hat_z,
    /// ĉ_b.
    c_hat_b,
    /// ĉ_q.
    c_hat_q,
    /// ‖Ŵ‖₂.
    w_hat_norm,
    /// φ_Δz = |u₀θ − u sinθ| + |w_z − ŵ_z| + φ_z0 [m/s].
    phi_dz,
    /// λ_h·ŵ_z, the heave term fed forward [m/s].
    heave_ff,
    /// δs⁰ = τ_q⁰/(M_uuδs u²) before the limits \[rad\].
    delta_s_unsat,
    /// 1 when the fin amplitude or rate limit changed the command, else 0.
    saturated,
    /// 1 when a projection (‖Ŵ‖ ≤ W_max or a ĉ bound) acted this step, else 0.
    projected,
    /// b̂_τ/(|M_uuδs|·u_r²·δ_max), the trim moment as a fraction of the fin's authority: ±1 at its bound.
    trim_fraction,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_values() {
        let d = NnBacksteppingRobustDiagnostics {
            x1: 1.0,
            trim_fraction: 7.0,
            ..Default::default()
        };
        let mut out = [0.0; NnBacksteppingRobustDiagnostics::LEN];
        d.write_values(&mut out);
        assert_eq!(NnBacksteppingRobustDiagnostics::NAMES.len(), out.len());
        assert_eq!(out[0], 1.0);
        assert_eq!(*out.last().unwrap(), 7.0);
        assert!(!NnBacksteppingRobustDiagnostics::NAMES.contains(&"health"));
    }
}
