//! An open-loop actuator schedule: piecewise-constant commands in time.

use super::{ControlOutput, Controller, Health, Measurement, NoDiagnostics, Reference};
use crate::state::Actuators;

/// Most segments an open-loop schedule may hold (fixed, so the schedule needs no allocation).
pub const OPEN_LOOP_MAX_SEGMENTS: usize = 32;

/// From `t_start` on (until the next segment), command `command`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpenLoopSegment {
    /// Start time \[s\].
    pub t_start: f64,
    /// Command held from `t_start`.
    pub command: Actuators,
}

/// Plays a schedule of commands; before the first segment it commands all zeros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenLoop {
    segments: [OpenLoopSegment; OPEN_LOOP_MAX_SEGMENTS],
    len: usize,
    last: ControlOutput<NoDiagnostics>,
}

impl OpenLoop {
    /// Build from segments sorted by start time (checked by the scenario loader); extra
    /// segments beyond [`OPEN_LOOP_MAX_SEGMENTS`] are refused with `None`.
    pub fn new(segments: &[OpenLoopSegment]) -> Option<Self> {
        if segments.len() > OPEN_LOOP_MAX_SEGMENTS
            || segments.windows(2).any(|w| w[1].t_start <= w[0].t_start)
            || segments
                .iter()
                .any(|s| !s.t_start.is_finite() || !s.command.is_finite())
        {
            return None;
        }
        let mut s = [OpenLoopSegment::default(); OPEN_LOOP_MAX_SEGMENTS];
        s[..segments.len()].copy_from_slice(segments);
        Some(Self {
            segments: s,
            len: segments.len(),
            last: ControlOutput::default(),
        })
    }
}

impl Controller for OpenLoop {
    type Diagnostics = NoDiagnostics;

    /// The schedule needs the time only: a frame is refused for a bad dt or time, whatever
    /// the rest of the measurement and the reference hold.
    fn step(&mut self, m: &Measurement, r: &Reference, dt: f64) -> ControlOutput<NoDiagnostics> {
        // The schedule plays by time, not dt, but a bad dt is reported like every controller's.
        if !super::dt_in_band(dt) {
            self.last.held(Health::HeldBadDt)
        } else if !m.t.is_finite() {
            self.last.held(Health::HeldBadInput)
        } else {
            self.step_checked(m, r, dt)
        }
    }

    fn step_checked(
        &mut self,
        m: &Measurement,
        _r: &Reference,
        _dt: f64,
    ) -> ControlOutput<NoDiagnostics> {
        let mut command = Actuators::default();
        for s in &self.segments[..self.len] {
            if m.t >= s.t_start {
                command = s.command;
            }
        }
        self.last = ControlOutput {
            command,
            diagnostics: NoDiagnostics,
            health: Health::Ok,
        };
        self.last
    }

    fn last_output(&self) -> &ControlOutput<NoDiagnostics> {
        &self.last
    }

    fn reset(&mut self) {
        self.last = ControlOutput::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t: f64) -> Measurement {
        Measurement {
            t,
            ..Measurement::default()
        }
    }

    #[test]
    fn plays_the_schedule_and_holds_on_a_non_finite_time() {
        let step = Actuators {
            delta_s: 0.1,
            delta_r: 0.0,
            n: 1500.0,
        };
        let mut c = OpenLoop::new(&[OpenLoopSegment {
            t_start: 1.0,
            command: step,
        }])
        .unwrap();
        let r = Reference::default();
        assert_eq!(c.step(&at(0.5), &r, 0.01).command, Actuators::default());
        assert_eq!(c.step(&at(1.0), &r, 0.01).command, step);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let o = c.step(&at(bad), &r, 0.01);
            assert_eq!(o.health, Health::HeldBadInput);
            assert_eq!(o.command, step);
        }
        assert_eq!(c.step(&at(2.0), &r, 0.01).health, Health::Ok);
        // Unsorted or non-finite schedules are refused.
        let seg = |t| OpenLoopSegment {
            t_start: t,
            command: step,
        };
        assert!(OpenLoop::new(&[seg(2.0), seg(1.0)]).is_none());
        assert!(OpenLoop::new(&[seg(f64::NAN)]).is_none());
    }
}
