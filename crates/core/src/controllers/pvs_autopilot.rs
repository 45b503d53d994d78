//! The depth and heading autopilot of Fossen's PythonVehicleSimulator (PVS, commit c717e07,
//! `remus100.depthHeadingAutopilot` and `lib/control.integralSMC`, `lib/guidance.refModel3`;
//! Fossen 2021, ch. 16).
//!
//! **Depth**, successive loop closure:
//! 1. low-pass reference with exact discretization: z_d ← e^{−h·ω_z}·z_d + (1 − e^{−h·ω_z})·z_ref;
//! 2. outer PI loop: θ_d = K_pz·((z − z_d) + z_int/T_z);
//! 3. inner PID on pitch plus heave feedback: δs = −K_pθ·ssa(θ − θ_d) − K_dθ·q − K_iθ·θ_int − K_w·w;
//! 4. forward-Euler integrals z_int += h·(z − z_d), θ_int += h·ssa(θ − θ_d);
//! 5. the stern-plane command sent to the vehicle is **−δs** (PVS returns `-delta_s`).
//!
//! **Heading**, integral sliding mode on a first-order Nomoto model (T, K) with a third-order
//! reference model (Fossen 2021, eq. 16.479):
//! σ = e_r + 2λ·ssa(e_ψ) + λ²·e_int, with e_ψ = ψ − ψ_d (not wrapped) and e_r = r − r_d;
//! δr = (T·v̇_r + v_r − K_d·σ − K_σ·sat(σ/φ_b))/K with v_r = r_d − 2λ·ssa(e_ψ) − λ²·e_int and
//! v̇_r = a_d − 2λ·e_r − λ²·ssa(e_ψ); then e_int += h·ssa(e_ψ); then the reference model
//! j_d = ω³(ψ_ref − ψ_d) − (2ζ+1)ω²·r_d − (2ζ+1)ω·a_d is integrated by forward Euler
//! (ψ_d, r_d, a_d in that order, from the old values) and r_d is clipped to ±r_max.
//!
//! **Vehicle signs.** The peer's laws are written for its own REMUS 100 (N_uuδr > 0: δr > 0 turns
//! to starboard, r > 0; M_uuδs < 0). On a vehicle with the other rudder convention (Prestero's
//! N_uuδr = −6.15) the same δr turns the other way and the heading loop is positive feedback:
//! ψ runs off with the rudder saturated. The commands are therefore multiplied by
//! [`PvsAutopilotGains::rudder_sign`] = sign(N_uuδr) and [`PvsAutopilotGains::stern_plane_sign`]
//! = −sign(M_uuδs), which the simulator sets from the vehicle; both are +1 on the peer's vehicle,
//! where the product is exact and a run stays bit-identical to the peer's.
//!
//! **Depth reference.** [`ReferenceFilter::Peer`] (default) is step 1 above; it lags a moving
//! reference (by ż_d/ω_z in steady state, 2 m at 0.04 m/s). [`ReferenceFilter::None`] uses z_ref
//! directly and adds the pitch that gives the reference's dive rate,
//! θ_ff = −asin(ż_d/max(u, u_min)) (ż ≈ −u·sin θ), to θ_d.
//!
//! There is no command saturation (the vehicle saturates its actual actuator states). The
//! propeller command is the reference rpm. Floating-point operations follow the peer's order,
//! so a run reproduces the peer's to round-off.
//!
//! | PVS symbol | here | unit |
//! |---|---|---|
//! | `wn_d_z` | `omega_z` | rad/s |
//! | `Kp_z`, `T_z` | `kp_z`, `t_z` | rad/m, s |
//! | `Kp_theta`, `Kd_theta`, `Ki_theta`, `K_w` | `kp_theta`, `kd_theta`, `ki_theta`, `k_w` | 1, s, 1/s, s/m |
//! | `T_nomoto`, `K_nomoto` | `t_nomoto`, `k_nomoto` | s, 1/s |
//! | `wn_d`, `zeta_d`, `r_max` | `omega_psi`, `zeta_psi`, `r_max` | rad/s, -, rad/s |
//! | `K_d`, `K_sigma`, `lam`, `phi_b` | `k_d`, `k_sigma`, `lambda`, `phi_b` | 1/s, rad/s², 1/s, rad/s |

