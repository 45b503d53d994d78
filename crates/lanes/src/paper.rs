//! The paper's runs on L lanes: the NN backstepping law (eqs. 11–30, 42) and the reduced
//! diving plant under RK4, for L members of a sweep that differ in their initial state only.
//!
//! What the lanes share is computed once: the reference, the environment at each stage time,
//! and every branch on the settings. What depends on the state runs lane by lane, in the order
//! of operations of [`auvdive_core::controllers::nn_backstepping::NnBackstepping`] and of the
//! plant, so each lane has the bits of its scalar run (`tests/bit_identity.rs`).
//!
//! This is the kernel only: the input guard, the supervisor, the envelope, the metrics and the
//! recorder of [`auvdive_sim::executor::RunState`] are not here.

use crate::number::Lanes;
use auvdive_core::controllers::Diagnostics;
use auvdive_core::controllers::nn_backstepping::{
    self as nn, Basis, BasisPreset, Bounding, DerivativeMode, NnBacksteppingDiagnostics,
    NnBacksteppingGains, StabilizerInputs, StabilizerParams,
};
use auvdive_core::controllers::{AnyController, Reference};
use auvdive_core::environment::{Environment, EnvironmentAt};
use auvdive_core::integrators::Integrator;
use auvdive_core::math::nan_unless_finite;
use auvdive_core::state::{Actuators, OdeState, PlantState};
use auvdive_core::vehicles::{
    DivingModel, HeaveMode, Kinematics, Longitudinal, Plant, Prestero, SurgeMode,
};
use auvdive_sim::plant::AnyPlant;
use auvdive_sim::scenario::{Scenario, Stepping, TimeTable};
use auvdive_sim::supervisor::FallbacksSection;
use auvdive_sim::vehicle::VehicleModel;
use core::ops::{Add, Mul};

/// The entries of `paper-69` that can be nonzero in the longitudinal plane.
const PLANE: usize = 28;

/// Why a scenario cannot run on lanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unsupported(pub &'static str);

impl core::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "the lane prototype does not cover {}", self.0)
    }
}

/// `base` once for each initial depth in `depths` \[m\]: the members of a sweep that disperses
/// `initial.z` only, which lanes can run together.
pub fn members(base: &Scenario, depths: &[f64]) -> Vec<Scenario> {
    depths
        .iter()
        .map(|&z| {
            let mut s = base.clone();
            s.initial.eta[2] = z;
            s
        })
        .collect()
}

/// The adaptive states of L runs.
#[derive(Debug, Clone, Copy)]
struct Adaptive<const L: usize> {
    c_hat_z: Lanes<L>,
    c_hat_z2: Lanes<L>,
    c_hat_b: Lanes<L>,
    c_hat_q: Lanes<L>,
}

/// L runs of one scenario in lock-step.
#[derive(Debug, Clone)]
pub struct PaperLanes<'s, const L: usize> {
    scenario: &'s Scenario,
    /// The sweep's table of the reference and the environment, if it fits the scenario.
    table: Option<&'s TimeTable>,
    plant: &'s DivingModel<VehicleModel>,
    /// The vehicle, when the plant's derivative can run on lanes ([`LaneForces`]).
    lane_vehicle: Option<&'s Prestero>,
    integrator: Integrator,
    gains: NnBacksteppingGains,
    params: StabilizerParams,
    /// W₀ on the plane entries.
    w0: [Lanes<L>; PLANE],
    /// Ŵ on the plane entries (every other entry stays +0: law (30) keeps it so in the plane).
    w_hat: [Lanes<L>; PLANE],
    state: Adaptive<L>,
    /// (t, ν) of each lane's last committed step, and whether it has one.
    prev_t: Lanes<L>,
    prev_nu: [Lanes<L>; 6],
    has_prev: [bool; L],
    nu_dot: [Lanes<L>; 6],
    x: [PlantState; L],
    command: [Actuators; L],
    /// Whether each lane's last controller step held its command (non-finite inside the law).
    held: [bool; L],
    k: u64,
}

