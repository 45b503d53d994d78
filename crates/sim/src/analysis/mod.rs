//! Engineering analysis of a vehicle model: steady flight ([`trim`]), the linear model about it
//! ([`linearize`]) and the discrete-time LQR design on that model ([`lqr`]).
//! See `docs/trim-linearize.md`.

pub mod linearize;
pub mod lqr;
pub mod trim;