use super::{ControlOutput, Controller, Diagnostics, Health, Measurement, Reference};
use crate::math::{sign, ssa};
use crate::state::Actuators;
use crate::vehicles::ParamError;

/// Gains of [`PvsAutopilot`]. Defaults are the peer's (`remus100.__init__`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PvsAutopilotGains {
    /// Natural frequency of the depth low-pass reference ω_z [rad/s]. PVS `wn_d_z = 0.02`.
    pub omega_z: f64,
    /// Outer-loop depth → pitch proportional gain K_pz [rad/m]. PVS `Kp_z = 0.1`.
    pub kp_z: f64,
    /// Outer-loop integral time T_z \[s\]. PVS `T_z = 100.0`.
    pub t_z: f64,
    /// Pitch proportional gain K_pθ [rad/rad]. PVS `Kp_theta = 5.0`.
    pub kp_theta: f64,
    /// Pitch-rate gain K_dθ [rad/(rad/s)]. PVS `Kd_theta = 2.0`.
    pub kd_theta: f64,
    /// Pitch integral gain K_iθ [rad/(rad·s)]. PVS `Ki_theta = 0.3`.
    pub ki_theta: f64,
    /// Heave-velocity feedback gain K_w [rad/(m/s)]. PVS `K_w = 5.0`.
    pub k_w: f64,
    /// Nomoto time constant T \[s\]. PVS `T_nomoto = T_yaw = 1`.
    pub t_nomoto: f64,
    /// Nomoto gain K [1/s]. PVS `K_nomoto = 5.0/20.0` ("r_max / delta_max").
    pub k_nomoto: f64,
    /// Natural frequency of the heading reference model ω_ψ [rad/s]. PVS `wn_d = 0.1`.
    pub omega_psi: f64,
    /// Relative damping of the heading reference model ζ_ψ [-]. PVS `zeta_d = 1`.
    pub zeta_psi: f64,
    /// Yaw-rate limit of the reference model r_max [rad/s]. PVS `r_max = 5.0 * math.pi / 180`.
    pub r_max: f64,
    /// Sliding-surface parameter λ [1/s]. PVS `lam = 0.1`.
    pub lambda: f64,
    /// Boundary-layer thickness φ_b [rad/s]. PVS `phi_b = 0.1`.
    pub phi_b: f64,
    /// Linear (PID-like) gain on σ, K_d [1/s]. PVS `K_d = 0.5`.
    pub k_d: f64,
    /// Switching gain K_σ [rad/s²]. PVS `K_sigma = 0.05`.
    pub k_sigma: f64,
    /// The vehicle's rudder sign, sign(N_uuδr) [-]: +1 on the peer's vehicle, −1 on
    /// Prestero's REMUS. Not a scenario key: the simulator sets it from the vehicle.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub rudder_sign: f64,
    /// The vehicle's stern-plane sign, −sign(M_uuδs) [-]: +1 on both REMUS models. Not a
    /// scenario key: the simulator sets it from the vehicle.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub stern_plane_sign: f64,
}

/// How the depth reference reaches the outer loop of [`PvsAutopilot`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum ReferenceFilter {
    /// The peer's first-order low-pass of z_ref at ω_z, starting at z = 0.
    #[default]
    Peer,
    /// z_ref directly, with the dive-rate pitch feed-forward from ż_d.
    None,
}

impl ReferenceFilter {
    /// The name as written in scenario files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Peer => "peer",
            Self::None => "none",
        }
    }
}

/// How [`PvsAutopilot`] is run (beside its gains).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PvsAutopilotOptions {
    /// The depth reference form; default the peer's.
    pub reference_filter: ReferenceFilter,
}

/// Smallest surge speed [m/s] the dive-rate feed-forward divides by (at rest no pitch gives a
/// dive rate, and |ż_d/u| ≥ 1 would have no asin).
const FF_U_MIN: f64 = 0.5;
/// Largest feed-forward pitch [rad] (45°): beyond it the depth loop is on its own.
const FF_THETA_MAX: f64 = core::f64::consts::FRAC_PI_4;

