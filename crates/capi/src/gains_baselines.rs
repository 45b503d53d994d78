//! The `#[repr(C)]` gains of the `sliding-mode` and `backstepping` baselines, mirrored field by
//! field from the core's (see `mirror`).

use crate::mirror::mirror;
use auvdive_core::controllers::{BacksteppingGains, NominalPitchModel, SlidingModeGains};

/// The nominal pitch model of the `sliding-mode` and `backstepping` baselines. Defaults: REMUS 100
/// (Prestero 2001).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveNominalPitchModel {
    /// J = I_yy − M_q̇ > 0 [kg·m²]. REMUS: 3.45 + 4.88 = 8.33.
    pub inertia: f64,
    /// M_uw (combined, with the Munk moment) [kg]. REMUS: 24.0.
    pub m_uw: f64,
    /// M_uq − m x_g [kg·m/rad]. REMUS: −2.0.
    pub m_uq: f64,
    /// M_q|q| [kg·m²/rad²]. REMUS: −188.
    pub m_qq: f64,
    /// M_w|w| [kg]. REMUS: 3.18.
    pub m_ww: f64,
    /// m·z_g [kg·m]. REMUS: 30.48 × 0.0196 = 0.597.
    pub m_zg: f64,
    /// z_g W − z_b B [N·m]. REMUS: 0.0196 × 299 = 5.86.
    pub bg_moment: f64,
    /// M_uuδs ≠ 0 [kg/rad]. REMUS: −6.15.
    pub m_uu_delta_s: f64,
}

mirror!(AuvdiveNominalPitchModel => NominalPitchModel {
    inertia, m_uw, m_uq, m_qq, m_ww, m_zg, bg_moment, m_uu_delta_s
});

/// Gains of the sliding-mode depth baseline (`sliding-mode`). Fill with
/// `auvdive_sliding_mode_gains_default` (REMUS 100 at 1.5 m/s). Every field is validated at create.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveSlidingModeGains {
    /// Depth error → pitch gain k_z > 0 [1/s]. Default 0.6.
    pub k_z: f64,
    /// Surface slope λ > 0 [1/s]. Default 2.
    pub lambda: f64,
    /// Linear reaching gain k_s ≥ 0 [1/s]. Default 1.
    pub k_s: f64,
    /// Switching gain η ≥ 0 [rad/s²]. Default 0.3.
    pub eta: f64,
    /// Boundary-layer width Φ > 0 [rad/s]. Default 0.1.
    pub boundary_layer: f64,
    /// Pitch-command limit [rad] (smooth). Default 0.5.
    pub theta_max: f64,
    /// Stern-plane limit [rad]. Default 20°.
    pub fin_limit: f64,
    /// Floor on u [m/s]. Default 0.5.
    pub u_floor: f64,
    /// The nominal model.
    pub model: AuvdiveNominalPitchModel,
}

mirror!(AuvdiveSlidingModeGains => SlidingModeGains {
    k_z, lambda, k_s, eta, boundary_layer, theta_max, fin_limit, u_floor, model
});

/// Gains of the plain backstepping baseline (`backstepping`). Fill with
/// `auvdive_backstepping_gains_default` (REMUS 100 at 1.5 m/s). Every field is validated at create.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuvdiveBacksteppingGains {
    /// k₁ > 0 [1/s]. Default 0.6.
    pub k1: f64,
    /// k₂ > 0 [1/s]. Default 2.
    pub k2: f64,
    /// k₃ > 0 [1/s]. Default 3.
    pub k3: f64,
    /// Pitch-command limit [rad] (smooth). Default 0.5.
    pub theta_max: f64,
    /// Stern-plane limit [rad]. Default 20°.
    pub fin_limit: f64,
    /// Floor on u [m/s]. Default 0.5.
    pub u_floor: f64,
    /// The nominal model.
    pub model: AuvdiveNominalPitchModel,
}

mirror!(AuvdiveBacksteppingGains => BacksteppingGains {
    k1, k2, k3, theta_max, fin_limit, u_floor, model
});
