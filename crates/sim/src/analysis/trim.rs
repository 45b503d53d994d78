//! Steady flight in the vertical plane: given the speed through water U, the dive rate W = ż
//! and a buoyancy error, the pitch θ, heave w, stern plane δs and propeller (rpm, or the thrust
//! of a constant-thrust vehicle) at which the 6-DOF model has u̇ = ẇ = q̇ = 0 and ż = W, with
//! φ = ψ = 0, v = p = r = 0, δr = 0, q = 0, in still water.
//!
//! Newton's method with a central-difference Jacobian on the four residuals
//! r = [u̇, ẇ, q̇, ż − W], backtracking when a full step does not reduce max|r|.

use crate::plant::AnyPlant;
use crate::vehicle::VehicleModel;
use auvdive_core::environment::Environment;
use auvdive_core::nalgebra::{Matrix4, Vector4, Vector6};
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::{Plant, Propulsion, RigidBodyModel, SixDof};
use serde::Serialize;

/// The largest residual max|r| \[SI\] a trim is accepted with.
pub const TRIM_TOLERANCE: f64 = 1e-9;
/// Newton iterations before giving up.
pub const MAX_ITERATIONS: usize = 100;

/// What steady flight to solve for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimSpec {
    /// Surge speed through water U [m/s], > 0.
    pub speed: f64,
    /// Dive rate W = ż [m/s] (positive down).
    pub dive_rate: f64,
    /// Buoyancy added to the vehicle's own B \[N\] (positive = more buoyant), at the body
    /// origin (as [`Environment::buoyancy_delta`]).
    pub buoyancy_delta: f64,
}

/// A steady flight condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trim {
    /// U [m/s].
    pub speed: f64,
    /// W = ż [m/s].
    pub dive_rate: f64,
    /// The buoyancy added to the vehicle's B \[N\].
    pub buoyancy_delta: f64,
    /// Pitch θ \[rad\] (positive nose up).
    pub theta: f64,
    /// Heave w [m/s].
    pub w: f64,
    /// Stern plane δs \[rad\].
    pub delta_s: f64,
    /// Propeller speed \[rpm\]: solved for an rpm-driven propeller; for a constant-thrust
    /// vehicle it has no effect and is 0.
    pub n: f64,
    /// Propeller thrust \[N\]: the vehicle's at `n`, or for a constant-thrust vehicle the thrust
    /// steady flight needs (the vehicle's own constant thrust plus [`Self::thrust_deficit`]).
    pub thrust: f64,
    /// Constant-thrust vehicles: the thrust beyond the vehicle's own needed at this speed \[N\]
    /// (0 at the vehicle's natural speed). Always 0 for rpm propellers.
    pub thrust_deficit: f64,
    /// Whether the thrust is constant (not set by the rpm).
    pub constant_thrust: bool,
    /// max|[u̇, ẇ, q̇, ż − W]| at the solution [m/s², m/s², rad/s², m/s].
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

impl Trim {
    /// The plant state of this trim (at depth 0, heading 0).
    pub fn state(&self) -> PlantState {
        PlantState {
            eta: Vector6::new(0.0, 0.0, 0.0, 0.0, self.theta, 0.0),
            nu: Vector6::new(self.speed, 0.0, self.w, 0.0, 0.0, 0.0),
            actuators: Actuators {
                delta_s: self.delta_s,
                delta_r: 0.0,
                n: self.n,
            },
        }
    }

    /// The environment of this trim: still water, the buoyancy delta and, for a
    /// constant-thrust vehicle, the thrust deficit as a surge force.
    pub fn environment(&self) -> Environment {
        environment(self.buoyancy_delta, self.thrust_deficit)
    }
}