impl Default for PvsAutopilotGains {
    fn default() -> Self {
        Self {
            omega_z: 0.02,
            kp_z: 0.1,
            t_z: 100.0,
            kp_theta: 5.0,
            kd_theta: 2.0,
            ki_theta: 0.3,
            k_w: 5.0,
            t_nomoto: 1.0,
            k_nomoto: 5.0 / 20.0,
            omega_psi: 0.1,
            zeta_psi: 1.0,
            // The peer's expression (5π)/180, not 5·(π/180): they differ in the last bit.
            r_max: 5.0 * core::f64::consts::PI / 180.0,
            lambda: 0.1,
            phi_b: 0.1,
            k_d: 0.5,
            k_sigma: 0.05,
            rudder_sign: 1.0,
            stern_plane_sign: 1.0,
        }
    }
}

impl PvsAutopilotGains {
    /// Check every gain finite and in range.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::non_negative("omega_z", self.omega_z)?;
        ParamError::non_negative("kp_z", self.kp_z)?;
        ParamError::positive("t_z", self.t_z)?;
        ParamError::non_negative("kp_theta", self.kp_theta)?;
        ParamError::non_negative("kd_theta", self.kd_theta)?;
        ParamError::non_negative("ki_theta", self.ki_theta)?;
        ParamError::non_negative("k_w", self.k_w)?;
        ParamError::non_negative("t_nomoto", self.t_nomoto)?;
        ParamError::positive("k_nomoto", self.k_nomoto)?;
        ParamError::non_negative("omega_psi", self.omega_psi)?;
        ParamError::non_negative("zeta_psi", self.zeta_psi)?;
        ParamError::positive("r_max", self.r_max)?;
        ParamError::non_negative("lambda", self.lambda)?;
        ParamError::positive("phi_b", self.phi_b)?;
        ParamError::non_negative("k_d", self.k_d)?;
        ParamError::non_negative("k_sigma", self.k_sigma)?;
        for (name, v) in [
            ("rudder_sign", self.rudder_sign),
            ("stern_plane_sign", self.stern_plane_sign),
        ] {
            if v != 1.0 && v != -1.0 {
                return Err(ParamError {
                    name,
                    value: v,
                    requirement: "+1 or -1",
                });
            }
        }
        Ok(())
    }
}

/// Telemetry of [`PvsAutopilot`], with the peer's meaning per step (the columns 20–27 of the
/// reference file `pvs_remus100_depth_vert.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PvsAutopilotDiagnostics {
    /// Low-pass filtered depth reference z_d \[m\] *after* this step's filter update (the value
    /// the control law uses).
    pub z_d: f64,
    /// Pitch command θ_d \[rad\] of the outer loop, this step.
    pub theta_d: f64,
    /// Depth-error integral z_int [m·s] *before* this step's update (the value used).
    pub z_int: f64,
    /// Pitch-error integral θ_int [rad·s] before this step's update.
    pub theta_int: f64,
    /// Reference-model heading ψ_d \[rad\] before this step's update.
    pub psi_d: f64,
    /// Reference-model yaw rate r_d [rad/s] before this step's update.
    pub r_d: f64,
    /// Reference-model yaw acceleration a_d [rad/s²] before this step's update.
    pub a_d: f64,
    /// Heading-error integral ∫ssa(e_ψ) [rad·s] before this step's update.
    pub e_psi_int: f64,
    /// Sliding surface σ [rad/s] this step.
    pub sigma: f64,
    /// Stern-plane angle δs \[rad\] of the peer's control law *before* the sign flip (the
    /// command is −δs).
    pub delta_s_law: f64,
}

impl Diagnostics for PvsAutopilotDiagnostics {
    // `z_d_lp`, not `z_d`: the simulator already records the reference z_d.
    const NAMES: &'static [&'static str] = &[
        "z_d_lp",
        "theta_d",
        "z_int",
        "theta_int",
        "psi_d",
        "r_d",
        "a_d",
        "e_psi_int",
        "sigma",
        "delta_s_law",
    ];
    fn write_values(&self, out: &mut [f64]) {
        out[0] = self.z_d;
        out[1] = self.theta_d;
        out[2] = self.z_int;
        out[3] = self.theta_int;
        out[4] = self.psi_d;
        out[5] = self.r_d;
        out[6] = self.a_d;
        out[7] = self.e_psi_int;
        out[8] = self.sigma;
        out[9] = self.delta_s_law;
    }
}

