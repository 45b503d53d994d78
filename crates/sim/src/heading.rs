//! The heading channel of a scenario: the `[reference] heading` trajectory, the
//! `[controller] heading` law, and which law steers beside which depth controller.
//!
//! A 6-DOF run always steers: with no heading reference the vehicle holds its initial
//! heading ψ(0), and with no heading law the depth controllers that leave the rudder at 0 get
//! the default `pid` (the propeller's roll torque would otherwise turn the vehicle in a spiral).
//! Controllers with a rudder law of their own (`pvs-autopilot`, `depth-pid`, `open-loop`) keep
//! it unless a law is named. Degrees at the interface, radians inside, wrapped to [−π, π).
//! A `waypoints` reference is steered by line-of-sight guidance ([`Guidance`]): its ψ_d comes
//! from the measured position at each controller update, not from the clock.

use crate::Result;
use crate::controller::AnyController;
use crate::plant::AnyPlant;
use crate::toml_input::TomlSource;
use crate::vehicle::VehicleModel;
use auvdive_core::controllers::heading::{
    HeadingBacksteppingGains, HeadingController, HeadingIsmcGains, HeadingLaw, HeadingPidGains,
    HeadingSettings, YawModel,
};
use auvdive_core::controllers::{Measurement, Reference};
use auvdive_core::guidance::{LosCommand, LosGains, WaypointTracker};
use auvdive_core::math::{EulerTrig, deg2rad, eta_dot, ssa};
use auvdive_core::nalgebra::Vector6;
use auvdive_core::state::Actuators;
use auvdive_core::vehicles::RigidBodyModel;
use serde::{Deserialize, Serialize};

/// `[reference] heading`: the desired heading ψ_d(t) [deg in the file].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum HeadingTrajectory {
    /// ψ_d = `psi_deg`.
    Constant {
        /// Heading \[deg\].
        psi_deg: f64,
    },
    /// ψ_d = `psi0_deg` before `t_step`, `psi1_deg` from then on.
    Step {
        /// Heading before the step \[deg\].
        psi0_deg: f64,
        /// Heading after the step \[deg\].
        psi1_deg: f64,
        /// Step time \[s\].
        t_step: f64,
    },
    /// ψ_d = `psi0_deg` until `t_start`, then turns the short way round at `rate_deg_s` until it
    /// reaches `psi_end_deg` (a turn at a constant rate: r_d = ±rate).
    Ramp {
        /// Start heading \[deg\].
        psi0_deg: f64,
        /// Final heading \[deg\].
        psi_end_deg: f64,
        /// Turn rate |ψ̇_d| [deg/s] (> 0).
        rate_deg_s: f64,
        /// Start time \[s\]. Default 0.
        #[serde(default)]
        t_start: f64,
    },
    /// Straight legs from the initial position through `points` (north, east \[m\]), flown by
    /// line-of-sight guidance: ψ_d = π_k − atan(e/Δ) from the measured position.
    Waypoints {
        /// Waypoints [[x_n, y_e], ...] \[m\], 1 to 1,000 of them.
        #[serde(deserialize_with = "crate::exact::vec_of_arrays")]
        points: Vec<[f64; 2]>,
        /// Lookahead distance Δ \[m\]. Default 10 m.
        #[serde(default)]
        lookahead: Option<f64>,
        /// Acceptance radius R around each waypoint \[m\]. Default 5 m.
        #[serde(default)]
        acceptance_radius: Option<f64>,
        /// Integral gain κ of integral LOS [-] (0: plain LOS, which keeps a cross-track offset
        /// in a cross current). Default 0.2.
        #[serde(default)]
        integral_gain: Option<f64>,
    },
}

/// The most waypoints a path may have.
pub const MAX_WAYPOINTS: usize = 1000;

/// A validated heading reference in radians.
#[derive(Debug, Clone, PartialEq)]
pub enum HeadingReference {
    /// ψ_d \[rad\].
    Constant(f64),
    /// ψ0, ψ1 \[rad\], t_step \[s\].
    Step(f64, f64, f64),
    /// ψ0 \[rad\], signed turn Δψ ∈ [−π, π) \[rad\], rate > 0 [rad/s], t_start \[s\].
    Ramp(f64, f64, f64, f64),
    /// The path (the initial position, then the waypoints) \[m\] and the guidance gains.
    Waypoints(Vec<[f64; 2]>, LosGains),
}

