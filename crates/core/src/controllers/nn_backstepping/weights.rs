//! The network's weights Ŵ and the Φ that produced them, and the pass of law (30) over them.

use super::basis::{Basis, BasisBlock, N_MAX};
use super::equations as eq;
use super::gains::NnBacksteppingGains;

/// Ŵ and the Φ of the step that produced it, double-buffered: a step writes its Φ and the
/// next Ŵ into the back pair and commits by flipping `front`, so no N_MAX-long array is
/// copied per step and a held step leaves the committed pair as it was.
#[derive(Debug, Clone)]
pub(super) struct Weights {
    w_hat: [[f64; N_MAX]; 2],
    phi: [[f64; N_MAX]; 2],
    front: usize,
    /// Every entry off the basis's plane is +0 in W₀ and in both Ŵ buffers. A step in the
    /// plane keeps them so (law (30) with Φᵢ = ±0 and Ŵᵢ = W₀ᵢ = +0 gives +0, and they add
    /// ±0 to ŴᵀΦ and |Ŵ|²), so it need not visit them; any other step clears this.
    off_plane_zero: bool,
}

impl Weights {
    /// Ŵ = `w0`, Φ = 0, for a network on `basis`.
    pub(super) fn new(w0: &[f64; N_MAX], basis: &Basis) -> Self {
        let plane = basis.plane_entries();
        Self {
            w_hat: [*w0; 2],
            phi: [[0.0; N_MAX]; 2],
            front: 0,
            off_plane_zero: (0..N_MAX).all(|k| plane.contains(k) || w0[k].to_bits() == 0),
        }
    }

    /// Whether a step whose motion is `in_plane` may visit the plane entries only. A step
    /// off the plane (held or not) may write the others, so from then on every step visits all.
    pub(super) fn plane_only(&mut self, in_plane: bool) -> bool {
        self.off_plane_zero &= in_plane;
        self.off_plane_zero
    }

    /// The committed Ŵ.
    pub(super) fn w_hat(&self) -> &[f64; N_MAX] {
        &self.w_hat[self.front]
    }

    /// The committed Φ.
    pub(super) fn phi(&self) -> &[f64; N_MAX] {
        &self.phi[self.front]
    }

    /// (committed Ŵ, back Φ, back Ŵ) for a step to fill the back pair.
    pub(super) fn back(&mut self) -> (&[f64; N_MAX], &mut [f64; N_MAX], &mut [f64; N_MAX]) {
        let [w_a, w_b] = &mut self.w_hat;
        let (w_hat, w_next) = if self.front == 0 {
            (&*w_a, w_b)
        } else {
            (&*w_b, w_a)
        };
        (w_hat, &mut self.phi[1 - self.front], w_next)
    }

    /// Make the back pair the committed one.
    pub(super) fn commit(&mut self) {
        self.front = 1 - self.front;
    }
}

/// Equal when the committed pairs are: the back pair is scratch.
impl PartialEq for Weights {
    fn eq(&self, other: &Self) -> bool {
        self.w_hat() == other.w_hat() && self.phi() == other.phi()
    }
}

/// What the pass over the N weights gives: ŴᵀΦ, |Ŵ|² (summed in index order, as `math::dot`
/// does) and whether every next weight is finite.
pub(super) struct WeightPass {
    pub(super) w_phi: f64,
    pub(super) w_sq: f64,
    pub(super) finite: bool,
}

/// The arrays of the weight pass: (next Ŵ, Ŵ, Φ, W₀).
pub(super) type PassArrays<'a> = (
    &'a mut [f64; N_MAX],
    &'a [f64; N_MAX],
    &'a [f64; N_MAX],
    &'a [f64; N_MAX],
);

/// The running sums of a weight pass: ŴᵀΦ, |Ŵ|² and the sum of the next weights'
/// [`crate::math::nan_unless_finite`], NaN exactly when some next weight is not finite: two
/// float operations an entry instead of a bit test.
#[derive(Default)]
struct Sums {
    w_phi: f64,
    w_sq: f64,
    not_finite: f64,
}

impl Sums {
    /// Entry `k`: the law (30) step of Ŵₖ into the next Ŵ, and Ŵₖ into the sums (each summed
    /// in index order, as `math::dot` does), with Ŵₖ and Φₖ loaded once for all three.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn entry(
        &mut self,
        k: usize,
        w_next: &mut [f64],
        w_hat: &[f64],
        phi: &[f64],
        w0: &[f64],
        x3: f64,
        g: &NnBacksteppingGains,
        dt: f64,
    ) {
        let (w, phi_k) = (w_hat[k], phi[k]);
        let next = eq::euler(w, eq::w_hat_dot(phi_k, x3, w, w0[k], g), dt);
        w_next[k] = next;
        self.not_finite += crate::math::nan_unless_finite(next);
        self.w_phi += w * phi_k;
        self.w_sq += w * w;
    }

    fn finish(self) -> WeightPass {
        WeightPass {
            w_phi: self.w_phi,
            w_sq: self.w_sq,
            finite: !self.not_finite.is_nan(),
        }
    }
}

