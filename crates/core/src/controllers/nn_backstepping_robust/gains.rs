//! Gains and options of [`super::NnBacksteppingRobust`].
//!
//! The numbers come in six tables, each with its own defaults and checks ([`groups`]); in a
//! scenario file they are `[controller.gains.design]`, `[controller.gains.limits]`, ... The
//! flat form of earlier releases (every field directly under `[controller.gains]`) is still
//! read (`file_form`), and deprecated.

mod groups;

#[cfg(feature = "serde")]
mod file_form;

pub use groups::{
    RobustAdaptationGains, RobustCommandFilterGains, RobustDesignGains, RobustHeaveGains,
    RobustLimitGains, RobustPrefilterGains,
};

use crate::controllers::nn_backstepping::{Basis, BasisBlock, NnBacksteppingGains};
use crate::vehicles::ParamError;

/// Numbers of the saturation-aware law. Defaults hold REMUS 100 (Prestero) at 1.5 m/s with a
/// 20° stern plane; every field of every table says what it is for and its unit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct NnBacksteppingRobustGains {
    /// Feedback gains, the design model and the fin the design knows.
    pub design: RobustDesignGains,
    /// The speed schedule of the pitch and pitch-rate limits.
    pub limits: RobustLimitGains,
    /// The command filters of θ_c and q_c and their compensation ξ.
    pub command_filter: RobustCommandFilterGains,
    /// The reference prefilter.
    pub prefilter: RobustPrefilterGains,
    /// The measured heave fed forward.
    pub heave: RobustHeaveGains,
    /// The adaptive laws.
    pub adaptation: RobustAdaptationGains,
}

/// Declares, once, which table each field is in: [`NnBacksteppingRobustGains::TABLES`] (what
/// the file form reads, flat or nested) and the setter the file form uses.
macro_rules! tables {
    ($($table:ident { $($field:ident),* $(,)? })*) => {
        impl NnBacksteppingRobustGains {
            /// Each table's name and its fields' names, in declaration order.
            pub const TABLES: &'static [(&'static str, &'static [&'static str])] =
                &[$((stringify!($table), &[$(stringify!($field)),*])),*];

            /// The tables' names, in declaration order.
            pub const TABLE_NAMES: &'static [&'static str] = &[$(stringify!($table)),*];

            /// Set field `field` of table `table` (indices into [`Self::TABLES`]) from `d`.
            #[cfg(feature = "serde")]
            fn set_field<'de, D: serde::Deserializer<'de>>(
                &mut self,
                table: usize,
                field: usize,
                d: D,
            ) -> Result<(), D::Error> {
                let mut t = 0;
                $(
                    if t == table {
                        let mut f = 0;
                        $(
                            if f == field {
                                self.$table.$field = serde::Deserialize::deserialize(d)?;
                                return Ok(());
                            }
                            f += 1;
                        )*
                        let _ = f;
                    }
                    t += 1;
                )*
                let _ = t;
                Err(serde::de::Error::custom("no such gains field (a bug)"))
            }
        }
    };
}

tables! {
    design {
        k1, k2, k3, u0, schedule_speed, u_floor, schedule_on_ground_speed, m_uu_delta_s,
        inertia_nominal, fin_limit, fin_rate_limit, sat_order,
    }
    limits {
        theta_max, theta_min, pitch_limit_schedule, fin_per_sin_pitch, pitch_limit_fin_fraction,
        pitch_limit_u_low, pitch_limit_u_high, pitch_limit_lookahead, speed_filter_tc,
        speed_keeping_gain, cruise_speed_tc_up, cruise_speed_tc_down, q_max, q_min,
        q_limit_fin_fraction,
    }
    command_filter { filter_omega_theta, filter_omega_q, filter_zeta, saturation_compensation }
    prefilter {
        reference_prefilter, prefilter_omega, prefilter_accel, prefilter_jerk, prefilter_max_rate,
        prefilter_pitch_fraction, prefilter_max_accel, prefilter_max_correction,
    }
    heave { heave_feedforward, heave_filter_tc }
    adaptation {
        phi_z0, trim_bias, gamma_trim, gamma_z, a_z, sigma_z, c_z0, c_z_max, gamma_b, a_b,
        sigma_b, phi_b, c_b0, c_b_max, gamma_q, a_q, sigma_q, phi_q0, c_q0, c_q_max, gamma_w,
        a_w, w_max,
    }
}