impl<'s, const L: usize> PaperLanes<'s, L> {
    /// L runs of `scenario` from `initial[l]`, each with a fresh copy of its controller.
    pub fn new(scenario: &'s Scenario, initial: [PlantState; L]) -> Result<Self, Unsupported> {
        let AnyPlant::Diving(plant) = &scenario.plant else {
            return Err(Unsupported("a six-dof plant"));
        };
        let Stepping::Integrate(integrator) = scenario.settings.stepping else {
            return Err(Unsupported("peer stepping"));
        };
        if !scenario.faults.is_empty() {
            return Err(Unsupported("faults"));
        }
        if !scenario.sensors.is_empty() {
            return Err(Unsupported("sensor models"));
        }
        if scenario.fallbacks != FallbacksSection::default() {
            return Err(Unsupported("supervisor fallbacks"));
        }
        let heading = scenario.heading.for_controller(&scenario.controller);
        if heading.is_some() || scenario.speed.is_some() {
            return Err(Unsupported("a heading or speed channel"));
        }
        let AnyController::NnBackstepping(c) = &scenario.controller else {
            return Err(Unsupported("a controller other than nn-backstepping"));
        };
        let opt = c.options();
        if opt.mode != DerivativeMode::Paper || opt.bounding != Bounding::Paper {
            return Err(Unsupported("mode or bounding other than paper"));
        }
        if opt.basis != Basis::preset(BasisPreset::Paper69) {
            return Err(Unsupported("a basis other than paper-69"));
        }
        let plane: Vec<usize> = opt.basis.plane_entries().indices().collect();
        let w0_all = c.w0();
        let off_plane_zero =
            (0..w0_all.len()).all(|k| plane.contains(&k) || w0_all[k].to_bits() == 0);
        if !off_plane_zero || plane.len() != PLANE {
            return Err(Unsupported("a weight prior off the longitudinal plane"));
        }
        let w0: [Lanes<L>; PLANE] = core::array::from_fn(|e| Lanes::splat(w0_all[plane[e]]));
        let gains = *c.gains();
        Ok(Self {
            scenario,
            table: scenario.fitting_time_table(),
            plant,
            lane_vehicle: LaneForces::<L>::vehicle(plant, &scenario.environment),
            integrator,
            gains,
            params: StabilizerParams::from(&gains),
            w0,
            w_hat: w0,
            state: Adaptive {
                c_hat_z: Lanes::splat(gains.c_z0),
                c_hat_z2: Lanes::splat(gains.c_z0),
                c_hat_b: Lanes::splat(gains.c_b0),
                c_hat_q: Lanes::splat(gains.c_q0),
            },
            prev_t: Lanes::splat(0.0),
            prev_nu: [Lanes::splat(0.0); 6],
            has_prev: [false; L],
            nu_dot: [Lanes::splat(0.0); 6],
            x: initial,
            command: [Actuators::default(); L],
            held: [false; L],
            k: 0,
        })
    }

    /// The plant state of lane `l` at step k.
    pub fn state(&self, l: usize) -> &PlantState {
        &self.x[l]
    }

    /// The command lane `l` holds.
    pub fn command(&self, l: usize) -> &Actuators {
        &self.command[l]
    }

    /// Whether lane `l`'s last controller step held its command.
    pub fn held(&self, l: usize) -> bool {
        self.held[l]
    }

    /// Step k: the controller when its period is due, then the plant one step h.
    pub fn step(&mut self) -> Result<(), Unsupported> {
        let st = &self.scenario.settings;
        let t = self.k as f64 * st.h;
        if self.k.is_multiple_of(st.control_every) {
            let r = self.scenario.reference_at(self.table, self.k);
            self.control(t, &r, st.ts)?;
        }
        self.advance(t);
        self.k += 1;
        Ok(())
    }

