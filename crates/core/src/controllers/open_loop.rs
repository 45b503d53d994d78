//! An open-loop actuator schedule: piecewise-constant commands in time.

use super::{ControlOutput, Controller, Health, Measurement, NoDiagnostics, Reference};
use crate::state::Actuators;

/// Most segments an open-loop schedule may hold (fixed, so the schedule needs no allocation).
pub const OPEN_LOOP_MAX_SEGMENTS: usize = 32;

/// From `t_start` on (until the next segment), command `command`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpenLoopSegment {
    /// Start time [s].
    pub t_start: f64,
    /// Command held from `t_start`.
    pub command: Actuators,
}

/// Plays a schedule of commands; before the first segment it commands all zeros.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpenLoop {
    segments: [OpenLoopSegment; OPEN_LOOP_MAX_SEGMENTS],
    len: usize,
    last: Actuators,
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
            last: Actuators::default(),
        })
    }
}

impl Controller for OpenLoop {
    type Diagnostics = NoDiagnostics;

    fn step(&mut self, m: &Measurement, _r: &Reference, _dt: f64) -> ControlOutput<NoDiagnostics> {
        if !m.t.is_finite() {
            return ControlOutput {
                command: self.last,
                diagnostics: NoDiagnostics,
                health: Health::HeldBadInput,
            };
        }
        let mut cmd = Actuators::default();
        for s in &self.segments[..self.len] {
            if m.t >= s.t_start {
                cmd = s.command;
            }
        }
        self.last = cmd;
        ControlOutput {
            command: cmd,
            diagnostics: NoDiagnostics,
            health: Health::Ok,
        }
    }

    fn reset(&mut self) {
        self.last = Actuators::default();
    }
}
