//! How a run ended: the executor's verdict, a value (a divergence is a result, not an error).

use serde::Serialize;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Outcome {
    /// Ran to t_final inside the envelope.
    Completed,
    /// A variable grew past its divergence limit.
    Diverged {
        /// Time \[s\].
        t: f64,
        /// Which variable (a timeseries column name).
        variable: &'static str,
        /// Its value.
        value: f64,
    },
    /// The vehicle left its operating envelope.
    EnvelopeViolated {
        /// Time \[s\].
        t: f64,
        /// What happened.
        what: Violation,
    },
    /// Ran to t_final, but the controller held its command on every update (its input was
    /// refused throughout): there is no closed-loop result.
    Held {
        /// The health of the last update (`bad-input`, `bad-dt`, ...).
        health: &'static str,
    },
}

impl Outcome {
    /// Short name: `completed`, `diverged`, `envelope-violated`, `held`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Diverged { .. } => "diverged",
            Self::EnvelopeViolated { .. } => "envelope-violated",
            Self::Held { .. } => "held",
        }
    }

    /// One human sentence.
    pub fn describe(&self) -> String {
        match self {
            Self::Completed => "completed".into(),
            Self::Diverged { t, variable, value } => {
                format!("diverged at t = {t:.3} s: {variable} = {value:.6e}")
            }
            Self::EnvelopeViolated { t, what } => {
                format!("envelope violated at t = {t:.3} s: {}", what.describe())
            }
            Self::Held { health } => format!(
                "held: the controller held its command on every update ({health}), no closed-loop result"
            ),
        }
    }
}

/// Envelope violations.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Violation {
    /// A state or diagnostic became NaN or infinite.
    NonFinite {
        /// Which variable.
        variable: &'static str,
    },
    /// z < min_z.
    Surfaced {
        /// z \[m\].
        z: f64,
    },
    /// |θ| > max_pitch.
    PitchLimit {
        /// θ \[rad\].
        theta: f64,
    },
    /// z > max_z.
    DepthLimit {
        /// z \[m\].
        z: f64,
    },
}

impl Violation {
    /// One phrase.
    pub fn describe(&self) -> String {
        match self {
            Self::NonFinite { variable } => format!("{variable} became non-finite"),
            Self::Surfaced { z } => format!("surfaced (z = {z:.3} m)"),
            Self::PitchLimit { theta } => {
                format!(
                    "pitch limit exceeded (theta = {:.2} deg)",
                    theta.to_degrees()
                )
            }
            Self::DepthLimit { z } => format!("depth limit exceeded (z = {z:.3} m)"),
        }
    }
}