    /// One period of the law on every lane (`NnBackstepping::step_checked`).
    fn control(&mut self, t: f64, r: &Reference, dt: f64) -> Result<(), Unsupported> {
        let g = self.gains;
        let x = &self.x;
        let nu: [Lanes<L>; 6] = core::array::from_fn(|i| Lanes::from_fn(|l| x[l].nu[i]));
        let eta = |i: usize| Lanes::<L>::from_fn(|l| x[l].eta[i]);
        let (z, theta, roll) = (eta(2), eta(4), eta(3));
        let (u, q) = (nu[0], nu[4]);
        let nu_dot = self.nu_dot_estimate(t, &nu, dt);
        for l in 0..L {
            let at = |a: &[Lanes<L>; 6]| core::array::from_fn(|i| a[i].0[l]);
            if !nn::motion_in_plane(&at(&nu), &at(&nu_dot), roll.0[l]) {
                return Err(Unsupported("motion off the longitudinal plane"));
            }
        }

        // Steps 1 and 2 on lanes: the very `stabilizers` and partials the scalar law runs.
        let st = &self.state;
        let inputs = StabilizerInputs {
            z,
            theta,
            q,
            z_d: Lanes::splat(r.z_d[0]),
            z_d1: Lanes::splat(r.z_d[1]),
            z_d2: Lanes::splat(r.z_d[2]),
            c_hat_z: st.c_hat_z,
            c_hat_z2: st.c_hat_z2,
            u,
        };
        let s = nn::stabilizers(
            &inputs,
            &self.params,
            DerivativeMode::Paper,
            Bounding::Paper,
        );
        let parts = nn::stabilizer_partials(
            &inputs,
            &s,
            &self.params,
            DerivativeMode::Paper,
            Bounding::Paper,
        );
        let b3 = nn::b3(
            &parts.alpha2,
            &nn::B3Rates {
                theta,
                q,
                z_d1: inputs.z_d1,
                z_d2: inputs.z_d2,
                z_d3: Lanes::splat(r.z_d[3]),
                c_hat_z_dot: s.c_hat_z_dot,
                c_hat_z2_dot: s.c_hat_z2_dot,
            },
            g.u0,
            DerivativeMode::Paper,
        );
        let dalpha2_dz = parts.alpha2[nn::Var::Z as usize];
        let phi_q =
            Lanes::<L>::from_fn(|l| nn::phi_q(dalpha2_dz.0[l], s.phi_dz.0[l], Bounding::Paper));
        let x3 = Lanes::<L>::from_fn(|l| nn::x3(q.0[l], s.alpha2.0[l]));

        // Step 3: Φ on the plane entries, the weight pass, τ_q (28), δs (42).
        let trig_roll: [(f64, f64); L] =
            core::array::from_fn(|l| auvdive_core::math::sincos(roll.0[l]));
        let c_phi = Lanes::from_fn(|l| trig_roll[l].1);
        let phi = plane_basis(&nu, &nu_dot, (s.sin_theta, c_phi, s.cos_theta), b3);
        let mut w_next = [Lanes::<L>::splat(0.0); PLANE];
        let (mut w_phi, mut w_sq, mut not_finite) = (
            Lanes::<L>::splat(0.0),
            Lanes::<L>::splat(0.0),
            Lanes::<L>::splat(0.0),
        );
        for e in 0..PLANE {
            let (w, p, w0) = (self.w_hat[e], phi[e], self.w0[e]);
            let next = Lanes::from_fn(|l| {
                nn::euler(
                    w.0[l],
                    nn::w_hat_dot(p.0[l], x3.0[l], w.0[l], w0.0[l], &g),
                    dt,
                )
            });
            w_next[e] = next;
            not_finite = not_finite + next.map(nan_unless_finite);
            w_phi = w_phi + w * p;
            w_sq = w_sq + w * w;
        }

        let mut next = *st;
        for l in 0..L {
            let sw = nn::Step3Switching::new(x3.0[l], g.phi_b, phi_q.0[l], &g);
            let (c_b, c_q) = (st.c_hat_b.0[l], st.c_hat_q.0[l]);
            let tau = nn::tau_q(
                s.x2.0[l], x3.0[l], w_phi.0[l], c_b, c_q, g.phi_b, phi_q.0[l], &sw, &g,
            );
            let delta_s_unsat = nn::delta_s(tau, g.m_uu_delta_s, u.0[l], g.u_floor);
            let (delta_s, saturated) = nn::fin_limited(delta_s_unsat, g.fin_limit);
            let adapted = [
                nn::euler(st.c_hat_z.0[l], s.c_hat_z_dot.0[l], dt),
                nn::euler(st.c_hat_z2.0[l], s.c_hat_z2_dot.0[l], dt),
                nn::euler(c_b, nn::c_hat_b_dot(x3.0[l], g.phi_b, c_b, &sw, &g), dt),
                nn::euler(c_q, nn::c_hat_q_dot(x3.0[l], phi_q.0[l], c_q, &sw, &g), dt),
            ];
            let (x1, x2, x3l) = (s.x1.0[l], s.x2.0[l], x3.0[l]);
            // The law's diagnostics, for its rule that a step is committed only if all are finite.
            let diagnostics = NnBacksteppingDiagnostics {
                x1,
                x2,
                x3: x3l,
                alpha1: s.alpha1.0[l],
                alpha2: s.alpha2.0[l],
                b3: b3.0[l],
                tau_q: tau,
                w_phi: w_phi.0[l],
                c_hat_z: st.c_hat_z.0[l],
                c_hat_z2: st.c_hat_z2.0[l],
                c_hat_b: c_b,
                c_hat_q: c_q,
                w_hat_norm: libm::sqrt(w_sq.0[l]),
                saturated: if saturated { 1.0 } else { 0.0 },
                v_err: 0.5 * (x1 * x1 + x2 * x2 + x3l * x3l),
                phi_dz: s.phi_dz.0[l],
                phi_q: phi_q.0[l],
                delta_s_unsat,
            };
            let finite = !not_finite.0[l].is_nan()
                && adapted.iter().all(|v| v.is_finite())
                && delta_s.is_finite()
                && diagnostics.all_finite();
            self.held[l] = !finite;
            if !finite {
                continue;
            }
            next.c_hat_z.0[l] = adapted[0];
            next.c_hat_z2.0[l] = adapted[1];
            next.c_hat_b.0[l] = adapted[2];
            next.c_hat_q.0[l] = adapted[3];
            for (w, next) in self.w_hat.iter_mut().zip(&w_next) {
                w.0[l] = next.0[l];
            }
            self.prev_t.0[l] = t;
            for i in 0..6 {
                self.prev_nu[i].0[l] = nu[i].0[l];
                self.nu_dot[i].0[l] = nu_dot[i].0[l];
            }
            self.has_prev[l] = true;
            self.command[l] = Actuators {
                delta_s,
                delta_r: 0.0,
                n: r.n_d,
            };
        }
        self.state = next;
        Ok(())
    }

