//! Fixed-step integrators: classic RK4 and forward Euler as Butcher tableaus run by one code
//! path, so the two can differ only in their coefficients.

use crate::state::{PlantState, StateDerivative};

/// The integration method of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classic fourth-order Runge–Kutta (default).
    #[default]
    Rk4,
    /// Forward Euler (first order).
    Euler,
}

/// An explicit Butcher tableau with at most four stages.
struct Tableau {
    stages: usize,
    /// a[i][j]: weight of stage j in the input of stage i.
    a: [[f64; 4]; 4],
    b: [f64; 4],
    c: [f64; 4],
}

const RK4: Tableau = Tableau {
    stages: 4,
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

const EULER: Tableau = Tableau {
    stages: 1,
    a: [[0.0; 4]; 4],
    b: [1.0, 0.0, 0.0, 0.0],
    c: [0.0; 4],
};

impl Integrator {
    /// One step of size `h` \[s\] from `(t, x)` for the ODE ẋ = f(t, x). Actuator positions in
    /// `x` are held over the step.
    pub fn step<F>(&self, f: F, t: f64, x: &PlantState, h: f64) -> PlantState
    where
        F: Fn(f64, &PlantState) -> StateDerivative,
    {
        match self {
            Self::Rk4 => run(&RK4, f, t, x, h),
            Self::Euler => run(&EULER, f, t, x, h),
        }
    }
}

/// One step of `tab`. Inlined into each arm of [`Integrator::step`] so the tableau is a
/// constant there: the stage loops unroll and the zero coefficients drop out.
#[inline(always)]
fn run<F>(tab: &Tableau, f: F, t: f64, x: &PlantState, h: f64) -> PlantState
where
    F: Fn(f64, &PlantState) -> StateDerivative,
{
    let mut k = [StateDerivative::default(); 4];
    for i in 0..tab.stages {
        let mut incr = StateDerivative::default();
        for (j, kj) in k.iter().enumerate().take(i) {
            if tab.a[i][j] != 0.0 {
                incr = incr + *kj * tab.a[i][j];
            }
        }
        k[i] = f(t + tab.c[i] * h, &x.advanced(&incr, h));
    }
    let mut sum = StateDerivative::default();
    for (i, ki) in k.iter().enumerate().take(tab.stages) {
        sum = sum + *ki * tab.b[i];
    }
    x.advanced(&sum, h)
}