impl HeadingReference {
    /// [ψ_d, ψ̇_d, ψ̈_d] at `t` [rad, rad/s, rad/s²], ψ_d wrapped to [−π, π). A waypoint path
    /// gives its first leg's course here; during a run [`Guidance`] steers it.
    pub fn sample(&self, t: f64) -> (f64, [f64; 2]) {
        match *self {
            Self::Waypoints(ref path, _) => {
                let (from, to) = (path[0], path[1]);
                (libm::atan2(to[1] - from[1], to[0] - from[0]), [0.0; 2])
            }
            Self::Constant(psi) => (psi, [0.0; 2]),
            Self::Step(psi0, psi1, t_step) => (if t < t_step { psi0 } else { psi1 }, [0.0; 2]),
            Self::Ramp(psi0, turn, rate, t_start) => {
                let duration = turn.abs() / rate;
                if t <= t_start {
                    (psi0, [0.0; 2])
                } else if t >= t_start + duration {
                    (ssa(psi0 + turn), [0.0; 2])
                } else {
                    let r = rate * turn.signum();
                    (ssa(psi0 + r * (t - t_start)), [r, 0.0])
                }
            }
        }
    }

    /// The guidance of one run, for a waypoint path.
    pub fn guidance(&self) -> Option<Guidance<'_>> {
        match self {
            Self::Waypoints(path, gains) => Some(Guidance {
                path,
                gains: *gains,
                tracker: WaypointTracker::new(),
                command: None,
                last_t: None,
            }),
            _ => None,
        }
    }
}

/// Line-of-sight guidance during one run: at each controller update ψ_d and ψ̇_d come from the
/// measured horizontal position and velocity, and are held between updates.
#[derive(Debug, Clone)]
pub struct Guidance<'a> {
    path: &'a [[f64; 2]],
    gains: LosGains,
    tracker: WaypointTracker,
    command: Option<LosCommand>,
    /// Time of the last update [s].
    last_t: Option<f64>,
}

impl Guidance<'_> {
    /// Steer from the measurement `m` (its NED velocity from η and ν).
    pub fn update(&mut self, m: &Measurement) {
        let velocity = eta_dot(&m.eta, &m.nu);
        let dt = self.last_t.map_or(0.0, |t0| m.t - t0);
        self.last_t = Some(m.t);
        self.command = self.tracker.step(
            self.path,
            &self.gains,
            [m.eta[0], m.eta[1]],
            [velocity[0], velocity[1]],
            dt,
        );
    }

    /// Put the last guidance command into `r` (unchanged before the first update).
    pub fn apply(&self, r: &mut Reference) {
        if let Some(c) = self.command {
            r.psi_d = c.psi_d;
            r.r_d = [c.r_d, 0.0];
        }
    }
}

