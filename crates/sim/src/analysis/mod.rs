//! Engineering analysis of a vehicle model: steady flight ([`trim`]), the linear model about it
//! ([`linearize`]).
//! See `docs/trim-linearize.md`.

pub mod linearize;
pub mod trim;
