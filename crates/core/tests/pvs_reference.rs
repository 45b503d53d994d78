//! Round-off match of the Fossen (PythonVehicleSimulator) REMUS 100 and its depth/heading
//! autopilot against the peer's own full-precision runs, shipped compressed in
//! `tests/reference_data/` (its README says how they were made).
//!
//! Invariants checked:
//! * one `dynamics()` step at 1000 random states (half in a current): ν̇ and the stepped ν,
//!   actuator state within 1e-9 relative;
//! * the open-loop step run and the closed-loop autopilot run, 10001 rows each, every state,
//!   command and actuator column (and the autopilot's internal states) within 1e-6 absolute
//!   at every row, with the loop in the peer's order (ν by Euler, then η with the new ν);
//! * the same model as a continuous `RigidBodyModel` in our RK4 `SixDof` plant stays near the
//!   peer's Euler run over the first 20 s (a sanity check, not round-off).

use auvdive_core::controllers::{
    Controller, Measurement, PvsAutopilot, PvsAutopilotGains, Reference,
};
use auvdive_core::environment::Environment;
use auvdive_core::integrators::Integrator;
use auvdive_core::math::deg2rad;
use auvdive_core::state::{Actuators, PlantState};
use auvdive_core::vehicles::{Fossen, FossenCurrent, FossenParams, Plant, RigidBodyModel, SixDof};
use nalgebra::{Vector3, Vector6};

mod reference_data;

const H: f64 = 0.02;
const N_STEPS: usize = 10_000;

/// Absolute tolerance on every trajectory column (README: a faithful port matches to ≈1e-9).
const TRAJ_TOL: f64 = 1e-6;
/// Relative tolerance on the one-step derivative file.
const DERIV_TOL: f64 = 1e-9;

const STATE_COLUMNS: [&str; 18] = [
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "delta_r_cmd",
    "delta_s_cmd",
    "n_cmd",
    "delta_r",
    "delta_s",
    "n",
];

struct Table {
    name: String,
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    /// The reference file `file`.
    fn load(file: &str) -> Option<Self> {
        let (text, path) = reference_data::read(file);
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_else(|| panic!("{path} is empty"))
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows: Vec<Vec<f64>> = lines
            .filter(|l| !l.trim().is_empty())
            .enumerate()
            .map(|(i, l)| {
                let row: Vec<f64> = l
                    .split(',')
                    .map(|s| {
                        s.trim()
                            .parse::<f64>()
                            .unwrap_or_else(|e| panic!("{path} row {i}: {s:?}: {e}"))
                    })
                    .collect();
                assert_eq!(row.len(), header.len(), "{path} row {i}: column count");
                row
            })
            .collect();
        Some(Self {
            name: file.to_string(),
            header,
            rows,
        })
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{}: no column {name}", self.name))
    }

    fn get(&self, row: usize, name: &str) -> f64 {
        self.rows[row][self.col(name)]
    }
}

/// Worst difference per column, reported and then asserted.
struct Worst {
    what: &'static str,
    names: Vec<String>,
    worst: Vec<(f64, usize, f64, f64)>,
}

impl Worst {
    fn new(what: &'static str, names: &[&str]) -> Self {
        Self {
            what,
            names: names.iter().map(|s| s.to_string()).collect(),
            worst: vec![(0.0, 0, 0.0, 0.0); names.len()],
        }
    }

    fn abs(&mut self, k: usize, row: usize, ours: f64, theirs: f64) {
        let d = (ours - theirs).abs();
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > self.worst[k].0 {
            self.worst[k] = (d, row, ours, theirs);
        }
    }

    fn rel(&mut self, k: usize, row: usize, ours: f64, theirs: f64) {
        let d = (ours - theirs).abs();
        let d = if theirs == 0.0 { d } else { d / theirs.abs() };
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > self.worst[k].0 {
            self.worst[k] = (d, row, ours, theirs);
        }
    }

    fn report_and_check(&self, tol: f64) {
        println!(
            "{}: worst difference per column (tolerance {tol:e})",
            self.what
        );
        let mut bad = Vec::new();
        for (name, (d, row, ours, theirs)) in self.names.iter().zip(&self.worst) {
            println!("  {name:>14}: {d:10.3e}  (row {row}: ours {ours:.17e}, peer {theirs:.17e})");
            if d.is_nan() || *d > tol {
                bad.push(name.clone());
            }
        }
        assert!(
            bad.is_empty(),
            "{}: columns over {tol:e}: {bad:?}",
            self.what
        );
    }
}