/// Validate `[reference]`'s heading: `psi_deg` (the older constant form) or `heading`, not
/// both; neither holds `psi0` \[rad\], the initial heading. A waypoint path starts at `start`,
/// the initial north-east position \[m\].
pub fn reference(
    src: &TomlSource,
    psi_deg: Option<f64>,
    heading: Option<&HeadingTrajectory>,
    start: [f64; 2],
    psi0: f64,
) -> Result<HeadingReference> {
    let angle = |key: &str, v: f64| -> Result<f64> {
        src.in_range(key, v, -1e6, 1e6).map(|v| ssa(deg2rad(v)))
    };
    Ok(match (psi_deg, heading) {
        (Some(_), Some(_)) => {
            return Err(src.invalid(
                "reference.heading",
                "{..}",
                "cannot be given together with reference.psi_deg (psi_deg is a constant heading)",
            ));
        }
        (Some(psi), None) => HeadingReference::Constant(angle("reference.psi_deg", psi)?),
        (None, None) => HeadingReference::Constant(psi0),
        (None, Some(HeadingTrajectory::Constant { psi_deg })) => {
            HeadingReference::Constant(angle("reference.heading.psi_deg", *psi_deg)?)
        }
        (
            None,
            Some(HeadingTrajectory::Step {
                psi0_deg,
                psi1_deg,
                t_step,
            }),
        ) => HeadingReference::Step(
            angle("reference.heading.psi0_deg", *psi0_deg)?,
            angle("reference.heading.psi1_deg", *psi1_deg)?,
            src.finite("reference.heading.t_step", *t_step)?,
        ),
        (
            None,
            Some(HeadingTrajectory::Ramp {
                psi0_deg,
                psi_end_deg,
                rate_deg_s,
                t_start,
            }),
        ) => {
            let psi0 = angle("reference.heading.psi0_deg", *psi0_deg)?;
            let psi_end = angle("reference.heading.psi_end_deg", *psi_end_deg)?;
            let rate = src.in_range("reference.heading.rate_deg_s", *rate_deg_s, 1e-6, 90.0)?;
            HeadingReference::Ramp(
                psi0,
                ssa(psi_end - psi0),
                deg2rad(rate),
                src.finite("reference.heading.t_start", *t_start)?,
            )
        }
        (
            None,
            Some(HeadingTrajectory::Waypoints {
                points,
                lookahead,
                acceptance_radius,
                integral_gain,
            }),
        ) => {
            let gains = los_gains(src, *lookahead, *acceptance_radius, *integral_gain)?;
            waypoints(src, points, gains, start)?
        }
    })
}

/// The line-of-sight guidance gains of a waypoint heading, each checked; defaults where the
/// file gives none.
fn los_gains(
    src: &TomlSource,
    lookahead: Option<f64>,
    acceptance_radius: Option<f64>,
    integral_gain: Option<f64>,
) -> Result<LosGains> {
    let d = LosGains::default();
    Ok(LosGains {
        lookahead: src.in_range(
            "reference.heading.lookahead",
            lookahead.unwrap_or(d.lookahead),
            1e-3,
            1e5,
        )?,
        acceptance_radius: src.in_range(
            "reference.heading.acceptance_radius",
            acceptance_radius.unwrap_or(d.acceptance_radius),
            1e-3,
            1e5,
        )?,
        integral_gain: src.in_range(
            "reference.heading.integral_gain",
            integral_gain.unwrap_or(d.integral_gain),
            0.0,
            10.0,
        )?,
    })
}

/// A waypoint path: 1 to [`MAX_WAYPOINTS`] finite points, each leg longer than the acceptance
/// radius (a shorter one would be accepted the moment it starts, with no course to fly).
fn waypoints(
    src: &TomlSource,
    points: &[[f64; 2]],
    gains: LosGains,
    start: [f64; 2],
) -> Result<HeadingReference> {
    const KEY: &str = "reference.heading.points";
    if points.is_empty() || points.len() > MAX_WAYPOINTS {
        return Err(src.invalid(
            KEY,
            format!("{} points", points.len()),
            &format!("must hold 1 to {MAX_WAYPOINTS} waypoints"),
        ));
    }
    let mut path = Vec::with_capacity(points.len() + 1);
    path.push(start);
    for (i, p) in points.iter().enumerate() {
        for (j, v) in p.iter().enumerate() {
            src.in_range(&format!("{KEY}.{i}.{j}"), *v, -1e7, 1e7)?;
        }
        let prev = path[path.len() - 1];
        let length = (p[0] - prev[0]).hypot(p[1] - prev[1]);
        // The first point may be the start itself (a path written from where the vehicle is).
        let at_start = i == 0 && points.len() > 1;
        if length <= gains.acceptance_radius && !at_start {
            return Err(src.invalid(
                &format!("{KEY}.{i}"),
                format!("[{}, {}]", p[0], p[1]),
                &format!(
                    "is {length} m from the {} (must be farther than the acceptance radius, {} m)",
                    if i == 0 {
                        "initial position"
                    } else {
                        "previous waypoint"
                    },
                    gains.acceptance_radius
                ),
            ));
        }
        path.push(*p);
    }
    Ok(HeadingReference::Waypoints(path, gains))
}

