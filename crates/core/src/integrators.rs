//! Fixed-step integrators: classic RK4 and forward Euler as Butcher tableaus run by one code
//! path, so the two can differ only in their coefficients.

use crate::state::{OdeState, PlantState, StateDerivative};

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
        self.step_at(|tt| tt, |&tt, s| f(tt, s), t, x, h)
    }

    /// [`Self::step`] for ẋ = f(a(t), x) where a(t), the part that depends on time only, is
    /// worth computing once per distinct stage time (RK4's stages 2 and 3 share theirs), and
    /// for any [`OdeState`] (a plant's own reduced state among them).
    pub fn step_at<S, A, G, F>(&self, at: G, f: F, t: f64, x: &S, h: f64) -> S
    where
        S: OdeState,
        G: Fn(f64) -> A,
        F: Fn(&A, &S) -> S::Derivative,
    {
        match self {
            Self::Rk4 => run(&RK4, at, f, t, x, h),
            Self::Euler => run(&EULER, at, f, t, x, h),
        }
    }

    /// The distinct stage times of a step from `t` \[s\] of size `h` \[s\], in stage order
    /// (RK4: t, t + h/2, t + h): where [`Self::step_at`] asks for a(t), computed by the same
    /// expression, so a table of a(t) at these times gives its bits.
    pub fn stage_times(&self, t: f64, h: f64) -> impl Iterator<Item = f64> {
        let tab = match self {
            Self::Rk4 => &RK4,
            Self::Euler => &EULER,
        };
        (0..tab.stages)
            .filter(move |&i| i == 0 || tab.c[i] != tab.c[i - 1])
            .map(move |i| stage_time(tab, i, t, h))
    }
}

/// The time of stage `i` of a step of `tab` from `t` of size `h`.
#[inline(always)]
fn stage_time(tab: &Tableau, i: usize, t: f64, h: f64) -> f64 {
    t + tab.c[i] * h
}

/// One step of `tab`. Inlined into each arm of [`Integrator::step_at`] so the tableau is a
/// constant there: the stage loops unroll, the zero coefficients drop out and a stage at
/// the time of the one before reuses its a(t).
#[inline(always)]
fn run<S, A, G, F>(tab: &Tableau, at: G, f: F, t: f64, x: &S, h: f64) -> S
where
    S: OdeState,
    G: Fn(f64) -> A,
    F: Fn(&A, &S) -> S::Derivative,
{
    let mut k = [S::Derivative::default(); 4];
    let mut a_t = at(stage_time(tab, 0, t, h));
    for i in 0..tab.stages {
        let mut incr = S::Derivative::default();
        for (j, kj) in k.iter().enumerate().take(i) {
            if tab.a[i][j] != 0.0 {
                incr = incr + *kj * tab.a[i][j];
            }
        }
        if i > 0 && tab.c[i] != tab.c[i - 1] {
            a_t = at(stage_time(tab, i, t, h));
        }
        k[i] = f(&a_t, &x.advanced(&incr, h));
    }
    let mut sum = S::Derivative::default();
    for (i, ki) in k.iter().enumerate().take(tab.stages) {
        sum = sum + *ki * tab.b[i];
    }
    x.advanced(&sum, h)
}
