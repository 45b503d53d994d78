//! `nn-backstepping-robust`: the neural-network adaptive backstepping depth controller of
//! Li, Lee & Jun (2004) made to survive a real vehicle (docs/robust-controller.md).
//!
//! The paper's form ([`crate::controllers::NnBackstepping`]) is untouched; this law reuses its
//! equation functions (α₁ eq. 11, the adaptation laws 17 and 30, τ_q eq. 28, δs eq. 42, the
//! basis Φ) and adds:
//! - command-filtered backstepping with compensated tracking errors v̄ᵢ = x̃ᵢ − ξᵢ (Farrell,
//!   Polycarpou, Sharma & Dong 2009): the fin limit (and optional rate limit), the pitch
//!   limit and the filter lag drive ξ, the adaptation sees only v̄, so it does not wind up;
//! - a smooth pitch limit θ_c = S(α₁⁰) ≤ θ_lim(u_r) ≤ θ_max, scheduled on the speed through
//!   water from the fin's authority (∝ u_r²), so a slow (or buoyancy-stalled) vehicle is not
//!   pitched further and any cruise speed gets its own limit, its derivative supplied by the
//!   θ filter;
//! - an adaptive trim moment b̂_τ (integral action on v̄₃, projected onto the fin's authority
//!   |M_uuδs|·u_r²·δ_max) that takes up constant pitch-moment errors (buoyancy, CG) without the
//!   σ-leak of the weights;
//! - projection of Ŵ onto ‖Ŵ‖ ≤ W_max and of each ĉ onto [0, c_max], beside σ-modification;
//! - a depth bounding function φ_Δz = |u₀θ − u sinθ| + |w_z − λ_h ŵ_z| + φ_z0 that covers the
//!   heave term of ż = −u sinθ + (v sinφ + w cosφ)cosθ, with the measured heave fed forward;
//! - a reference prefilter from the measured initial depth whose dive rate is what the
//!   vehicle can do at its speed and pitch limit, u_r·sin(κ_v·θ_lim(u_r)) (smooth start);
//! - non-finite input / dt ≤ 0 / own overflow: held command, frozen state, `Health` flag
//!   (`HeldBadInput`, `HeldBadDt`, `HeldBadOutput`).

mod controller;
mod diagnostics;
mod filters;
mod gains;
mod schedule;
mod stages;
mod state;

pub use controller::NnBacksteppingRobust;
pub use diagnostics::NnBacksteppingRobustDiagnostics;
pub use filters::{
    CommandFilter, Prefilter, PrefilterGains, pitch_limit, pitch_limit_fin, smooth_sat,
    smooth_sat_slope, smooth_sat_with_slope,
};
pub use gains::{
    NnBacksteppingRobustGains, NnBacksteppingRobustOptions, PitchLimitSchedule,
    RobustAdaptationGains, RobustCommandFilterGains, RobustDesignGains, RobustHeaveGains,
    RobustLimitGains, RobustPrefilterGains,
};