impl NnBacksteppingRobustGains {
    /// Check every value finite and in range, table by table, then across tables; the error
    /// names the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.design.validate()?;
        self.limits.validate()?;
        self.command_filter.validate()?;
        self.prefilter.validate()?;
        self.heave.validate()?;
        self.adaptation.validate()?;
        ParamError::require(
            self.adaptation.w_max > self.design.inertia_nominal,
            "w_max",
            self.adaptation.w_max,
            "> inertia_nominal (the norm of the b3 prior)",
        )
    }

    /// The table a field is in, by the field's name (`"q_min"` → `Some("limits")`).
    pub fn table_of(field: &str) -> Option<&'static str> {
        Self::TABLES
            .iter()
            .find(|(_, fields)| fields.contains(&field))
            .map(|(table, _)| *table)
    }

    /// The paper's gains struct carrying the values the reused final-step functions
    /// (`tau_q`, `c_hat_b_dot`, `c_hat_q_dot`, `w_hat_dot`) read. k₃ is 0 there: the robust law
    /// adds −k₃x̃₃ on the raw error itself (see the module doc).
    pub(super) fn paper_view(&self) -> NnBacksteppingGains {
        NnBacksteppingGains {
            k1: self.design.k1,
            k2: self.design.k2,
            k3: 0.0,
            gamma_z: self.adaptation.gamma_z,
            gamma_b: self.adaptation.gamma_b,
            gamma_q: self.adaptation.gamma_q,
            gamma_w: self.adaptation.gamma_w,
            a_z: self.adaptation.a_z,
            a_b: self.adaptation.a_b,
            a_q: self.adaptation.a_q,
            a_w: self.adaptation.a_w,
            sigma_z: self.adaptation.sigma_z,
            sigma_b: self.adaptation.sigma_b,
            sigma_q: self.adaptation.sigma_q,
            c_z0: self.adaptation.c_z0,
            c_b0: self.adaptation.c_b0,
            c_q0: self.adaptation.c_q0,
            phi_b: self.adaptation.phi_b,
            u0: self.design.u0,
            u_floor: self.design.u_floor,
            m_uu_delta_s: self.design.m_uu_delta_s,
            fin_limit: Some(self.design.fin_limit),
            ..NnBacksteppingGains::default()
        }
    }
}

/// How the pitch limit follows the speed through water.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum PitchLimitSchedule {
    /// From the fin's authority ∝ u_r² ([`super::pitch_limit_fin`]).
    #[default]
    FinAuthority,
    /// The smoothstep between two speeds ([`super::pitch_limit`]), tuned at 1.5 m/s.
    SpeedBand,
}

/// Structural choices: the basis Φ of the network.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NnBacksteppingRobustOptions {
    /// The basis. Default [`Self::default_basis`].
    pub basis: Basis,
}

impl NnBacksteppingRobustOptions {
    /// The longitudinal basis without v̇ (no algebraic loop, docs/nn-backstepping.md, item 8) and with the
    /// quadratic drag terms: [(u, w, q), (u, w, q)⊗(u, w, q), (sinθ, cosφ, cosθ), w|w|, q|q|,
    /// b₃] — 18 entries that span Prestero's pitch equation in pure diving except the
    /// δs-coupled heave force.
    pub fn default_basis() -> Basis {
        use BasisBlock::*;
        Basis::from_blocks(&[VLon, VLonKronVLon, GLon, WAbsW, QAbsQ, B3]).unwrap_or_default()
    }
}

impl Default for NnBacksteppingRobustOptions {
    fn default() -> Self {
        Self {
            basis: Self::default_basis(),
        }
    }
}

#[cfg(test)]
mod tests;