#[derive(serde::Deserialize)]
struct VehicleFile {
    name: String,
    model: String,
    parameters: FossenParams,
}

fn vehicle_file() -> VehicleFile {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/remus100-fossen.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    toml::from_str(&text).unwrap()
}

/// The peer's REMUS 100 from `vehicles/remus100-fossen.toml`.
fn remus() -> Fossen {
    Fossen::new(vehicle_file().parameters).unwrap()
}

/// PVS `remus100.stepInput(t)` (strict `t > 100`, `t > 50`): [δr, δs, n].
fn step_input(t: f64) -> [f64; 3] {
    let d2r = std::f64::consts::PI / 180.0;
    let delta_r = if t > 100.0 { 0.0 } else { 5.0 * d2r };
    let delta_s = if t > 50.0 { 0.0 } else { -5.0 * d2r };
    [delta_r, delta_s, 1525.0]
}

fn vec6(t: &Table, row: usize, names: [&str; 6]) -> Vector6<f64> {
    Vector6::from_fn(|i, _| t.get(row, names[i]))
}

fn arr3(t: &Table, row: usize, names: [&str; 3]) -> [f64; 3] {
    [
        t.get(row, names[0]),
        t.get(row, names[1]),
        t.get(row, names[2]),
    ]
}

#[test]
fn vehicle_file_is_the_peers_remus100() {
    let f = vehicle_file();
    assert_eq!(f.name, "remus100-fossen");
    assert_eq!(f.model, "fossen");
    assert_eq!(f.parameters, FossenParams::remus100());
}

/// (a) One `dynamics()` step at 1000 seeded random states.
#[test]
fn one_step_derivatives_match_peer() {
    let Some(t) = Table::load("pvs_remus100_derivs.csv") else {
        return;
    };
    assert_eq!(t.rows.len(), 1000, "{}", t.name);
    let v = remus();
    let plant = SixDof::new(v.clone());
    let nu_names = ["u", "v", "w", "p", "q", "r"];
    let eta_names = ["x", "y", "z", "phi", "theta", "psi"];
    let dot_names = ["u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot"];
    let next_names = [
        "u_next",
        "v_next",
        "w_next",
        "p_next",
        "q_next",
        "r_next",
        "delta_r_next",
        "delta_s_next",
        "n_next",
    ];
    let mut peer_dot = Worst::new(
        "derivs: peer-mode ν̇ (Fossen::peer_nu_dot), relative",
        &dot_names,
    );
    let mut incr = Worst::new(
        "derivs: peer-step increment (ν_next − ν)/h vs ν̇, relative",
        &dot_names,
    );
    let mut next = Worst::new(
        "derivs: peer_step ν_next, actuator_next, relative",
        &next_names,
    );
    let mut cont = Worst::new(
        "derivs: continuous SixDof<Fossen> ν̇, rows without current, relative",
        &dot_names,
    );
    let mut cont_c = Worst::new(
        "derivs: M⁻¹·generalized_force(ν_r peer) + Dν_c peer, rows without current, relative",
        &dot_names,
    );
    let mut with_current = [0.0f64; 6];
    let mut n_current = 0;
    for i in 0..t.rows.len() {
        let eta = vec6(&t, i, eta_names);
        let nu = vec6(&t, i, nu_names);
        let u_actual = arr3(&t, i, ["delta_r", "delta_s", "n"]);
        let u_control = arr3(&t, i, ["delta_r_cmd", "delta_s_cmd", "n_cmd"]);
        let current = FossenCurrent {
            speed: t.get(i, "V_c"),
            direction: t.get(i, "beta_c_rad"),
        };
        let file_dot = vec6(&t, i, dot_names);

        let nu_dot = v.peer_nu_dot(&eta, &nu, &u_actual, &current);
        let (_, nu_next, act_next) = v.peer_step(&eta, &nu, &u_actual, &u_control, &current, H);
        for k in 0..6 {
            peer_dot.rel(k, i, nu_dot[k], file_dot[k]);
            incr.rel(k, i, (nu_next[k] - nu[k]) / H, file_dot[k]);
            next.rel(k, i, nu_next[k], t.get(i, next_names[k]));
        }
        for k in 0..3 {
            next.rel(6 + k, i, act_next[k], t.get(i, next_names[6 + k]));
        }

        let x = PlantState {
            eta,
            nu,
            actuators: Actuators {
                delta_s: u_actual[1],
                delta_r: u_actual[0],
                n: u_actual[2],
            },
        };
        let env = Environment {
            current_ned: current.ned(),
            ..Environment::default()
        };
        let d = plant.derivative(0.0, &x, &env);
        let (nu_c, dnu_c) = v.peer_current(&eta, &nu, &current);
        let f = v.generalized_force(
            &auvdive_core::math::EulerTrig::of(&eta),
            &(nu - nu_c),
            &x.actuators,
        );
        let via_force = v.mass_matrix_inv() * f + dnu_c;
        if current.speed == 0.0 {
            for k in 0..6 {
                cont.rel(k, i, d.nu_dot[k], file_dot[k]);
                cont_c.rel(k, i, via_force[k], file_dot[k]);
            }
        } else {
            n_current += 1;
            for (k, w) in with_current.iter_mut().enumerate() {
                *w = w.max((d.nu_dot[k] - file_dot[k]).abs());
            }
        }
    }
    peer_dot.report_and_check(DERIV_TOL);
    incr.report_and_check(DERIV_TOL);
    next.report_and_check(DERIV_TOL);
    cont.report_and_check(DERIV_TOL);
    cont_c.report_and_check(DERIV_TOL);
    assert_eq!(n_current, 500);
    println!(
        "derivs: continuous SixDof ν̇ on the {n_current} rows with current (full rotation of the \
         current, −ω×v_c, V_a from U_r; not the peer's convention, not asserted): max |Δν̇| = \
         {:?}",
        with_current.map(|x| format!("{x:.3e}"))
    );
}

