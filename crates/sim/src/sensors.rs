//! Sensor models between the plant and the controller, per channel (depth, attitude, rates,
//! velocity, position): a delay, a sample rate with dropout, bias, drift, seeded Gaussian
//! noise and quantization, then the scheduled sensor faults. A channel without a model
//! passes the true value through unchanged.

use crate::faults::{Channel, Fault, FaultKind};
use auvdive_core::controllers::Measurement;
use auvdive_core::math::EulerTrig;
use auvdive_core::nalgebra::Vector3;
use auvdive_core::state::PlantState;
use auvdive_core::vehicles::current_in_body;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// One channel's model. Values are in the channel's SI unit (m, rad, rad/s, m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSpec {
    /// Standard deviation of white Gaussian noise.
    pub noise_std: f64,
    /// Constant bias.
    pub bias: f64,
    /// Bias drift per second.
    pub drift_per_s: f64,
    /// Quantization step (0 = none).
    pub quantization: f64,
    /// Transport delay [s].
    pub delay_s: f64,
    /// Probability that a sample is lost (the last one is held) in [0, 1).
    pub dropout: f64,
    /// Sample rate [Hz]; 0 = every control step.
    pub rate_hz: f64,
}

/// The `[sensors]` table.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSection {
    /// z.
    pub depth: Option<SensorSpec>,
    /// φ, θ, ψ.
    pub attitude: Option<SensorSpec>,
    /// p, q, r.
    pub rates: Option<SensorSpec>,
    /// u, v, w.
    pub velocity: Option<SensorSpec>,
    /// x, y.
    pub position: Option<SensorSpec>,
}

impl SensorsSection {
    /// The spec of `c`.
    pub fn get(&self, c: Channel) -> Option<&SensorSpec> {
        match c {
            Channel::Depth => self.depth.as_ref(),
            Channel::Attitude => self.attitude.as_ref(),
            Channel::Rates => self.rates.as_ref(),
            Channel::Velocity => self.velocity.as_ref(),
            Channel::Position => self.position.as_ref(),
        }
    }

    /// True when no channel has a model (the identity sensor).
    pub fn is_empty(&self) -> bool {
        Channel::ALL.iter().all(|c| self.get(*c).is_none())
    }
}

/// The true surge speed through water u_r = u − (Rᵀ(Θ)·v_c)ₓ [m/s].
pub fn true_u_r(x: &PlantState, current_ned: &Vector3<f64>) -> f64 {
    if *current_ned == Vector3::zeros() {
        return x.nu[0];
    }
    let attitude = EulerTrig::new(x.eta[3], x.eta[4], x.eta[5]);
    x.nu[0] - current_in_body(&attitude, current_ned)[0]
}

/// The true values of a channel (up to three).
fn truth(c: Channel, x: &PlantState) -> [f64; 3] {
    match c {
        Channel::Depth => [x.eta[2], 0.0, 0.0],
        Channel::Attitude => [x.eta[3], x.eta[4], x.eta[5]],
        Channel::Rates => [x.nu[3], x.nu[4], x.nu[5]],
        Channel::Velocity => [x.nu[0], x.nu[1], x.nu[2]],
        Channel::Position => [x.eta[0], x.eta[1], 0.0],
    }
}

fn write(c: Channel, v: &[f64; 3], m: &mut Measurement) {
    match c {
        Channel::Depth => m.eta[2] = v[0],
        Channel::Attitude => m.eta.fixed_rows_mut::<3>(3).copy_from_slice(v),
        Channel::Rates => m.nu.fixed_rows_mut::<3>(3).copy_from_slice(v),
        Channel::Velocity => m.nu.fixed_rows_mut::<3>(0).copy_from_slice(v),
        Channel::Position => {
            m.eta[0] = v[0];
            m.eta[1] = v[1];
        }
    }
}

/// One channel's running state.
#[derive(Debug, Clone)]
struct ChannelState {
    spec: SensorSpec,
    rng: ChaCha8Rng,
    /// (t, true values), oldest first, for the delay.
    history: VecDeque<(f64, [f64; 3])>,
    max_delay: f64,
    next_sample: f64,
    held: Option<[f64; 3]>,
    stuck: Option<(usize, [f64; 3])>,
}

