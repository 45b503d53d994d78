//! The speed channel: a propeller loop that holds the speed through water u_r at a demand u_d
//! beside any depth controller, so a vehicle that climbs or dives against a buoyancy error
//! keeps the speed its fins need instead of slowing until they lose their authority.
//!
//! The law is a PI on the speed error e = u_d − u_r about the trim rpm n₀ (the propeller speed
//! of steady level flight at u_d):
//!
//! n = sat(n₀ + k_p·e + k_i·∫e, n_max),
//!
//! with the gains placed on the vehicle's linearised surge dynamics δu̇ = a·δu + b·δn (a < 0
//! the drag's damping, b > 0 the propeller's authority, both from the simulator's model):
//! the closed loop s² + (b·k_p − a)·s + b·k_i has its two poles at −ζ·ω ± ω·√(ζ² − 1), so
//! k_i = ω²/b and k_p = (2ζω + a)/b (0 where the drag alone damps enough). The integral stops
//! while the propeller is at its limit in the direction the error pushes (conditional
//! integration), so a demand beyond the propeller does not wind it up.

use crate::math::sat;
use crate::vehicles::ParamError;

/// The vehicle's surge dynamics at the design point, taken from the vehicle by the simulator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurgeModel {
    /// Trim propeller speed n₀ of steady level flight at u_d \[rpm\].
    pub n_trim: f64,
    /// ∂u̇/∂u at the trim [1/s] (negative: drag damps the surge).
    pub a: f64,
    /// ∂u̇/∂n at the trim [m/s² per rpm] (positive: more rpm, more thrust).
    pub b: f64,
    /// Propeller limit n_max \[rpm\].
    pub n_max: f64,
}

impl SurgeModel {
    /// Check the model finite, the propeller effective and the trim within its limit.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::finite("a", self.a)?;
        ParamError::positive("b", self.b)?;
        ParamError::positive("n_max", self.n_max)?;
        ParamError::finite("n_trim", self.n_trim)?;
        if self.n_trim.abs() > self.n_max {
            return Err(ParamError {
                name: "n_trim",
                value: self.n_trim,
                requirement: "within the propeller limit n_max (the demanded speed needs more rpm \
                              than the propeller has)",
            });
        }
        Ok(())
    }
}

/// Gains of the speed PI, as the closed loop's poles.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SpeedPiGains {
    /// Closed-loop natural frequency ω [rad/s]. Default 0.3 (REMUS 100's surge time constant
    /// is about 6 s at 1.5 m/s: ω = 0.3 settles a speed error in about 15 s, and follows the
    /// thrust the paper trajectory's climbs and dives cost at +10 N within the propeller's
    /// limit; a 0.5 m/s step in the demand still drives it to the limit at first).
    pub bandwidth: f64,
    /// Closed-loop damping ratio ζ [-]. Default 1.
    pub zeta: f64,
}

impl Default for SpeedPiGains {
    fn default() -> Self {
        Self {
            bandwidth: 0.3,
            zeta: 1.0,
        }
    }
}

impl SpeedPiGains {
    /// Check ω in (0, 10] rad/s and ζ in (0, 10].
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [("bandwidth", self.bandwidth), ("zeta", self.zeta)] {
            ParamError::positive(name, v)?;
            if v > 10.0 {
                return Err(ParamError {
                    name,
                    value: v,
                    requirement: "at most 10 (a faster loop than the surge itself only swings \
                                  the propeller)",
                });
            }
        }
        Ok(())
    }
}

/// What the speed law reports each update.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeedDiagnostics {
    /// Speed demand u_d \[m/s\].
    pub u_d: f64,
    /// Speed error e = u_d − u_r \[m/s\].
    pub speed_error: f64,
    /// Integral term k_i·∫e \[rpm\].
    pub n_integral: f64,
}

impl SpeedDiagnostics {
    /// Column names, in the order of [`Self::values`].
    pub const NAMES: [&'static str; 3] = ["u_d", "speed_error", "n_integral"];

    /// The values, named by [`Self::NAMES`].
    pub fn values(&self) -> [f64; 3] {
        [self.u_d, self.speed_error, self.n_integral]
    }
}

/// The speed PI of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedController {
    u_d: f64,
    model: SurgeModel,
    /// k_p [rpm per m/s].
    k_p: f64,
    /// k_i [rpm per m].
    k_i: f64,
    /// ∫e [m].
    integral: f64,
    /// The last command \[rpm\], held over a bad update.
    n: f64,
    /// The speed error e of the last update \[m/s\].
    e: f64,
}

impl SpeedController {
    /// The law holding `u_d` \[m/s\] (> 0) on `model` with the poles of `gains`; it starts at
    /// the trim rpm.
    pub fn new(u_d: f64, gains: SpeedPiGains, model: SurgeModel) -> Result<Self, ParamError> {
        ParamError::positive("u_d", u_d)?;
        gains.validate()?;
        model.validate()?;
        let w = gains.bandwidth;
        let k_p = (2.0 * gains.zeta * w + model.a) / model.b;
        Ok(Self {
            u_d,
            model,
            k_p: if k_p > 0.0 { k_p } else { 0.0 },
            k_i: w * w / model.b,
            integral: 0.0,
            n: model.n_trim,
            e: 0.0,
        })
    }

    /// The speed demand u_d \[m/s\].
    pub fn u_d(&self) -> f64 {
        self.u_d
    }