/// Run the peer's loop (ν by forward Euler, then η with the updated ν) and compare every row.
fn run_trajectory(file: &str, mut autopilot: Option<&mut PvsAutopilot>) {
    let Some(t) = Table::load(file) else {
        return;
    };
    assert_eq!(t.rows.len(), N_STEPS + 1, "{}", t.name);
    let v = remus();
    let current = FossenCurrent::default();
    let reference = Reference {
        z_d: [30.0, 0.0, 0.0, 0.0],
        psi_d: deg2rad(0.0),
        r_d: [0.0; 2],
        n_d: 1525.0,
    };
    let extra = [
        "z_d",
        "theta_d",
        "z_int",
        "theta_int",
        "psi_d",
        "r_d",
        "a_d",
        "e_psi_int",
    ];
    let mut names: Vec<&str> = STATE_COLUMNS.to_vec();
    if autopilot.is_some() {
        names.extend_from_slice(&extra);
    }
    let mut worst = Worst::new(
        if autopilot.is_some() {
            "depth_vert (PvsAutopilot + peer_step), absolute"
        } else {
            "step (stepInput + peer_step), absolute"
        },
        &names,
    );
    let cols: Vec<usize> = names.iter().map(|n| t.col(n)).collect();
    let t_col = t.col("t");

    let mut eta = Vector6::<f64>::zeros();
    let mut nu = Vector6::<f64>::zeros();
    let mut u_actual = [0.0f64; 3];
    for i in 0..=N_STEPS {
        let time = i as f64 * H;
        assert_eq!(time, t.rows[i][t_col], "{} row {i}: t", t.name);
        let mut diag = [0.0f64; 8];
        let u_control = match autopilot.as_deref_mut() {
            Some(ap) => {
                let out = ap.step(&Measurement::still_water(time, eta, nu), &reference, H);
                let d = out.diagnostics;
                diag = [
                    d.z_d,
                    d.theta_d,
                    d.z_int,
                    d.theta_int,
                    d.psi_d,
                    d.r_d,
                    d.a_d,
                    d.e_psi_int,
                ];
                [out.command.delta_r, out.command.delta_s, out.command.n]
            }
            None => step_input(time),
        };
        let ours: Vec<f64> = eta
            .iter()
            .chain(nu.iter())
            .chain(u_control.iter())
            .chain(u_actual.iter())
            .copied()
            .chain(diag.iter().copied().take(names.len() - STATE_COLUMNS.len()))
            .collect();
        for (k, (&c, o)) in cols.iter().zip(&ours).enumerate() {
            worst.abs(k, i, *o, t.rows[i][c]);
        }
        (eta, nu, u_actual) = v.peer_step(&eta, &nu, &u_actual, &u_control, &current, H);
    }
    worst.report_and_check(TRAJ_TOL);
}