impl ChannelState {
    fn gaussian(&mut self) -> f64 {
        // Box–Muller on two uniforms in (0, 1]; libm's log and cos, so the noise has the same
        // bits on every machine.
        let u1 = ((self.rng.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let u2 = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * libm::log(u1)).sqrt() * libm::cos(2.0 * std::f64::consts::PI * u2)
    }

    fn uniform(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The sensors of one run (fresh per run; deterministic in the scenario seed).
#[derive(Debug, Clone)]
pub struct Sensors {
    channels: Vec<(Channel, ChannelState)>,
    faults: Vec<Fault>,
    /// Per fault: a one-frame NaN fault has fired.
    fired: Vec<bool>,
}

impl Sensors {
    /// Sensors for `section` with the sensor faults of `faults`, seeded by `seed`.
    pub fn new(section: &SensorsSection, faults: &[Fault], seed: u64) -> Self {
        let mut channels = Vec::new();
        for c in Channel::ALL {
            let fault_delay = faults
                .iter()
                .filter_map(|f| match f.kind {
                    FaultKind::SensorDelayed { sensor, delay_s } if sensor == c => Some(delay_s),
                    _ => None,
                })
                .fold(0.0f64, f64::max);
            let has_fault = faults.iter().any(|f| sensor_of(&f.kind) == Some(c));
            let spec = section.get(c).copied();
            if spec.is_none() && !has_fault {
                continue;
            }
            let spec = spec.unwrap_or_default();
            channels.push((
                c,
                ChannelState {
                    spec,
                    rng: ChaCha8Rng::seed_from_u64(seed ^ (0x5e45_0000 + c.index() as u64)),
                    history: VecDeque::new(),
                    max_delay: spec.delay_s + fault_delay,
                    next_sample: 0.0,
                    held: None,
                    stuck: None,
                },
            ));
        }
        let faults: Vec<Fault> = faults
            .iter()
            .filter(|f| sensor_of(&f.kind).is_some())
            .copied()
            .collect();
        Self {
            channels,
            fired: vec![false; faults.len()],
            faults,
        }
    }

    /// What the controller measures at `t` of the true state `x` in the current `current_ned`
    /// [m/s] (which sets the speed through water u_r).
    pub fn measure(&mut self, t: f64, x: &PlantState, current_ned: &Vector3<f64>) -> Measurement {
        let mut m = Measurement::still_water(t, x.eta, x.nu);
        m.u_r = true_u_r(x, current_ned);
        for (c, st) in &mut self.channels {
            let c = *c;
            let now = truth(c, x);
            if st.max_delay > 0.0 {
                st.history.push_back((t, now));
                while st.history.len() > 1 && st.history[1].0 <= t - st.max_delay {
                    st.history.pop_front();
                }
            }
            let extra_delay: f64 = self
                .faults
                .iter()
                .filter(|f| f.active(t) && sensor_of(&f.kind) == Some(c))
                .map(|f| match f.kind {
                    FaultKind::SensorDelayed { delay_s, .. } => delay_s,
                    _ => 0.0,
                })
                .sum();
            let delay = st.spec.delay_s + extra_delay;
            let delayed = if delay > 0.0 {
                st.history
                    .iter()
                    .rev()
                    .find(|(ts, _)| *ts <= t - delay + 1e-12)
                    .or(st.history.front())
                    .map_or(now, |(_, v)| *v)
            } else {
                now
            };
            let due = st.spec.rate_hz <= 0.0 || t >= st.next_sample - 1e-12;
            if due && st.spec.rate_hz > 0.0 {
                st.next_sample = t + 1.0 / st.spec.rate_hz;
            }
            let dropped = due && st.spec.dropout > 0.0 && st.uniform() < st.spec.dropout;
            let mut out = match (due && !dropped, st.held) {
                (false, Some(h)) => h,
                _ => {
                    let s = st.spec;
                    let mut v = delayed;
                    for vi in &mut v {
                        let mut y = *vi + s.bias + s.drift_per_s * t;
                        if s.noise_std > 0.0 {
                            y += s.noise_std * st.gaussian();
                        }
                        if s.quantization > 0.0 {
                            y = (y / s.quantization).round() * s.quantization;
                        }
                        *vi = y;
                    }
                    st.held = Some(v);
                    v
                }
            };
            for (i, f) in self.faults.iter().enumerate() {
                if sensor_of(&f.kind) != Some(c) {
                    continue;
                }
                let active = f.active(t);
                match f.kind {
                    FaultKind::SensorOff { .. } if active => out = [f64::NAN; 3],
                    FaultKind::SensorStuck { .. } => {
                        if active {
                            let v = match st.stuck {
                                Some((j, v)) if j == i => v,
                                _ => {
                                    st.stuck = Some((i, out));
                                    out
                                }
                            };
                            out = v;
                        } else if matches!(st.stuck, Some((j, _)) if j == i) {
                            st.stuck = None;
                        }
                    }
                    FaultKind::SensorGlitch { offset, .. } if active => {
                        for v in &mut out {
                            *v += offset;
                        }
                    }
                    // One frame: the first measurement at or after t_start.
                    FaultKind::SensorNan { .. } if t >= f.t_start && !self.fired[i] => {
                        self.fired[i] = true;
                        out = [f64::NAN; 3];
                    }
                    _ => {}
                }
            }
            write(c, &out, &mut m);
        }
        m
    }
}

/// The sensor a fault acts on, if it is a sensor fault.
pub fn sensor_of(k: &FaultKind) -> Option<Channel> {
    match *k {
        FaultKind::SensorOff { sensor }
        | FaultKind::SensorStuck { sensor }
        | FaultKind::SensorGlitch { sensor, .. }
        | FaultKind::SensorNan { sensor }
        | FaultKind::SensorDelayed { sensor, .. } => Some(sensor),
        _ => None,
    }
}
