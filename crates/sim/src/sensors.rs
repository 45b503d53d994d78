//! Sensor models between the plant and the controller, per channel (depth, attitude, rates,
//! velocity, position, water track): a delay, a sample rate with dropout, bias, drift, seeded
//! Gaussian noise and quantization, then the scheduled sensor faults. A channel without a model
//! passes the true value through unchanged.
//!
//! The water-track log measures the surge speed through water u_r. When it is lost (a
//! non-finite reading, or a reading frozen while the measured ground surge moves), u_r comes
//! from the current estimate instead: while the log is valid, the difference d = u − u_r
//! between the measured ground surge and the water-track surge is the along-track current
//! (R(Θ)ᵀ·v_c)ₓ, stored as a horizontal NED current d/cos θ·(cos ψ, sin ψ) low-passed over
//! [`CURRENT_ESTIMATE_TAU_S`]; when lost, u_r = u − cos θ·(cos ψ·ĉ_N + sin ψ·ĉ_E) with the measured
//! attitude. Only the along-track component is ever observed, so the estimate is exact on the
//! heading it was made on and degrades as cos Δψ after a turn; before any valid reading it is
//! zero (u_r = u).

use crate::channel::Channel;
use crate::error::Result;
use crate::faults::{Fault, FaultKind};
use crate::toml_input::TomlSource;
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
    /// Transport delay \[s\].
    pub delay_s: f64,
    /// Probability that a sample is lost (the last one is held) in [0, 1).
    pub dropout: f64,
    /// Sample rate \[Hz\]; 0 = every control step.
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
    /// u_r (water-track log).
    pub water_track: Option<SensorSpec>,
}

impl SensorsSection {
    /// Every channel's model in range; errors name `sensors.CHANNEL.KEY`.
    pub fn validate(&self, src: &TomlSource) -> Result<()> {
        for c in crate::channel::Channel::ALL {
            let Some(spec) = self.get(c) else { continue };
            let k = |n: &str| format!("sensors.{}.{n}", c.name());
            src.non_negative(&k("noise_std"), spec.noise_std)?;
            src.finite(&k("bias"), spec.bias)?;
            src.finite(&k("drift_per_s"), spec.drift_per_s)?;
            src.non_negative(&k("quantization"), spec.quantization)?;
            src.in_range(&k("delay_s"), spec.delay_s, 0.0, 10.0)?;
            if !(spec.dropout.is_finite() && (0.0..1.0).contains(&spec.dropout)) {
                return Err(src.invalid(&k("dropout"), spec.dropout, "must be in [0, 1)"));
            }
            src.non_negative(&k("rate_hz"), spec.rate_hz)?;
        }
        Ok(())
    }