/// Why no trim was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum NoTrim {
    /// The spec itself is unusable (speed ≤ 0 or non-finite values).
    BadSpec {
        /// What is wrong.
        what: &'static str,
    },
    /// Steady flight needs more stern plane than the vehicle has.
    FinLimit {
        /// The δs steady flight would need \[rad\].
        delta_s: f64,
        /// The stern-plane limit \[rad\].
        limit: f64,
        /// The pitch of that solution \[rad\].
        theta: f64,
    },
    /// Steady flight needs more propeller speed than the vehicle has.
    PropellerLimit {
        /// The rpm steady flight would need.
        n: f64,
        /// The propeller limit \[rpm\].
        limit: f64,
    },
    /// Newton's method did not reach the tolerance.
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The best residual reached.
        residual: f64,
        /// δs at the best iterate \[rad\] (a value far beyond the fin limit means no trim).
        delta_s: f64,
    },
}

impl NoTrim {
    /// One sentence for the user.
    pub fn describe(&self) -> String {
        match *self {
            Self::BadSpec { what } => format!("no trim: {what}"),
            Self::FinLimit {
                delta_s,
                limit,
                theta,
            } => format!(
                "no trim within the fin limit: steady flight needs delta_s = {:.2} deg (theta = {:.2} deg), the stern plane is limited to +-{:.2} deg",
                delta_s.to_degrees(),
                theta.to_degrees(),
                limit.to_degrees()
            ),
            Self::PropellerLimit { n, limit } => format!(
                "no trim within the propeller limit: steady flight needs {n:.1} rpm, the propeller is limited to {limit:.1} rpm"
            ),
            Self::NotConverged {
                iterations,
                residual,
                delta_s,
            } => format!(
                "no trim within the fin limit: Newton's method did not converge in {iterations} iterations (residual {residual:.3e}, delta_s {:.2} deg at the best iterate)",
                delta_s.to_degrees()
            ),
        }
    }
}

fn environment(buoyancy_delta: f64, thrust_deficit: f64) -> Environment {
    Environment {
        buoyancy_delta,
        tau_disturbance: Vector6::new(thrust_deficit, 0.0, 0.0, 0.0, 0.0, 0.0),
        ..Environment::default()
    }
}

/// True when the vehicle's thrust does not depend on the rpm command.
pub fn has_constant_thrust(vehicle: &VehicleModel) -> bool {
    matches!(
        vehicle,
        VehicleModel::Prestero(p) if matches!(p.params().propulsion, Propulsion::Constant { .. })
    )
}

/// The unknowns x = [θ, w, δs, p] (p = rpm, or the thrust deficit [N]) → the residuals.
struct Problem {
    plant: SixDof<VehicleModel>,
    spec: TrimSpec,
    constant_thrust: bool,
}

impl Problem {
    fn residual(&self, x: &Vector4<f64>) -> Vector4<f64> {
        let (n, deficit) = if self.constant_thrust {
            (0.0, x[3])
        } else {
            (x[3], 0.0)
        };
        let state = Trim {
            speed: self.spec.speed,
            dive_rate: self.spec.dive_rate,
            buoyancy_delta: self.spec.buoyancy_delta,
            theta: x[0],
            w: x[1],
            delta_s: x[2],
            n,
            thrust: 0.0,
            thrust_deficit: deficit,
            constant_thrust: self.constant_thrust,
            residual: 0.0,
            iterations: 0,
        }
        .state();
        let d = self
            .plant
            .derivative(0.0, &state, &environment(self.spec.buoyancy_delta, deficit));
        Vector4::new(
            d.nu_dot[0],
            d.nu_dot[2],
            d.nu_dot[4],
            d.eta_dot[2] - self.spec.dive_rate,
        )
    }

    fn jacobian(&self, x: &Vector4<f64>) -> Matrix4<f64> {
        let mut j = Matrix4::zeros();
        for k in 0..4 {
            let h = 1e-6 * x[k].abs().max(1.0);
            let mut xp = *x;
            let mut xm = *x;
            xp[k] += h;
            xm[k] -= h;
            let col = (self.residual(&xp) - self.residual(&xm)) / (2.0 * h);
            j.set_column(k, &col);
        }
        j
    }
}

