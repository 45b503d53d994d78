//! The longitudinal plane of a basis: the entries that can be nonzero when v = p = r = φ = 0
//! and v̇ = ṗ = ṙ = 0, as on the reduced diving plant. Every other entry is a product with
//! one of those, so exactly ±0 there, and the weight pass can leave it out (41 of the 69
//! entries of `paper-69`).

use super::basis::{Basis, BasisBlock, N_MAX};

impl BasisBlock {
    /// The entries `k` of the block that can be nonzero in the longitudinal plane, ascending,
    /// as constants: the plane weight pass ([`super::weights::plane_pass`]) visits them
    /// without an index table, and [`Basis::plane_entries`] lists them.
    pub(super) const fn plane_offsets(self) -> &'static [usize] {
        match self {
            // u, w, q (the even entries of ν).
            Self::V | Self::VDot => &[0, 2, 4],
            // Rows and columns u, w, q of the 6 × 6 square.
            Self::VKronV => &[0, 2, 4, 12, 14, 16, 24, 26, 28],
            // u², u·w, u·q, w², w·q, q² of the upper triangle.
            Self::VUnique => &[0, 2, 4, 11, 13, 18],
            // sinφ is entry 0 of G.
            Self::G => &[1, 2, 3],
            // Rows and columns sinθ, cosφ, cosθ of the 4 × 4 square.
            Self::GKronG => &[5, 6, 7, 9, 10, 11, 13, 14, 15],
            Self::B3 | Self::Bias | Self::WAbsW | Self::QAbsQ => &[0],
            Self::VLon | Self::VDotLon | Self::GLon => &[0, 1, 2],
            Self::VLonKronVLon | Self::GLonKronGLon => &[0, 1, 2, 3, 4, 5, 6, 7, 8],
        }
    }
}

/// The entries of a basis that can be nonzero in the longitudinal plane, ascending.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlaneEntries {
    index: [u8; N_MAX],
    len: usize,
}

impl PlaneEntries {
    /// The entry indices, ascending.
    pub fn indices(&self) -> impl Iterator<Item = usize> + Clone + '_ {
        self.index[..self.len].iter().map(|&k| usize::from(k))
    }

    /// Whether entry `k` is one of them.
    pub fn contains(&self, k: usize) -> bool {
        self.indices().any(|i| i == k)
    }
}

impl Basis {
    /// The entries that can be nonzero in the longitudinal plane.
    pub fn plane_entries(&self) -> PlaneEntries {
        let mut p = PlaneEntries {
            index: [0; N_MAX],
            len: 0,
        };
        let mut off = 0;
        for block in self.blocks() {
            for &j in block.plane_offsets() {
                // At most N_MAX = 96 entries: an index fits a u8.
                p.index[p.len] = (off + j) as u8;
                p.len += 1;
            }
            off += block.size();
        }
        p
    }
}

/// Whether ν, v̇ and φ lie in the longitudinal plane (v = p = r = φ = 0, v̇ = ṗ = ṙ = 0),
/// where the entries off [`Basis::plane_entries`] are ±0.
pub fn motion_in_plane(nu: &[f64; 6], nu_dot: &[f64; 6], roll: f64) -> bool {
    roll == 0.0 && [1, 3, 5].iter().all(|&i| nu[i] == 0.0 && nu_dot[i] == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::nn_backstepping::{BasisInputs, BasisPreset};

    /// A pure-diving state (v = p = r = φ = 0) with every other input nonzero.
    const DIVING: BasisInputs = BasisInputs {
        nu: [1.3, 0.0, 0.21, 0.0, -0.17, 0.0],
        nu_dot: [0.01, 0.0, -0.3, 0.0, 0.4, 0.0],
        roll: 0.0,
        theta: 0.3,
        b3: 0.7,
    };

    /// Off its plane entries every block is exactly zero on a pure-diving state, and on them
    /// nonzero on that state; off the plane every entry is nonzero.
    #[test]
    fn plane_entries_are_the_ones_not_zero_in_pure_diving() {
        let diving = DIVING;
        assert!(motion_in_plane(&diving.nu, &diving.nu_dot, diving.roll));
        let generic = BasisInputs {
            nu: [1.3, 0.1, 0.21, -0.05, -0.17, 0.02],
            nu_dot: [0.01, 0.2, -0.3, 0.1, 0.4, -0.1],
            roll: 0.1,
            ..diving
        };
        assert!(!motion_in_plane(&generic.nu, &generic.nu_dot, generic.roll));
        for block in BasisBlock::ALL {
            let b = Basis::from_blocks(&[block]).unwrap();
            let plane = b.plane_entries();
            let (mut at_dive, mut at_generic) = ([0.0; N_MAX], [0.0; N_MAX]);
            b.eval(&diving, &mut at_dive);
            b.eval(&generic, &mut at_generic);
            for k in 0..b.size() {
                assert_eq!(plane.contains(k), at_dive[k] != 0.0, "{} {k}", block.name());
                assert!(at_generic[k] != 0.0, "{} {k}", block.name());
            }
        }
        // The plane pass sums in index order only if each block's offsets ascend within it.
        for block in BasisBlock::ALL {
            let offsets = block.plane_offsets();
            assert!(offsets.windows(2).all(|w| w[0] < w[1]), "{}", block.name());
            assert!(
                offsets.iter().all(|&k| k < block.size()),
                "{}",
                block.name()
            );
        }
        let paper = Basis::preset(BasisPreset::Paper69).plane_entries();
        assert_eq!(paper.indices().count(), 28);
        assert!(
            paper
                .indices()
                .zip(paper.indices().skip(1))
                .all(|(a, b)| a < b)
        );
    }

    /// The diving preset is exactly the entries of paper-69 that are not identically zero in
    /// pure diving: compare on a random pure-diving state.
    #[test]
    fn diving_preset_is_the_nonzero_part_of_paper69() {
        let x = DIVING;
        let mut full = [0.0; N_MAX];
        let n = Basis::preset(BasisPreset::Paper69).eval(&x, &mut full);
        let mut dive = [0.0; N_MAX];
        let m = Basis::preset(BasisPreset::Diving).eval(&x, &mut dive);
        let nonzero: [f64; N_MAX] = {
            let mut a = [0.0; N_MAX];
            let mut k = 0;
            for &f in &full[..n] {
                if f != 0.0 {
                    a[k] = f;
                    k += 1;
                }
            }
            assert_eq!(k, 28);
            a
        };
        assert_eq!(m, 28);
        assert_eq!(&dive[..m], &nonzero[..m]);
    }
}
