//! Model exchange (the vehicle): time, the 12 continuous states and their derivatives.

use super::*;

impl Instance {
    /// The number of continuous states (model exchange).
    pub fn continuous_states(&self) -> usize {
        if self.model_exchange { 12 } else { 0 }
    }

    /// fmi3SetTime.
    pub fn set_time(&mut self, t: f64) -> Result<(), Refusal> {
        if !t.is_finite() {
            return Err(format!("fmi3SetTime({t}): must be finite"));
        }
        self.time = t;
        Ok(())
    }

    /// fmi3GetContinuousStates: [η, ν].
    pub fn get_states(&self, out: &mut [f64]) -> Result<(), Refusal> {
        let x = self.plant_state();
        self.check_states(out.len())?;
        for (k, o) in out.iter_mut().enumerate() {
            *o = if k < 6 { x.eta[k] } else { x.nu[k - 6] };
        }
        Ok(())
    }

    /// fmi3SetContinuousStates.
    pub fn set_states(&mut self, values: &[f64]) -> Result<(), Refusal> {
        self.check_states(values.len())?;
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("fmi3SetContinuousStates: {v} is not finite"));
        }
        let Engine::Vehicle(x) = &mut self.engine else {
            return Err("fmi3SetContinuousStates before initialisation".into());
        };
        for (k, v) in values.iter().enumerate() {
            if k < 6 {
                x.eta[k] = *v;
            } else {
                x.nu[k - 6] = *v;
            }
        }
        Ok(())
    }

    /// fmi3GetContinuousStateDerivatives.
    pub fn get_derivatives(&self, out: &mut [f64]) -> Result<(), Refusal> {
        self.check_states(out.len())?;
        let d = self.derivative(&self.plant_state());
        for (k, o) in out.iter_mut().enumerate() {
            *o = if k < 6 { d.eta_dot[k] } else { d.nu_dot[k - 6] };
        }
        if let Some(k) = out.iter().position(|v| !v.is_finite()) {
            return Err(format!("the derivative of state {k} is not finite"));
        }
        Ok(())
    }

    fn check_states(&self, n: usize) -> Result<(), Refusal> {
        if !self.model_exchange || n != 12 {
            return Err(format!(
                "{n} continuous states asked; this instance has {}",
                self.continuous_states()
            ));
        }
        Ok(())
    }
}
