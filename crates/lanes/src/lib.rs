//! A measured prototype of issue #18's item 3: several members of a sweep stepped in
//! lock-step, operation by operation, so the CPU works on L independent chains of dependent
//! floating-point operations at once instead of one. Each lane keeps the bits of its scalar
//! run. Not used by the simulator; `examples/bench.rs` measures what it gains
//! (docs/sweeps.md, "Lanes").

pub mod number;
pub mod paper;