/// ŴᵀΦ, |Ŵ|² and the law (30) step of Ŵ into the next Ŵ, over the entries `entries`
/// (ascending; the others are left as they are).
pub(super) fn weight_pass(
    entries: impl Iterator<Item = usize>,
    (w_next, w_hat, phi, w0): PassArrays<'_>,
    x3: f64,
    g: &NnBacksteppingGains,
    dt: f64,
) -> WeightPass {
    let mut sums = Sums::default();
    for k in entries {
        sums.entry(k, w_next, w_hat, phi, w0, x3, g, dt);
    }
    sums.finish()
}

/// [`weight_pass`] over the plane entries of `basis` ([`Basis::plane_entries`]), bit for bit,
/// block by block: within a block they sit at fixed offsets ([`BasisBlock::plane_offsets`]),
/// so each block costs one bounds check and straight-line code instead of an index load and a
/// check per entry (the pass was over a third of a paper step).
pub(super) fn plane_pass(
    basis: &Basis,
    (w_next, w_hat, phi, w0): PassArrays<'_>,
    x3: f64,
    g: &NnBacksteppingGains,
    dt: f64,
) -> WeightPass {
    let mut sums = Sums::default();
    let mut off = 0;
    for &block in basis.blocks() {
        // One arm per block, so that each inlined copy of `block_pass` has constant offsets.
        use BasisBlock::*;
        let mut pass = |b: BasisBlock| {
            block_pass(b, off, &mut sums, (&mut *w_next, w_hat, phi, w0), x3, g, dt);
        };
        match block {
            V => pass(V),
            VDot => pass(VDot),
            VKronV => pass(VKronV),
            VUnique => pass(VUnique),
            G => pass(G),
            GKronG => pass(GKronG),
            B3 => pass(B3),
            Bias => pass(Bias),
            WAbsW => pass(WAbsW),
            QAbsQ => pass(QAbsQ),
            VLon => pass(VLon),
            VDotLon => pass(VDotLon),
            VLonKronVLon => pass(VLonKronVLon),
            GLon => pass(GLon),
            GLonKronGLon => pass(GLonKronGLon),
        }
        off += block.size();
    }
    sums.finish()
}

/// The plane entries of one block that starts at entry `off`.
#[inline(always)]
fn block_pass(
    block: BasisBlock,
    off: usize,
    sums: &mut Sums,
    (w_next, w_hat, phi, w0): PassArrays<'_>,
    x3: f64,
    g: &NnBacksteppingGains,
    dt: f64,
) {
    let end = off + block.size();
    let (w_next, w_hat) = (&mut w_next[off..end], &w_hat[off..end]);
    let (phi, w0) = (&phi[off..end], &w0[off..end]);
    for &j in block.plane_offsets() {
        sums.entry(j, w_next, w_hat, phi, w0, x3, g, dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::nn_backstepping::BasisPreset;

    /// The block-by-block plane pass is the pass over the plane's index list bit for bit
    /// (sums, next weights, finiteness) for the presets and a basis of every other block, at
    /// random weights and Φ with exact ±0 and, now and then, an overflowing Φ entry.
    #[test]
    fn plane_pass_is_the_pass_over_the_plane_entries() {
        use BasisBlock::*;
        let bases = [
            Basis::preset(BasisPreset::Paper69),
            Basis::preset(BasisPreset::Unique34),
            Basis::preset(BasisPreset::Diving),
            Basis::from_blocks(&[
                VUnique,
                B3,
                Bias,
                WAbsW,
                QAbsQ,
                VLon,
                VDotLon,
                VLonKronVLon,
                GLon,
                GLonKronGLon,
                G,
            ])
            .unwrap(),
        ];
        let g = NnBacksteppingGains::default();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut value = || {
            let u = crate::math::xorshift(&mut state);
            match state % 400 {
                0..=19 => 0.0,
                20..=39 => -0.0,
                40 => 1e300,
                _ => (u - 0.5) * 10.0,
            }
        };
        for i in 0..4_000 {
            let basis = &bases[i % bases.len()];
            let plane = basis.plane_entries();
            let w_hat: [f64; N_MAX] = core::array::from_fn(|_| value());
            let phi: [f64; N_MAX] = core::array::from_fn(|_| value());
            let w0: [f64; N_MAX] = core::array::from_fn(|_| value());
            let x3 = value();
            let (mut by_blocks, mut by_index) = ([7.0; N_MAX], [7.0; N_MAX]);
            let a = plane_pass(basis, (&mut by_blocks, &w_hat, &phi, &w0), x3, &g, 0.01);
            let b = weight_pass(
                plane.indices(),
                (&mut by_index, &w_hat, &phi, &w0),
                x3,
                &g,
                0.01,
            );
            assert_eq!(a.w_phi.to_bits(), b.w_phi.to_bits());
            assert_eq!(a.w_sq.to_bits(), b.w_sq.to_bits());
            assert_eq!(a.finite, b.finite);
            assert_eq!(by_blocks.map(f64::to_bits), by_index.map(f64::to_bits));
        }
    }
}