    /// The spec of `c`.
    pub fn get(&self, c: Channel) -> Option<&SensorSpec> {
        match c {
            Channel::Depth => self.depth.as_ref(),
            Channel::Attitude => self.attitude.as_ref(),
            Channel::Rates => self.rates.as_ref(),
            Channel::Velocity => self.velocity.as_ref(),
            Channel::Position => self.position.as_ref(),
            Channel::WaterTrack => self.water_track.as_ref(),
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

/// Time constant \[s\] of the low-pass on the current estimate that stands in for a lost
/// water-track (long against the noise of one reading, short against a current's change).
pub const CURRENT_ESTIMATE_TAU_S: f64 = 10.0;
/// A water-track reading bitwise unchanged this long [s] (at least two samples of a slow log)
/// is suspect …
const WATER_TRACK_FROZEN_S: f64 = 0.5;
/// … and lost when the measured ground surge moved by more than this [m/s] meanwhile.
const WATER_TRACK_FROZEN_MARGIN: f64 = 0.02;

/// The water-track channel's validity and the current estimate that replaces it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WaterTrack {
    /// Bits of the last reading, how long it has repeated [s], the ground surge when it began
    /// repeating [m/s], and whether it was declared frozen.
    last_bits: u64,
    repeated_s: f64,
    u_at_repeat: f64,
    frozen: bool,
    /// Horizontal NED current estimate (ĉ_N, ĉ_E) [m/s]; `None` before a valid reading.
    current: Option<[f64; 2]>,
    /// The estimate while a repeating reading still agreed with the ground surge: restored
    /// when the reading is found frozen, so the frozen readings taken before the verdict do
    /// not stay in it.
    current_at_repeat: Option<[f64; 2]>,
    last_t: Option<f64>,
    lost: bool,
    frozen_s: f64,
}

impl WaterTrack {
    fn new(spec: &SensorSpec) -> Self {
        Self {
            last_bits: u64::MAX,
            repeated_s: 0.0,
            u_at_repeat: f64::NAN,
            frozen: false,
            current: None,
            current_at_repeat: None,
            last_t: None,
            lost: false,
            frozen_s: if spec.rate_hz > 0.0 {
                WATER_TRACK_FROZEN_S.max(2.0 / spec.rate_hz)
            } else {
                WATER_TRACK_FROZEN_S
            },
        }
    }

    /// Check the reading in `m.u_r` against the other measurements of `m` and replace it by
    /// the current estimate when it is lost.
    fn update(&mut self, t: f64, m: &mut Measurement) {
        let dt = self.last_t.map_or(0.0, |t0| t - t0);
        self.last_t = Some(t);
        let u = m.nu[0];
        let bits = m.u_r.to_bits();
        if bits == self.last_bits && m.u_r.is_finite() {
            self.repeated_s += dt;
            let consistent = (u - self.u_at_repeat).abs() <= WATER_TRACK_FROZEN_MARGIN;
            if consistent {
                self.current_at_repeat = self.current;
            } else if !self.frozen && self.repeated_s >= self.frozen_s {
                self.frozen = true;
                self.current = self.current_at_repeat;
            }
        } else {
            self.last_bits = bits;
            self.repeated_s = 0.0;
            self.u_at_repeat = u;
            self.frozen = false;
            self.current_at_repeat = self.current;
        }
        let (theta, psi) = (m.eta[4], m.eta[5]);
        let cos_theta = theta.cos().abs().max(1e-3);
        self.lost = !m.u_r.is_finite() || self.frozen;
        if self.lost {
            let c = self.current.unwrap_or([0.0; 2]);
            m.u_r = u - cos_theta * (psi.cos() * c[0] + psi.sin() * c[1]);
            return;
        }
        let d = u - m.u_r;
        if !(d.is_finite() && psi.is_finite()) {
            return;
        }
        let sample = [d / cos_theta * psi.cos(), d / cos_theta * psi.sin()];
        self.current = Some(match self.current {
            None => sample,
            Some(c) => {
                let a = (dt / CURRENT_ESTIMATE_TAU_S).min(1.0);
                [c[0] + a * (sample[0] - c[0]), c[1] + a * (sample[1] - c[1])]
            }
        });
    }
}

/// The true values of a channel (up to three); `u_r` is the true speed through water.
fn truth(c: Channel, x: &PlantState, u_r: f64) -> [f64; 3] {
    match c {
        Channel::Depth => [x.eta[2], 0.0, 0.0],
        Channel::Attitude => [x.eta[3], x.eta[4], x.eta[5]],
        Channel::Rates => [x.nu[3], x.nu[4], x.nu[5]],
        Channel::Velocity => [x.nu[0], x.nu[1], x.nu[2]],
        Channel::Position => [x.eta[0], x.eta[1], 0.0],
        Channel::WaterTrack => [u_r, 0.0, 0.0],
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
        Channel::WaterTrack => m.u_r = v[0],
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
    /// A new sample of the channel's model from the (delayed) truth `v`: bias, drift, noise,
    /// quantization; it is held until the next one.
    fn sample(&mut self, mut v: [f64; 3], t: f64) -> [f64; 3] {
        let s = self.spec;
        for vi in &mut v {
            let mut y = *vi + s.bias + s.drift_per_s * t;
            if s.noise_std > 0.0 {
                y += s.noise_std * self.gaussian();
            }
            if s.quantization > 0.0 {
                y = (y / s.quantization).round() * s.quantization;
            }
            *vi = y;
        }
        self.held = Some(v);
        v
    }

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
    /// The water-track channel's check and fallback, when it has a model or a fault.
    water_track: Option<WaterTrack>,
}

/// The sensor faults of channel `c` active at `t` on its output: off, stuck (from the first
/// active step), glitch offsets, and a NaN frame at its start.
fn apply_faults(
    faults: &[Fault],
    fired: &mut [bool],
    c: Channel,
    t: f64,
    st: &mut ChannelState,
    out: &mut [f64; 3],
) {
    for (i, f) in faults.iter().enumerate() {
        if sensor_of(&f.kind) != Some(c) {
            continue;
        }
        let active = f.active(t);
        match f.kind {
            FaultKind::SensorOff { .. } if active => *out = [f64::NAN; 3],
            FaultKind::SensorStuck { .. } => {
                if active {
                    let v = match st.stuck {
                        Some((j, v)) if j == i => v,
                        _ => {
                            st.stuck = Some((i, *out));
                            *out
                        }
                    };
                    *out = v;
                } else if matches!(st.stuck, Some((j, _)) if j == i) {
                    st.stuck = None;
                }
            }
            FaultKind::SensorGlitch { offset, .. } if active => {
                for v in out.iter_mut() {
                    *v += offset;
                }
            }
            // One frame: the first measurement at or after t_start.
            FaultKind::SensorNan { .. } if t >= f.t_start && !fired[i] => {
                fired[i] = true;
                *out = [f64::NAN; 3];
            }
            _ => {}
        }
    }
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
        let water_track = channels
            .iter()
            .find(|(c, _)| *c == Channel::WaterTrack)
            .map(|(_, st)| WaterTrack::new(&st.spec));
        Self {
            water_track,
            channels,
            fired: vec![false; faults.len()],
            faults,
        }
    }

    /// What the controller measures at `t` of the true state `x` in the current `current_ned`
    /// [m/s] (which sets the speed through water u_r). A lost water-track gives u_r from the
    /// current estimate ([`Self::water_track_lost`] says so).
    pub fn measure(&mut self, t: f64, x: &PlantState, current_ned: &Vector3<f64>) -> Measurement {
        let mut m = Measurement::still_water(t, x.eta, x.nu);
        let u_r = true_u_r(x, current_ned);
        m.u_r = u_r;
        for (c, st) in &mut self.channels {
            let c = *c;
            let now = truth(c, x, u_r);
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
                _ => st.sample(delayed, t),
            };
            apply_faults(&self.faults, &mut self.fired, c, t, st, &mut out);
            write(c, &out, &mut m);
        }
        if let Some(w) = &mut self.water_track {
            w.update(t, &mut m);
        }
        m
    }

    /// Whether the last [`Self::measure`] found the water-track lost (its u_r then comes from
    /// the current estimate).
    pub fn water_track_lost(&self) -> bool {
        self.water_track.is_some_and(|w| w.lost)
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

#[cfg(test)]
mod tests;
