//! What a Prestero-form vehicle is: its coefficients as the thesis tabulates them, and
//! their checks.

use super::super::ParamError;

/// How the propeller makes thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum Propulsion {
    /// Prestero's constant propeller force and torque, independent of the rpm command.
    Constant {
        /// X_prop \[N\].
        x_prop: f64,
        /// K_prop [N·m].
        k_prop: f64,
    },
    /// Thrust and torque quadratic in propeller speed: X = c_t·n|n|, K = c_q·n|n|.
    Rpm {
        /// Thrust coefficient c_t [N/rpm²].
        c_t: f64,
        /// Torque coefficient c_q [N·m/rpm²].
        c_q: f64,
    },
}

/// What a Prestero-form vehicle is. Names follow SNAME: `m_uw` is M_uw, `x_uu` is X_u|u|,
/// `z_uu_ds` is Z_uuδs. Body axes, origin at the centre of buoyancy.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct PresteroParams {
    /// Weight W \[N\].
    pub weight: f64,
    /// Buoyancy B \[N\].
    pub buoyancy: f64,
    /// Gravity g [m/s²]; mass m = W/g.
    pub gravity: f64,
    /// Centre of gravity r_g = [x_g, y_g, z_g] \[m\].
    pub r_g: [f64; 3],
    /// Centre of buoyancy r_b \[m\].
    pub r_b: [f64; 3],
    /// Moments of inertia about the origin [I_xx, I_yy, I_zz] [kg·m²].
    pub inertia: [f64; 3],
    /// X_u̇ \[kg\].
    pub x_udot: f64,
    /// Y_v̇ \[kg\].
    pub y_vdot: f64,
    /// Y_ṙ [kg·m/rad].
    pub y_rdot: f64,
    /// Z_ẇ \[kg\].
    pub z_wdot: f64,
    /// Z_q̇ [kg·m/rad].
    pub z_qdot: f64,
    /// K_ṗ [kg·m²/rad].
    pub k_pdot: f64,
    /// M_ẇ [kg·m].
    pub m_wdot: f64,
    /// M_q̇ [kg·m²/rad].
    pub m_qdot: f64,
    /// N_v̇ [kg·m].
    pub n_vdot: f64,
    /// N_ṙ [kg·m²/rad].
    pub n_rdot: f64,
    /// X_u|u| [kg/m].
    pub x_uu: f64,
    /// Y_v|v| [kg/m].
    pub y_vv: f64,
    /// Y_r|r| [kg·m/rad²].
    pub y_rr: f64,
    /// Z_w|w| [kg/m].
    pub z_ww: f64,
    /// Z_q|q| [kg·m/rad²].
    pub z_qq: f64,
    /// K_p|p| [kg·m²/rad²].
    pub k_pp: f64,
    /// M_w|w| \[kg\].
    pub m_ww: f64,
    /// M_q|q| [kg·m²/rad²].
    pub m_qq: f64,
    /// N_v|v| \[kg\].
    pub n_vv: f64,
    /// N_r|r| [kg·m²/rad²].
    pub n_rr: f64,
    /// Combined Y_uv (added mass + body lift + fin lift) [kg/m].
    pub y_uv: f64,
    /// Combined Y_ur [kg/rad].
    pub y_ur: f64,
    /// Combined Z_uw [kg/m].
    pub z_uw: f64,
    /// Combined Z_uq [kg/rad].
    pub z_uq: f64,
    /// Combined M_uw \[kg\].
    pub m_uw: f64,
    /// Combined M_uq [kg·m/rad].
    pub m_uq: f64,
    /// Combined N_uv \[kg\].
    pub n_uv: f64,
    /// Combined N_ur [kg·m/rad].
    pub n_ur: f64,
    /// Z_uuδs [kg/(m·rad)].
    pub z_uu_ds: f64,
    /// M_uuδs [kg/rad]; negative on REMUS (δs > 0 pitches nose down).
    pub m_uu_ds: f64,
    /// Y_uuδr [kg/(m·rad)].
    pub y_uu_dr: f64,
    /// N_uuδr [kg/rad].
    pub n_uu_dr: f64,
    /// Propulsion model.
    pub propulsion: Propulsion,
}

impl PresteroParams {
    /// Every coefficient finite, and the masses and inertias positive; the error names the key.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        ParamError::positive("weight", p.weight)?;
        ParamError::positive("buoyancy", p.buoyancy)?;
        ParamError::positive("gravity", p.gravity)?;
        for (name, v) in [
            ("inertia[0]", p.inertia[0]),
            ("inertia[1]", p.inertia[1]),
            ("inertia[2]", p.inertia[2]),
        ] {
            ParamError::positive(name, v)?;
        }
        for (name, v) in [
            ("r_g[0]", p.r_g[0]),
            ("r_g[1]", p.r_g[1]),
            ("r_g[2]", p.r_g[2]),
            ("r_b[0]", p.r_b[0]),
            ("r_b[1]", p.r_b[1]),
            ("r_b[2]", p.r_b[2]),
            ("x_udot", p.x_udot),
            ("y_vdot", p.y_vdot),
            ("y_rdot", p.y_rdot),
            ("z_wdot", p.z_wdot),
            ("z_qdot", p.z_qdot),
            ("k_pdot", p.k_pdot),
            ("m_wdot", p.m_wdot),
            ("m_qdot", p.m_qdot),
            ("n_vdot", p.n_vdot),
            ("n_rdot", p.n_rdot),
            ("x_uu", p.x_uu),
            ("y_vv", p.y_vv),
            ("y_rr", p.y_rr),
            ("z_ww", p.z_ww),
            ("z_qq", p.z_qq),
            ("k_pp", p.k_pp),
            ("m_ww", p.m_ww),
            ("m_qq", p.m_qq),
            ("n_vv", p.n_vv),
            ("n_rr", p.n_rr),
            ("y_uv", p.y_uv),
            ("y_ur", p.y_ur),
            ("z_uw", p.z_uw),
            ("z_uq", p.z_uq),
            ("m_uw", p.m_uw),
            ("m_uq", p.m_uq),
            ("n_uv", p.n_uv),
            ("n_ur", p.n_ur),
            ("z_uu_ds", p.z_uu_ds),
            ("m_uu_ds", p.m_uu_ds),
            ("y_uu_dr", p.y_uu_dr),
            ("n_uu_dr", p.n_uu_dr),
        ] {
            ParamError::finite(name, v)?;
        }
        match p.propulsion {
            Propulsion::Constant { x_prop, k_prop } => {
                ParamError::finite("x_prop", x_prop)?;
                ParamError::finite("k_prop", k_prop)?;
            }
            Propulsion::Rpm { c_t, c_q } => {
                ParamError::finite("c_t", c_t)?;
                ParamError::finite("c_q", c_q)?;
            }
        }
        Ok(())
    }
}