    /// v̇ of each lane: the one-step-old difference quotient of ν, through the optional
    /// low-pass (`NnBackstepping`'s).
    fn nu_dot_estimate(&self, t: f64, nu: &[Lanes<L>; 6], dt: f64) -> [Lanes<L>; 6] {
        let elapsed = Lanes::from_fn(|l| {
            let e = t - self.prev_t.0[l];
            if e > 0.0 { e } else { dt }
        });
        let blend = nn::nu_dot_blend(elapsed, self.gains.nu_dot_filter_tc);
        core::array::from_fn(|i| {
            let out = nn::nu_dot_entry(nu[i], self.prev_nu[i], self.nu_dot[i], elapsed, blend);
            Lanes::from_fn(|l| if self.has_prev[l] { out.0[l] } else { 0.0 })
        })
    }

    /// The plant one step h from t under the held commands.
    fn advance(&mut self, t: f64) {
        let (plant, env, h) = (
            self.plant,
            &self.scenario.environment,
            self.scenario.settings.h,
        );
        let mut x0 = self.x;
        for (x, command) in x0.iter_mut().zip(&self.command) {
            x.actuators = plant.actuators().step(&x.actuators, command, h);
        }
        let actuators: [Actuators; L] = core::array::from_fn(|l| x0[l].actuators);
        let s0 = LonLanes::from_lanes(&core::array::from_fn(|l| Longitudinal::of(&x0[l])));
        let (scenario, table, k) = (self.scenario, self.table, self.k);
        let at = |tt| scenario.environment_at(table, k, tt);
        let s1 = match self.lane_vehicle {
            Some(vehicle) => {
                let forces = LaneForces::new(plant, vehicle, env, &actuators);
                let f = |a: &EnvironmentAt, s: &LonLanes<L>| forces.derivative(a, s);
                self.integrator.step_at(at, f, t, &s0, h)
            }
            None => {
                let f = |a: &EnvironmentAt, s: &LonLanes<L>| {
                    let d: [Longitudinal; L] = core::array::from_fn(|l| {
                        plant.longitudinal_derivative(a, &s.lane(l), &actuators[l], env)
                    });
                    LonLanes::from_lanes(&d)
                };
                self.integrator.step_at(at, f, t, &s0, h)
            }
        };
        for (l, (x, x0)) in self.x.iter_mut().zip(&x0).enumerate() {
            *x = s1.lane(l).into_state(x0);
        }
    }
}

