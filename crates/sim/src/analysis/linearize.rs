//! The linear model ẋ ≈ A·δx + B·δu about a trim, by central differences of the 6-DOF plant
//! derivative (see [`full_at`]): A = ∂f/∂x, B = ∂f/∂u with x = [η; ν] (12 states) and u = [δs, δr, n], and its
//! longitudinal part (pitch/heave/depth) x = [w, q, z, θ], u = δs.

use super::trim::Trim;
use crate::vehicle::VehicleModel;
use auvdive_core::nalgebra::{DMatrix, DVector};
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::{Plant, SixDof};
use serde::Serialize;

/// The 12 states of the full model, in order.
pub const FULL_STATES: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
];
/// The inputs of the full model.
pub const FULL_INPUTS: [&str; 3] = ["delta_s", "delta_r", "n"];
/// The states of the longitudinal (pitch/heave/depth) model: indices into [`FULL_STATES`].
pub const LONGITUDINAL: [usize; 4] = [8, 10, 2, 4];
/// The input of the longitudinal model: index into [`FULL_INPUTS`].
pub const LONGITUDINAL_INPUT: usize = 0;
/// The surge speed u: index into [`FULL_STATES`].
pub const SURGE_STATE: usize = 6;
/// The propeller speed n: index into [`FULL_INPUTS`].
pub const PROPELLER_INPUT: usize = 2;

/// A linear model with named states and inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// State names.
    pub states: Vec<&'static str>,
    /// Input names.
    pub inputs: Vec<&'static str>,
    /// A = ∂ẋ/∂x.
    pub a: DMatrix<f64>,
    /// B = ∂ẋ/∂u.
    pub b: DMatrix<f64>,
}

/// One eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Eigenvalue {
    /// Real part [1/s].
    pub re: f64,
    /// Imaginary part [rad/s].
    pub im: f64,
}

impl LinearModel {
    /// The eigenvalues of A, sorted by real part, then imaginary part.
    /// (Empty when A holds a non-finite entry: the Schur iteration would not end.)
    pub fn eigenvalues(&self) -> Vec<Eigenvalue> {
        if !self.a.iter().all(|v| v.is_finite()) {
            return Vec::new();
        }
        let mut e: Vec<Eigenvalue> = self
            .a
            .complex_eigenvalues()
            .iter()
            .map(|c| Eigenvalue { re: c.re, im: c.im })
            .collect();
        e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        e
    }

    /// The submodel on `states` (indices) and `inputs` (indices): the other states held at trim.
    pub fn sub(&self, states: &[usize], inputs: &[usize]) -> Self {
        let a = DMatrix::from_fn(states.len(), states.len(), |i, j| {
            self.a[(states[i], states[j])]
        });
        let b = DMatrix::from_fn(states.len(), inputs.len(), |i, j| {
            self.b[(states[i], inputs[j])]
        });
        Self {
            states: states.iter().map(|&i| self.states[i]).collect(),
            inputs: inputs.iter().map(|&i| self.inputs[i]).collect(),
            a,
            b,
        }
    }

    /// The longitudinal (pitch/heave/depth) part of a full model.
    pub fn longitudinal(&self) -> Self {
        self.sub(&LONGITUDINAL, &[LONGITUDINAL_INPUT])
    }
}

fn pack(x: &PlantState) -> (DVector<f64>, DVector<f64>) {
    let s = DVector::from_iterator(12, x.eta.iter().chain(x.nu.iter()).copied());
    let u = DVector::from_vec(vec![
        x.actuators.delta_s,
        x.actuators.delta_r,
        x.actuators.n,
    ]);
    (s, u)
}

fn unpack(s: &DVector<f64>, u: &DVector<f64>) -> PlantState {
    let mut x = PlantState::default();
    for i in 0..6 {
        x.eta[i] = s[i];
        x.nu[i] = s[6 + i];
    }
    x.actuators.delta_s = u[0];
    x.actuators.delta_r = u[1];
    x.actuators.n = u[2];
    x
}

/// The relative step h of the differences (h_j = step·max(1, |x_j|)).
pub const DEFAULT_STEP: f64 = 5e-5;