/// (b) `stepInput`, 200 s open loop from rest.
#[test]
fn step_input_run_matches_peer() {
    run_trajectory("pvs_remus100_step.csv", None);
}

/// (c) `depthHeadingAutopilot`, z_ref = 30 m, ψ_ref = 0, 1525 rpm, 200 s from rest.
#[test]
fn depth_heading_autopilot_run_matches_peer() {
    let mut ap = PvsAutopilot::new(PvsAutopilotGains::default()).unwrap();
    run_trajectory("pvs_remus100_depth_vert.csv", Some(&mut ap));
}

/// The continuous model in our RK4 plant (h = 0.01, exact actuator lags) stays close to the
/// peer's forward-Euler step run over the first 20 s: same physics, different integrator.
#[test]
fn continuous_model_with_rk4_tracks_peer_step_run() {
    let Some(t) = Table::load("pvs_remus100_step.csv") else {
        return;
    };
    let plant = SixDof::new(remus());
    let env = Environment {
        current_ned: Vector3::zeros(),
        ..Environment::default()
    };
    let h = 0.01;
    let mut x = PlantState::default();
    // Loose bounds per column: position [m], angles [rad], velocities [m/s, rad/s].
    let bounds = [
        ("x", 0.3),
        ("z", 0.3),
        ("theta", 0.01),
        ("psi", 0.02),
        ("u", 0.02),
        ("w", 0.01),
        ("q", 0.01),
        ("r", 0.005),
    ];
    let names: Vec<&str> = bounds.iter().map(|b| b.0).collect();
    let mut worst = Worst::new(
        "RK4 SixDof<Fossen> (h = 0.01) vs peer Euler, first 20 s, absolute",
        &names,
    );
    let state_index = |n: &str| match n {
        "x" => 0,
        "z" => 2,
        "theta" => 4,
        "psi" => 5,
        "u" => 6,
        "w" => 8,
        "q" => 10,
        "r" => 11,
        _ => unreachable!(),
    };
    for k in 0..=2000usize {
        let time = k as f64 * h;
        if k % 2 == 0 {
            let row = k / 2;
            for (j, n) in names.iter().enumerate() {
                let i = state_index(n);
                let ours = if i < 6 { x.eta[i] } else { x.nu[i - 6] };
                worst.abs(j, row, ours, t.get(row, n));
            }
        }
        let [delta_r, delta_s, n] = step_input(time);
        let cmd = Actuators {
            delta_s,
            delta_r,
            n,
        };
        x.actuators = plant.actuators().step(&x.actuators, &cmd, h);
        x = Integrator::Rk4.step(|t, s| plant.derivative(t, s, &env), time, &x, h);
    }
    println!("{}: worst difference per column", worst.what);
    let mut bad = Vec::new();
    for ((name, tol), (d, row, ours, theirs)) in bounds.iter().zip(&worst.worst) {
        println!(
            "  {name:>6}: {d:10.3e} (bound {tol}) at row {row}: ours {ours:.6}, peer {theirs:.6}"
        );
        if d.is_nan() || *d > *tol {
            bad.push(*name);
        }
    }
    assert!(bad.is_empty(), "RK4 run leaves the loose bounds in {bad:?}");
}

/// Negative control: the derivative check is sharp enough to see a 1e-6 relative change of a
/// single constant (the yaw damping time constant).
#[test]
fn derivative_check_detects_a_perturbed_model() {
    let Some(t) = Table::load("pvs_remus100_derivs.csv") else {
        return;
    };
    let mut p = vehicle_file().parameters;
    p.t_yaw *= 1.0 + 1e-6;
    let v = Fossen::new(p).unwrap();
    let mut worst = 0.0f64;
    for i in 0..t.rows.len() {
        let eta = vec6(&t, i, ["x", "y", "z", "phi", "theta", "psi"]);
        let nu = vec6(&t, i, ["u", "v", "w", "p", "q", "r"]);
        let u_actual = arr3(&t, i, ["delta_r", "delta_s", "n"]);
        let current = FossenCurrent {
            speed: t.get(i, "V_c"),
            direction: t.get(i, "beta_c_rad"),
        };
        let d = v.peer_nu_dot(&eta, &nu, &u_actual, &current);
        let r = t.get(i, "r_dot");
        worst = worst.max((d[5] - r).abs() / r.abs());
    }
    println!("perturbed T_yaw: worst relative r_dot difference {worst:.3e}");
    assert!(worst > DERIV_TOL, "a perturbed model passed: {worst:e}");
}