/// Φ of `paper-69` (eq. 41) on its plane entries, ascending: (u, w, q), (u̇, ẇ, q̇), their
/// products in the Kronecker square, (sinθ, cosφ, cosθ), theirs, and b₃.
fn plane_basis<const L: usize>(
    nu: &[Lanes<L>; 6],
    nu_dot: &[Lanes<L>; 6],
    (s_th, c_phi, c_th): (Lanes<L>, Lanes<L>, Lanes<L>),
    b3: Lanes<L>,
) -> [Lanes<L>; PLANE] {
    let v = [nu[0], nu[2], nu[4]];
    let gl = [s_th, c_phi, c_th];
    let mut out = [Lanes::splat(0.0); PLANE];
    out[..3].copy_from_slice(&v);
    out[3..6].copy_from_slice(&[nu_dot[0], nu_dot[2], nu_dot[4]]);
    for i in 0..3 {
        for j in 0..3 {
            out[6 + 3 * i + j] = v[i] * v[j];
            out[18 + 3 * i + j] = gl[i] * gl[j];
        }
    }
    out[15..18].copy_from_slice(&gl);
    out[27] = b3;
    out
}

/// The longitudinal states of L runs, entry by entry.
#[derive(Debug, Clone, Copy)]
struct LonLanes<const L: usize> {
    x: [f64; L],
    z: [f64; L],
    theta: [f64; L],
    u: [f64; L],
    w: [f64; L],
    q: [f64; L],
}

impl<const L: usize> LonLanes<L> {
    fn from_lanes(d: &[Longitudinal; L]) -> Self {
        Self {
            x: core::array::from_fn(|l| d[l].x),
            z: core::array::from_fn(|l| d[l].z),
            theta: core::array::from_fn(|l| d[l].theta),
            u: core::array::from_fn(|l| d[l].u),
            w: core::array::from_fn(|l| d[l].w),
            q: core::array::from_fn(|l| d[l].q),
        }
    }

    fn lane(&self, l: usize) -> Longitudinal {
        Longitudinal {
            x: self.x[l],
            z: self.z[l],
            theta: self.theta[l],
            u: self.u[l],
            w: self.w[l],
            q: self.q[l],
        }
    }

    /// `f` of each pair of entries.
    fn zip(self, o: &Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let m = |a: [f64; L], b: [f64; L]| core::array::from_fn(|l| f(a[l], b[l]));
        Self {
            x: m(self.x, o.x),
            z: m(self.z, o.z),
            theta: m(self.theta, o.theta),
            u: m(self.u, o.u),
            w: m(self.w, o.w),
            q: m(self.q, o.q),
        }
    }

    /// `f` of each entry.
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        self.zip(&self, |a, _| f(a))
    }
}