/// ẋ = [η̇; ν̇] of the 6-DOF model of `vehicle` at the trim's environment.
pub fn derivative(
    plant: &SixDof<VehicleModel>,
    trim: &Trim,
    s: &DVector<f64>,
    u: &DVector<f64>,
) -> DVector<f64> {
    let d = plant.derivative(0.0, &unpack(s, u), &trim.environment());
    DVector::from_iterator(12, d.eta_dot.iter().chain(d.nu_dot.iter()).copied())
}

/// ∂f/∂x_j by 2·D(h/2) − D(h) of central differences D: the drag terms c·w|w| are C¹ but not
/// C² at w = 0, where a central difference errs by c·h (first order); this combination
/// cancels that and keeps the O(h²) accuracy of the smooth terms.
fn partial(
    f: &dyn Fn(&DVector<f64>) -> DVector<f64>,
    x0: &DVector<f64>,
    j: usize,
    h: f64,
) -> DVector<f64> {
    let central = |h: f64| {
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += h;
        xm[j] -= h;
        (f(&xp) - f(&xm)) / (2.0 * h)
    };
    central(0.5 * h) * 2.0 - central(h)
}

/// A, B of the full model at `trim`, by `partial` (central differences) with relative step `step`.
pub fn full_at(vehicle: &VehicleModel, trim: &Trim, step: f64) -> LinearModel {
    let plant = SixDof::new(vehicle.clone());
    let (s0, u0) = pack(&trim.state());
    let mut a = DMatrix::zeros(12, 12);
    let fs = |s: &DVector<f64>| derivative(&plant, trim, s, &u0);
    for j in 0..12 {
        a.set_column(j, &partial(&fs, &s0, j, step * s0[j].abs().max(1.0)));
    }
    let mut b = DMatrix::zeros(12, 3);
    let fu = |u: &DVector<f64>| derivative(&plant, trim, &s0, u);
    for j in 0..3 {
        b.set_column(j, &partial(&fu, &u0, j, step * u0[j].abs().max(1.0)));
    }
    LinearModel {
        states: FULL_STATES.to_vec(),
        inputs: FULL_INPUTS.to_vec(),
        a,
        b,
    }
}

/// A, B of the full model at `trim` with the default step.
pub fn full(vehicle: &VehicleModel, trim: &Trim) -> LinearModel {
    full_at(vehicle, trim, DEFAULT_STEP)
}

/// ẋ at the trim itself: zero in the rows the trim balances (ż − W aside), and the rows it
/// does not (the propeller's roll torque in ṗ, the dive rate in ż).
pub fn drift(vehicle: &VehicleModel, trim: &Trim) -> DVector<f64> {
    let (s0, u0) = pack(&trim.state());
    derivative(&SixDof::new(vehicle.clone()), trim, &s0, &u0)
}

/// A matrix as CSV: a header row `row,<column names>`, then one line per row starting with its
/// name (shortest round-trip numbers).
pub fn matrix_csv(m: &DMatrix<f64>, rows: &[&str], columns: &[&str]) -> Vec<u8> {
    let mut out = String::from("row");
    for c in columns {
        out.push(',');
        out.push_str(c);
    }
    out.push('\n');
    let mut buf = ryu::Buffer::new();
    for (i, r) in rows.iter().enumerate() {
        out.push_str(r);
        for j in 0..m.ncols() {
            out.push(',');
            out.push_str(crate::output::fmt_f64(m[(i, j)], &mut buf));
        }
        out.push('\n');
    }
    out.into_bytes()
}

/// A linear model as written to `linearization.json`: A and B as arrays of rows.
#[derive(Debug, Clone, Serialize)]
pub struct ModelReport {
    /// State names (the rows and columns of A, the rows of B).
    pub states: Vec<&'static str>,
    /// Input names (the columns of B).
    pub inputs: Vec<&'static str>,
    /// A, row by row.
    pub a: Vec<Vec<f64>>,
    /// B, row by row.
    pub b: Vec<Vec<f64>>,
    /// Eigenvalues of A.
    pub eigenvalues: Vec<Eigenvalue>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

impl From<&LinearModel> for ModelReport {
    fn from(m: &LinearModel) -> Self {
        Self {
            states: m.states.clone(),
            inputs: m.inputs.clone(),
            a: rows(&m.a),
            b: rows(&m.b),
            eigenvalues: m.eigenvalues(),
        }
    }
}