    /// (k_p [rpm per m/s], k_i [rpm per m]).
    pub fn gains(&self) -> (f64, f64) {
        (self.k_p, self.k_i)
    }

    /// The propeller command \[rpm\] for the measured speed through water `u_r` \[m/s\] after
    /// `dt` \[s\]; a non-finite `u_r` or a `dt` outside the controllers' band holds the last
    /// command.
    pub fn step(&mut self, u_r: f64, dt: f64) -> f64 {
        if !(u_r.is_finite() && super::dt_in_band(dt)) {
            return self.n;
        }
        let e = self.u_d - u_r;
        let m = &self.model;
        let integral = self.integral + e * dt;
        let unsat = m.n_trim + self.k_p * e + self.k_i * integral;
        // b > 0: a positive error asks for more rpm, so past +n_max it must not integrate on.
        let winding = unsat.abs() > m.n_max && unsat * e > 0.0;
        if !winding {
            self.integral = integral;
        }
        self.n = sat(m.n_trim + self.k_p * e + self.k_i * self.integral, m.n_max);
        self.e = e;
        self.n
    }

    /// The diagnostics of the last update.
    pub fn diagnostics(&self) -> SpeedDiagnostics {
        SpeedDiagnostics {
            u_d: self.u_d,
            speed_error: self.e,
            n_integral: self.k_i * self.integral,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// REMUS 100 (Prestero, rpm propeller) near 1.5 m/s: m − X_u̇ ≈ 31.4 kg, X_u|u| = −1.62 kg/m,
    /// c_t = 1.7156e-6 N/rpm², n₀ = 1.5·√(1.62/c_t) ≈ 1458 rpm.
    fn remus() -> SurgeModel {
        let (mass, x_uu, c_t, u) = (31.4, -1.62, 1.7156e-6, 1.5);
        let n_trim = u * libm::sqrt(-x_uu / c_t);
        SurgeModel {
            n_trim,
            a: 2.0 * x_uu * u / mass,
            b: 2.0 * c_t * n_trim / mass,
            n_max: 2400.0,
        }
    }

    /// u̇ of the nonlinear surge model the gains were placed on, plus a constant force `f` \[N\].
    fn surge(u: f64, n: f64, f: f64) -> f64 {
        (-1.62 * u * u.abs() + 1.7156e-6 * n * n.abs() + f) / 31.4
    }

    fn fly(c: &mut SpeedController, u0: f64, f: f64, seconds: f64) -> (f64, f64) {
        let (dt, mut u, mut n_max_seen) = (0.01, u0, 0.0f64);
        for _ in 0..(seconds / dt) as usize {
            let n = c.step(u, dt);
            n_max_seen = n_max_seen.max(n.abs());
            u += dt * surge(u, n, f);
        }
        (u, n_max_seen)
    }

    #[test]
    fn holds_the_demand_against_a_constant_force_and_the_poles_are_where_placed() {
        let mut c = SpeedController::new(1.5, SpeedPiGains::default(), remus()).unwrap();
        // A 3 N pull (a climb against 5 N of buoyancy error at 35° costs about that).
        let (u, _) = fly(&mut c, 1.2, -3.0, 120.0);
        assert!((u - 1.5).abs() < 1e-3, "u = {u}");
        // The closed loop's characteristic polynomial is s² + 2ζω s + ω².
        let m = remus();
        let (k_p, k_i) = c.gains();
        assert!((m.b * k_p - m.a - 2.0 * 0.3).abs() < 1e-12);
        assert!((m.b * k_i - 0.09).abs() < 1e-12);
    }

    #[test]
    fn a_demand_beyond_the_propeller_saturates_without_winding_up() {
        let mut m = remus();
        m.n_max = 1500.0;
        let mut c = SpeedController::new(1.5, SpeedPiGains::default(), m).unwrap();
        // 20 N of drag: 1500 rpm cannot make 1.5 m/s.
        let (u, n_seen) = fly(&mut c, 1.5, -20.0, 200.0);
        assert!(n_seen <= 1500.0 && u < 1.4, "u = {u}");
        // Once the drag goes the speed returns to its demand within the time the loop's poles
        // give, not after unwinding 200 s of integral.
        let (u, _) = fly(&mut c, u, 0.0, 60.0);
        assert!((u - 1.5).abs() < 5e-3, "u = {u}");
    }

    #[test]
    fn bad_inputs_hold_the_last_command_and_bad_designs_are_refused() {
        let mut c = SpeedController::new(1.5, SpeedPiGains::default(), remus()).unwrap();
        let n = c.step(1.4, 0.01);
        assert_eq!(c.step(f64::NAN, 0.01), n);
        assert_eq!(c.step(1.3, 0.0), n);
        assert!(c.step(1.3, 0.01) > n);
        let mut m = remus();
        m.n_trim = 3000.0;
        assert_eq!(
            SpeedController::new(1.5, SpeedPiGains::default(), m)
                .unwrap_err()
                .name,
            "n_trim"
        );
        let g = SpeedPiGains {
            bandwidth: 0.0,
            ..SpeedPiGains::default()
        };
        assert_eq!(
            SpeedController::new(1.5, g, remus()).unwrap_err().name,
            "bandwidth"
        );
        assert_eq!(
            SpeedController::new(-1.0, SpeedPiGains::default(), remus())
                .unwrap_err()
                .name,
            "u_d"
        );
    }
}
