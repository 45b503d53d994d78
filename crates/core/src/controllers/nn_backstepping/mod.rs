//! Neural-network adaptive backstepping depth control, after J.-H. Li, P.-M. Lee and
//! B.-H. Jun, "A Neural Network Adaptive Controller for Autonomous Diving Control of an
//! Autonomous Underwater Vehicle", IJCAS 2(3), 2004 (equation numbers are the paper's;
//! typos and choices are in `docs/nn-backstepping.md`).
//!
//! The design model (eq. 2): ż = −u₀θ + Δz, θ̇ = q, q̇ = f_q + b·τ_q + Δq. Three
//! backstepping steps give α₁ (11), α₂ (20) and τ_q (28); the smooth unknown
//! F = b⁻¹(f_q − b₃) is a linearly parameterized network ŴᵀΦ (6, 41); the unknown bounds
//! c_z, c_b, c_q are adapted (17, 25, 30); the fin angle is δs = τ_q/(M_uuδs·u²) (42).
//!
//! | paper | Rust | unit |
//! |---|---|---|
//! | z, θ, q, u | `z`, `theta`, `q`, `u` (`eta[2]`, `eta[4]`, `nu[4]`, `nu[0]`) | m, rad, rad/s, m/s |
//! | z_d, ż_d, z̈_d, z⃛_d | `Reference::z_d[0..4]`, `z_d`, `z_d1`, `z_d2`, `z_d3` | m, m/s, m/s², m/s³ |
//! | u₀ | `NnBacksteppingGains::u0` | m/s |
//! | x₁ = z − z_d | [`x1`], diag `x1` | m |
//! | x₂ = θ − α₁ | [`x2`], diag `x2` | rad |
//! | x₃ = q − α₂ | [`x3`], diag `x3` | rad/s |
//! | φ_Δz | [`phi_dz`], diag `phi_dz` | m/s |
//! | α₁ (11) | [`alpha1`], diag `alpha1` | rad |
//! | ∂α₁/∂z (= −∂α₁/∂z_d) | [`dalpha1_dz`] | rad/m |
//! | ∂α₁/∂θ, ∂α₁/∂ĉ_z | [`dalpha1_dtheta`], [`dalpha1_dc_hat_z`] | –, rad |
//! | ψ = (∂α₁/∂z)φ_Δz | `Stabilizers::psi` | rad/s |
//! | α₂ (20) | [`alpha2`], diag `alpha2` | rad/s |
//! | ∂α₂/∂(·) | [`stabilizer_partials`] (`StabilizerPartials::alpha2[Var::…]`) | per variable |
//! | b₃ (5) | [`b3`], diag `b3` | rad/s² |
//! | φ_b, φ_q (= φ_Δq) | `NnBacksteppingGains::phi_b`, [`phi_q`], diag `phi_q` | –, m/s² |
//! | ĉ_z, ĉ_z2, ĉ_b, ĉ_q | `c_hat_z()`, `c_hat_z2()`, `c_hat_b()`, `c_hat_q()`, diag `c_hat_*` | – |
//! | ĉ̇_z (17), ĉ̇_z2 (25) | [`c_hat_z_dot`], [`c_hat_z2_dot`] | 1/s |
//! | ĉ̇_b, ĉ̇_q (30) | [`c_hat_b_dot`], [`c_hat_q_dot`] | 1/s |
//! | Φ (41), N | `phi()`, [`Basis`], `basis_size()` | mixed |
//! | Ŵ, W₀, Ŵ̇ (30) | `w_hat()`, `w0()`, [`w_hat_dot`] | N·m per Φ unit |
//! | ŴᵀΦ | diag `w_phi` | N·m |
//! | Γ = γ_W·I | `gamma_w` | – |
//! | k₁, k₂, k₃ | `k1`, `k2`, `k3` | 1/s, 1/s, N·m·s/rad |
//! | γ_z, γ_z2, γ_b, γ_q | `gamma_z`, `gamma_z2`, `gamma_b`, `gamma_q` | – |
//! | a_z, a_z2, a_b, a_q, a_W | `a_z`, `a_z2`, `a_b`, `a_q`, `a_w` | – |
//! | σ_z, σ_z2, σ_b, σ_q | `sigma_z`, `sigma_z2`, `sigma_b`, `sigma_q` | – |
//! | c_z0, c_b0, c_q0 | `c_z0`, `c_b0`, `c_q0` | – |
//! | τ_q (28) | [`tau_q`], diag `tau_q` | N·m |
//! | M_uuδs | `m_uu_delta_s` | kg/rad |
//! | δs (42) | [`delta_s`], `Actuators::delta_s`, diag `delta_s_unsat` | rad |
//! | V₃ (31), error part | diag `v_err` = ½(x₁² + x₂² + x₃²) | – |
//! | κ, λ, ρ, μ, ζ (15, 34–39) | [`lyapunov`] | –, 1/s, 1/s, –, 1/s |
//!
//! Time discretization: the command uses the estimates at the start of the control period;
//! then every adaptive state takes one explicit (forward Euler) step of length dt with the
//! rates of eqs. (17), (25), (30) evaluated on the same inputs. v̇ in Φ is the one-step-old
//! difference quotient of the measured ν (see [`Basis`]).
//!
//! Safety: a non-finite measurement or reference, or dt ≤ 0, holds the last command, leaves
//! every state untouched and sets [`crate::controllers::Health`]; a non-finite result of the
//! law itself does the same (diag `health` = 3).

mod basis;
mod controller;
mod diagnostics;
mod equations;
mod gains;
pub mod lyapunov;
mod partials;
mod plane;
mod weights;

pub use crate::scalar::Scalar;
pub use basis::{Basis, BasisBlock, BasisInputs, BasisPreset, MAX_BLOCKS, N_MAX};
pub use controller::NnBackstepping;
pub use diagnostics::NnBacksteppingDiagnostics;
pub use equations::{
    StabilizerInputs, StabilizerParams, Stabilizers, Step3Switching, alpha1, alpha1_dot_known,
    alpha2, c_hat_b_dot, c_hat_q_dot, c_hat_z_dot, c_hat_z2_dot, dalpha1_dc_hat_z, dalpha1_dtheta,
    dalpha1_dz, delta_s, dphi_dz_dtheta, euler, fin_limited, nu_dot_blend, nu_dot_entry, phi_dz,
    phi_q, stabilizers, switching, tau_q, w_hat_dot, x1, x2, x3,
};
pub use gains::{Bounding, DerivativeMode, NnBacksteppingGains, NnBacksteppingOptions};
pub use partials::{B3Rates, Grad, NV, StabilizerPartials, Var, b3, stabilizer_partials};
pub use plane::{PlaneEntries, motion_in_plane};