/// `[controller] heading`: the rudder law beside the depth controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum HeadingSection {
    /// No heading law: the rudder is whatever the depth controller commands.
    None,
    /// PID on the heading error (gains at this level: `kp`, `ki`, `kd`).
    Pid(HeadingPidGains),
    /// Backstepping yaw law (`k1`, `k2`, `ki`, `r_max`).
    Backstepping(HeadingBacksteppingGains),
    /// The peer's integral sliding mode with its reference model (`lambda`, `k_sigma`, `eta`,
    /// `phi_b`, `omega`, `zeta`, `r_max`).
    Ismc(HeadingIsmcGains),
}

impl HeadingSection {
    /// The law, or `None` for `kind = "none"`.
    fn law(&self) -> Option<HeadingLaw> {
        match *self {
            Self::None => None,
            Self::Pid(g) => Some(HeadingLaw::Pid(g)),
            Self::Backstepping(g) => Some(HeadingLaw::Backstepping(g)),
            Self::Ismc(g) => Some(HeadingLaw::Ismc(g)),
        }
    }
}

/// The heading channel's template of a scenario: built once at load, copied for each run.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingChannel {
    /// The law named in the file (`None` when the file names none).
    named: Option<HeadingSection>,
    /// The law to use, built on the vehicle's yaw model (`None` on the diving plant or with
    /// `kind = "none"`).
    built: Option<HeadingController>,
}

impl HeadingChannel {
    /// Validate the file's `[controller] heading` for `plant`.
    pub fn new(
        src: &TomlSource,
        section: Option<&HeadingSection>,
        plant: &AnyPlant,
        u0: f64,
    ) -> Result<Self> {
        let model = match plant {
            AnyPlant::SixDof(p) => Some(&p.vehicle),
            AnyPlant::Diving(_) => None,
        };
        let named = section.copied();
        let built = match (model, named) {
            (None, None | Some(HeadingSection::None)) => None,
            (None, Some(_)) => {
                return Err(src.invalid(
                    "controller.heading",
                    "{..}",
                    "needs plant = \"six-dof\" (the diving model has no yaw)",
                ));
            }
            (Some(vehicle), named) => {
                let law = match named {
                    Some(s) => s.law(),
                    None => Some(HeadingLaw::Pid(HeadingPidGains::default())),
                };
                match law {
                    None => None,
                    Some(law) => Some(
                        HeadingController::new(
                            law,
                            yaw_model(vehicle, u0),
                            HeadingSettings::default(),
                        )
                        .map_err(|e| src.param_error("controller.heading", &e))?,
                    ),
                }
            }
        };
        Ok(Self { named, built })
    }

    /// The heading controller that steers beside `controller`: the named law, or — when the
    /// file names none — the default `pid` unless `controller` steers by itself.
    pub fn for_controller(&self, controller: &AnyController) -> Option<HeadingController> {
        if self.named.is_none() && controller.steers() {
            return None;
        }
        self.built
    }
}

/// The nominal yaw model of `vehicle`: inertia M\[5\]\[5\], the rudder's N_uuδr, its limit, and
/// the linear yaw damping N_ur from a central difference of the yaw moment in r at `u0` (the
/// models do not name one coefficient for it: Prestero's has N_ur, Fossen's a damping matrix).
pub fn yaw_model(vehicle: &VehicleModel, u0: f64) -> YawModel {
    let u = if u0.abs() > 0.5 { u0.abs() } else { 1.5 };
    let level = EulerTrig::new(0.0, 0.0, 0.0);
    let dr = 1e-4;
    let moment = |r: f64| {
        let nu = Vector6::new(u, 0.0, 0.0, 0.0, 0.0, r);
        vehicle.generalized_force(&level, &nu, &Actuators::default())[5]
    };
    let n_r = (moment(dr) - moment(-dr)) / (2.0 * dr);
    YawModel {
        inertia: vehicle.mass_matrix()[(5, 5)],
        n_ur: n_r / u,
        n_uu_delta_r: vehicle.n_uu_delta_r(),
        rudder_limit: rudder_limit(RigidBodyModel::actuators(vehicle).rudder.limit),
    }
}

/// The rudder limit a heading law respects [rad]: the vehicle's, or 30° for an unlimited
/// rudder (a law must not ask for a rudder past the stall angle even if the model allows it).
fn rudder_limit(limit: f64) -> f64 {
    if limit.is_finite() {
        limit
    } else {
        deg2rad(30.0)
    }
}
