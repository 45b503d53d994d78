//! The network's weights Ŵ and the Φ that produced them, and the pass of law (30) over them.

use super::basis::N_MAX;
use super::equations as eq;
use super::gains::NnBacksteppingGains;
use super::plane::PlaneEntries;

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
    /// Ŵ = `w0`, Φ = 0.
    pub(super) fn new(w0: &[f64; N_MAX], plane: &PlaneEntries) -> Self {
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

/// ŴᵀΦ, |Ŵ|² and the law (30) step of Ŵ into the next Ŵ, over the entries `entries`
/// (ascending; the others are left as they are).
pub(super) fn weight_pass(
    entries: impl Iterator<Item = usize> + Clone,
    (w_next, w_hat, phi, w0): PassArrays<'_>,
    x3: f64,
    g: &NnBacksteppingGains,
    dt: f64,
) -> WeightPass {
    // Two loops: the weights' steps are independent of each other (the compiler can do
    // several at once), the sums are not (each is summed in index order, as `math::dot` does;
    // both in one loop rather than two `dot`s, so that their two chains of additions overlap).
    let mut finite = true;
    for k in entries.clone() {
        let w = w_hat[k];
        w_next[k] = eq::euler(w, eq::w_hat_dot(phi[k], x3, w, w0[k], g), dt);
        finite &= w_next[k].is_finite();
    }
    let (mut w_phi, mut w_sq) = (0.0, 0.0);
    for k in entries {
        let w = w_hat[k];
        w_phi += w * phi[k];
        w_sq += w * w;
    }
    WeightPass {
        w_phi,
        w_sq,
        finite,
    }
}