/// The internal states of the autopilot (all zero at construction, as in PVS).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct State {
    z_d: f64,
    z_int: f64,
    theta_int: f64,
    psi_d: f64,
    r_d: f64,
    a_d: f64,
    e_psi_int: f64,
}

/// The PVS depth (successive loop closure) and heading (integral SMC) autopilot. Takes
/// z_ref = `reference.z_d[0]` \[m\], ψ_ref = `reference.psi_d` \[rad\] and the propeller speed
/// `reference.n_d` \[rpm\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PvsAutopilot {
    gains: PvsAutopilotGains,
    options: PvsAutopilotOptions,
    /// ω_ψ³ of the reference model, PVS `wn**3` (C `pow`), evaluated once.
    omega_psi_cubed: f64,
    state: State,
    last: ControlOutput<PvsAutopilotDiagnostics>,
}

impl PvsAutopilot {
    /// Build with validated gains; every internal state starts at 0 (so z_d starts at the
    /// surface, as in PVS, not at the vehicle's depth).
    pub fn new(gains: PvsAutopilotGains) -> Result<Self, ParamError> {
        Self::with_options(gains, PvsAutopilotOptions::default())
    }

    /// Build with validated gains and `options`.
    pub fn with_options(
        gains: PvsAutopilotGains,
        options: PvsAutopilotOptions,
    ) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            options,
            omega_psi_cubed: libm::pow(gains.omega_psi, 3.0),
            state: State::default(),
            last: ControlOutput::default(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &PvsAutopilotGains {
        &self.gains
    }

    /// The options.
    pub fn options(&self) -> &PvsAutopilotOptions {
        &self.options
    }
}

impl Controller for PvsAutopilot {
    type Diagnostics = PvsAutopilotDiagnostics;

    fn step_checked(
        &mut self,
        m: &Measurement,
        reference: &Reference,
        h: f64,
    ) -> ControlOutput<PvsAutopilotDiagnostics> {
        let g = &self.gains;
        let s = self.state;
        let (psi, r) = (m.eta[5], m.nu[5]);
        let psi_ref = reference.psi_d;

        let Depth {
            z_d,
            theta_d,
            delta_s,
            z_int,
            theta_int,
        } = self.depth_autopilot(m, reference, h);
        let Heading {
            delta_r,
            sigma,
            e_psi_int,
        } = heading_autopilot(g, &s, psi, r, h);
        let (psi_d, r_d, a_d) = self.ref_model3(psi_ref, h);

        // Exact when the signs are +1 (the peer's vehicle).
        let command = Actuators {
            delta_s: -delta_s * g.stern_plane_sign,
            delta_r: delta_r * g.rudder_sign,
            n: reference.n_d,
        };
        let next = State {
            z_d,
            z_int,
            theta_int,
            psi_d,
            r_d,
            a_d,
            e_psi_int,
        };
        let next_finite = [z_d, z_int, theta_int, psi_d, r_d, a_d, e_psi_int]
            .iter()
            .all(|v| v.is_finite());
        if !(command.is_finite() && next_finite) {
            // Finite inputs so large that the law overflows: refuse them like a bad input.
            return self.last.held(Health::HeldBadInput);
        }
        self.state = next;
        self.last = ControlOutput {
            command,
            diagnostics: PvsAutopilotDiagnostics {
                z_d,
                theta_d,
                z_int: s.z_int,
                theta_int: s.theta_int,
                psi_d: s.psi_d,
                r_d: s.r_d,
                a_d: s.a_d,
                e_psi_int: s.e_psi_int,
                sigma,
                delta_s_law: delta_s,
            },
            health: Health::Ok,
        };
        self.last
    }

    fn last_output(&self) -> &ControlOutput<PvsAutopilotDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.state = State::default();
        self.last = ControlOutput::default();
    }
}

/// One step of the depth loop: the filtered reference, θ_d, the law's δs and the integrators.
struct Depth {
    z_d: f64,
    theta_d: f64,
    delta_s: f64,
    z_int: f64,
    theta_int: f64,
}

