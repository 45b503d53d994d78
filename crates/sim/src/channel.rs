//! The sensor channels: what a sensor fault, a sensor model and the supervisor's staleness
//! check name.

use serde::{Deserialize, Serialize};

/// A sensor channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Channel {
    /// z \[m\].
    Depth,
    /// φ, θ, ψ \[rad\].
    Attitude,
    /// p, q, r [rad/s].
    Rates,
    /// u, v, w [m/s].
    Velocity,
    /// x, y \[m\].
    Position,
    /// Water-track log: surge speed through water u_r [m/s].
    WaterTrack,
}

impl Channel {
    /// Every channel, in the order of [`crate::sensors`]' state.
    pub const ALL: [Self; 6] = [
        Self::Depth,
        Self::Attitude,
        Self::Rates,
        Self::Velocity,
        Self::Position,
        Self::WaterTrack,
    ];

    /// Index in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth => "depth",
            Self::Attitude => "attitude",
            Self::Rates => "rates",
            Self::Velocity => "velocity",
            Self::Position => "position",
            Self::WaterTrack => "water-track",
        }
    }
}
