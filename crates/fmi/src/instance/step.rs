//! Co-simulation steps of each kind, and the saved states of fmi3GetFMUState.

use super::*;

/// How many steps of `h` make `step`, or a refusal.
fn steps_in(step: f64, h: f64, what: &str) -> Result<u64, Refusal> {
    let n = (step / h).round();
    if !(step.is_finite() && n >= 1.0 && (n * h - step).abs() <= 1e-9 * step.max(h)) {
        return Err(format!(
            "fmi3DoStep: communicationStepSize = {step} s must be a whole multiple of the \
             {what} {h} s"
        ));
    }
    Ok(n as u64)
}

impl Instance {
    /// fmi3DoStep from `t` over `step`.
    pub fn do_step(&mut self, t: f64, step: f64) -> Result<StepResult, Refusal> {
        if self.mode != Mode::Running || self.model_exchange {
            return Err(format!("fmi3DoStep in mode {:?}", self.mode));
        }
        if (t - self.time).abs() > 1e-9 * t.abs().max(1.0) {
            return Err(format!(
                "fmi3DoStep at currentCommunicationPoint = {t} s, but the FMU is at {} s",
                self.time
            ));
        }
        let st = &self.scenario.settings;
        let (ts, h) = (st.ts, st.h);
        let mut result = StepResult::default();
        match &mut self.engine {
            Engine::Controller(e) => {
                let n = steps_in(step, ts, "controller period")?;
                for j in 0..n {
                    let tj = t + j as f64 * ts;
                    let mut m = self.inputs.m;
                    m.t = tj;
                    // The fins as commanded: the supervisor's fin watch, were it on, would
                    // see these (a controller FMU carries no fallbacks).
                    let x = PlantState {
                        eta: m.eta,
                        nu: m.nu,
                        actuators: *e.control.command(),
                    };
                    let reference = self.inputs.reference;
                    if let Some(bad) = e.control.update(tj, m, &x, &reference, ts, &mut e.events) {
                        result.terminate = true;
                        result.message = Some(format!(
                            "at t = {tj} s the controller's {bad} is not finite: the run is over"
                        ));
                        break;
                    }
                }
            }
            Engine::Vehicle(x) => {
                let n = steps_in(step, h, "plant step h")?;
                let mut s = self.scenario.clone();
                s.environment.current_ned = self.inputs.current;
                for j in 0..n {
                    *x = step_plant(&s, x, &self.inputs.command, t + j as f64 * h);
                }
                if let Some(bad) = (0..6).find(|&k| !x.eta[k].is_finite() || !x.nu[k].is_finite()) {
                    result.terminate = true;
                    result.message = Some(format!("the vehicle's state {bad} is not finite"));
                }
            }
            Engine::ClosedLoop(c) => {
                let n = steps_in(step, h, "plant step h")?;
                c.with_dependent_mut(|_, run| {
                    for _ in 0..n {
                        if run.outcome().is_some() {
                            break;
                        }
                        run.advance();
                        run.visit(&mut NoObserver);
                    }
                    if let Some(o) = run.outcome() {
                        result.terminate = true;
                        result.message = Some(format!("the run ended: {}", o.describe()));
                    }
                });
            }
            Engine::None => return Err("fmi3DoStep before initialisation".into()),
        }
        self.time = t + step;
        Ok(result)
    }

    /// fmi3GetFMUState.
    pub fn save(&self) -> Result<Saved, Refusal> {
        let engine = match &self.engine {
            Engine::None => SavedEngine::None,
            Engine::Controller(e) => SavedEngine::Controller(e.clone()),
            Engine::Vehicle(x) => SavedEngine::Vehicle(*x),
            Engine::ClosedLoop(_) => {
                return Err("the closed-loop FMU cannot save its state".into());
            }
        };
        Ok(Saved {
            time: self.time,
            inputs: self.inputs,
            engine,
        })
    }

    /// fmi3SetFMUState.
    pub fn restore(&mut self, saved: &Saved) -> Result<(), Refusal> {
        self.engine = match &saved.engine {
            SavedEngine::None => Engine::None,
            SavedEngine::Controller(e) => Engine::Controller(e.clone()),
            SavedEngine::Vehicle(x) => Engine::Vehicle(*x),
        };
        self.mode = match self.engine {
            Engine::None => Mode::Instantiated,
            _ => Mode::Running,
        };
        self.time = saved.time;
        self.inputs = saved.inputs;
        Ok(())
    }
}