/// One step of the heading loop: δr, the sliding variable and the integrator.
struct Heading {
    delta_r: f64,
    sigma: f64,
    e_psi_int: f64,
}

impl PvsAutopilot {
    /// Depth (PVS `depthAutopilot`): low-pass reference (exact discretization), PI → θ_d,
    /// PID + heave feedback.
    fn depth_autopilot(&self, m: &Measurement, reference: &Reference, h: f64) -> Depth {
        let (g, s) = (&self.gains, &self.state);
        let (z, theta) = (m.eta[2], m.eta[4]);
        let (w, q) = (m.nu[2], m.nu[4]);
        let z_ref = reference.z_d[0];
        let (z_d, theta_ff) = match self.options.reference_filter {
            ReferenceFilter::Peer => (
                libm::exp(-h * g.omega_z) * s.z_d + (1.0 - libm::exp(-h * g.omega_z)) * z_ref,
                0.0,
            ),
            ReferenceFilter::None => {
                let u = libm::fmax(m.nu[0], FF_U_MIN);
                let ff = -libm::asin(libm::fmax(-1.0, libm::fmin(1.0, reference.z_d[1] / u)));
                (
                    z_ref,
                    libm::fmax(-FF_THETA_MAX, libm::fmin(FF_THETA_MAX, ff)),
                )
            }
        };
        let theta_d = match self.options.reference_filter {
            // The peer's expression as it is (adding 0.0 would not change bits, but stay plain).
            ReferenceFilter::Peer => g.kp_z * ((z - z_d) + (1.0 / g.t_z) * s.z_int),
            ReferenceFilter::None => g.kp_z * ((z - z_d) + (1.0 / g.t_z) * s.z_int) + theta_ff,
        };
        let e_theta = ssa(theta - theta_d);
        let delta_s = -g.kp_theta * e_theta - g.kd_theta * q - g.ki_theta * s.theta_int - g.k_w * w;
        Depth {
            z_d,
            theta_d,
            delta_s,
            z_int: s.z_int + h * (z - z_d),
            theta_int: s.theta_int + h * e_theta,
        }
    }

    /// The third-order heading reference model, forward Euler from the old states (PVS
    /// `refModel3`): the next (ψ_d, r_d, a_d).
    fn ref_model3(&self, psi_ref: f64, h: f64) -> (f64, f64, f64) {
        let (g, s) = (&self.gains, &self.state);
        let wn = g.omega_psi;
        let zeta2 = 2.0 * g.zeta_psi + 1.0;
        let j_d = self.omega_psi_cubed * (psi_ref - s.psi_d)
            - zeta2 * (wn * wn) * s.r_d
            - zeta2 * wn * s.a_d;
        let psi_d = s.psi_d + h * s.r_d;
        let mut r_d = s.r_d + h * s.a_d;
        let a_d = s.a_d + h * j_d;
        if r_d > g.r_max {
            r_d = g.r_max;
        } else if r_d < -g.r_max {
            r_d = -g.r_max;
        }
        (psi_d, r_d, a_d)
    }
}

/// Heading (PVS `headingAutopilot`): integral SMC, errors with the pre-call ψ_d, r_d (e_ψ not
/// wrapped).
fn heading_autopilot(g: &PvsAutopilotGains, s: &State, psi: f64, r: f64, h: f64) -> Heading {
    let e_psi = psi - s.psi_d;
    let e_r = r - s.r_d;
    let lam = g.lambda;
    let lam2 = lam * lam;
    let ssa_e = ssa(e_psi);
    let v_r_dot = s.a_d - 2.0 * lam * e_r - lam2 * ssa_e;
    let v_r = s.r_d - 2.0 * lam * ssa_e - lam2 * s.e_psi_int;
    let sigma = e_r + 2.0 * lam * ssa_e + lam2 * s.e_psi_int;
    let switching = if libm::fabs(sigma / g.phi_b) > 1.0 {
        sign(sigma)
    } else {
        sigma / g.phi_b
    };
    let delta_r = (g.t_nomoto * v_r_dot + v_r - g.k_d * sigma - g.k_sigma * switching) / g.k_nomoto;
    Heading {
        delta_r,
        sigma,
        e_psi_int: s.e_psi_int + h * ssa_e,
    }
}

#[cfg(test)]
mod tests;