/// +0 in every entry, as [`Longitudinal`]'s default.
impl<const L: usize> Default for LonLanes<L> {
    fn default() -> Self {
        Self::from_lanes(&[Longitudinal::default(); L])
    }
}

impl<const L: usize> Add for LonLanes<L> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        self.zip(&o, |a, b| a + b)
    }
}

impl<const L: usize> Mul<f64> for LonLanes<L> {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        self.map(|a| a * k)
    }
}

/// Entry by entry, as [`Longitudinal`]'s.
impl<const L: usize> OdeState for LonLanes<L> {
    type Derivative = Self;
    fn advanced(&self, d: &Self, h: f64) -> Self {
        *self + *d * h
    }
}

/// The reduced diving plant's derivative on lanes (`DivingModel::longitudinal_derivative`,
/// operation for operation) where the lanes can share it: a Prestero vehicle with surge and
/// heave held, in still water without a buoyancy error. Otherwise it runs lane by lane.
struct LaneForces<'a, const L: usize> {
    plant: &'a DivingModel<VehicleModel>,
    vehicle: &'a Prestero,
    env: &'a Environment,
    delta_s: Lanes<L>,
    x_prop: Lanes<L>,
}

impl<'a, const L: usize> LaneForces<'a, L> {
    /// The vehicle of `plant` if its derivative can run on lanes in `env`.
    fn vehicle(plant: &'a DivingModel<VehicleModel>, env: &Environment) -> Option<&'a Prestero> {
        let VehicleModel::Prestero(vehicle) = &plant.vehicle else {
            return None;
        };
        let o = &plant.options;
        let still = env.current_ned.iter().all(|&c| c == 0.0) && env.buoyancy_delta == 0.0;
        (still && o.surge == SurgeMode::Held && o.heave == HeaveMode::Held).then_some(vehicle)
    }

    /// The forces of one step under the actuator positions `actuators`.
    fn new(
        plant: &'a DivingModel<VehicleModel>,
        vehicle: &'a Prestero,
        env: &'a Environment,
        actuators: &[Actuators; L],
    ) -> Self {
        Self {
            plant,
            vehicle,
            env,
            delta_s: Lanes::from_fn(|l| actuators[l].delta_s),
            x_prop: Lanes::from_fn(|l| vehicle.propeller(actuators[l].n).0),
        }
    }

    fn derivative(&self, at: &EnvironmentAt, s: &LonLanes<L>) -> LonLanes<L> {
        let lanes = |a: [f64; L]| Lanes(a);
        let (theta, u, w, q) = (lanes(s.theta), lanes(s.u), lanes(s.w), lanes(s.q));
        let (sth, cth) = auvdive_core::scalar::Scalar::sin_cos(theta);
        // ν_r = ν − ν_c with ν_c = +0 in still water: u − 0 is u, bit for bit.
        let [fx, fz, fm] =
            self.vehicle
                .longitudinal_force_on((sth, cth), (u, w, q), self.delta_s, self.x_prop);
        let (tau, zero) = (&self.env.tau_disturbance, Lanes::splat(0.0));
        let f = [
            fx + Lanes::splat(tau[0]) + zero,
            fz + Lanes::splat(tau[2]) + zero,
            fm + Lanes::splat(tau[4]),
        ];
        let m = self.plant.m_free_inv();
        let acc_q = Lanes::splat(m[(2, 0)]) * f[0]
            + Lanes::splat(m[(2, 1)]) * f[1]
            + Lanes::splat(m[(2, 2)]) * f[2];
        let dq = Lanes::from_fn(|l| {
            self.env
                .pitch_disturbance
                .delta_q_with(at.pitch_factor, q.0[l])
        });
        let z_dot = match self.plant.options.kinematics {
            Kinematics::Paper => -u * sth,
            Kinematics::Full => -u * sth + w * cth,
        };
        LonLanes {
            x: (u * cth + w * sth).0,
            z: z_dot.0,
            theta: q.0,
            u: [0.0; L],
            w: [0.0; L],
            q: (acc_q + dq).0,
        }
    }
}