/// Solve steady flight of `vehicle` (its 6-DOF equations) for `spec`.
pub fn solve(vehicle: &VehicleModel, spec: &TrimSpec) -> Result<Trim, NoTrim> {
    check_spec(spec)?;
    let constant_thrust = has_constant_thrust(vehicle);
    let actuators = *RigidBodyModel::actuators(vehicle);
    let problem = Problem {
        plant: SixDof::new(vehicle.clone()),
        spec: *spec,
        constant_thrust,
    };
    let p0 = if constant_thrust {
        0.0
    } else {
        0.5 * actuators.propeller.limit.min(1e4)
    };
    let mut x = Vector4::new(-(spec.dive_rate / spec.speed).asin(), 0.0, 0.0, p0);
    let (r, iterations) = newton(&problem, &mut x);
    let norm = |r: &Vector4<f64>| r.amax();
    let residual = norm(&r);
    if residual.is_nan() || residual > TRIM_TOLERANCE {
        return Err(NoTrim::NotConverged {
            iterations,
            residual,
            delta_s: x[2],
        });
    }
    if x[2].abs() > actuators.stern_plane.limit {
        return Err(NoTrim::FinLimit {
            delta_s: x[2],
            limit: actuators.stern_plane.limit,
            theta: x[0],
        });
    }
    let (n, deficit) = if constant_thrust {
        (0.0, x[3])
    } else {
        (x[3], 0.0)
    };
    if !constant_thrust && n.abs() > actuators.propeller.limit {
        return Err(NoTrim::PropellerLimit {
            n,
            limit: actuators.propeller.limit,
        });
    }
    let mut trim = Trim {
        speed: spec.speed,
        dive_rate: spec.dive_rate,
        buoyancy_delta: spec.buoyancy_delta,
        theta: x[0],
        w: x[1],
        delta_s: x[2],
        n,
        thrust: 0.0,
        thrust_deficit: deficit,
        constant_thrust,
        residual,
        iterations,
    };
    trim.thrust = vehicle.thrust(spec.speed, &trim.state().actuators) + deficit;
    Ok(trim)
}

/// A speed, dive rate and buoyancy error a trim can be asked for.
fn check_spec(spec: &TrimSpec) -> Result<(), NoTrim> {
    if !(spec.speed.is_finite() && spec.speed > 0.0) {
        return Err(NoTrim::BadSpec {
            what: "the speed through water must be finite and > 0",
        });
    }
    if !(spec.dive_rate.is_finite() && spec.buoyancy_delta.is_finite()) {
        return Err(NoTrim::BadSpec {
            what: "the dive rate and the buoyancy error must be finite",
        });
    }
    if spec.dive_rate.abs() >= spec.speed {
        return Err(NoTrim::BadSpec {
            what: "the dive rate must be smaller in magnitude than the speed",
        });
    }
    Ok(())
}

/// Newton's method with backtracking from `x` (updated in place): the last residual and the
/// number of iterations. It stops at 1 % of the tolerance, after `MAX_ITERATIONS`, or when no
/// step of 1, 1/2, … reduces max|r|.
fn newton(problem: &Problem, x: &mut Vector4<f64>) -> (Vector4<f64>, usize) {
    let norm = |r: &Vector4<f64>| r.amax();
    let mut r = problem.residual(x);
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS && norm(&r) > 0.01 * TRIM_TOLERANCE {
        iterations += 1;
        let Some(dx) = problem.jacobian(x).lu().solve(&(-r)) else {
            break;
        };
        // Backtracking: take the largest of 1, 1/2, … that reduces max|r|.
        let mut step = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let xn = *x + dx * step;
            let rn = problem.residual(&xn);
            if rn.iter().all(|v| v.is_finite()) && norm(&rn) < norm(&r) {
                *x = xn;
                r = rn;
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    (r, iterations)
}

/// What a user asks of a scenario's trim; `None` keeps the scenario's value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrimRequest {
    /// U [m/s]; default the scenario's initial u.
    pub speed: Option<f64>,
    /// W [m/s]; default 0.
    pub dive_rate: Option<f64>,
    /// The total buoyancy error B − W \[N\]; default the scenario's `vehicle.buoyancy_error_n`.
    pub buoyancy_error: Option<f64>,
}

/// The 6-DOF plant of `plant`'s vehicle (what trim and linearisation use).
pub fn six_dof(plant: &AnyPlant) -> SixDof<VehicleModel> {
    SixDof::new(plant.vehicle().clone())
}
