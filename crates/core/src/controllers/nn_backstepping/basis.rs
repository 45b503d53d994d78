//! The basis function vector Φ(v, v̇, b₃) of the linearly parameterized network (eq. 41), as a
//! list of named blocks in a fixed-capacity structure (no allocation).
//!
//! Eq. (41) prints Φ = [vᵀ, v̇ᵀ, (v⊗v)ᵀ, Gᵀ, (G⊗G)ᵀ, b₃]ᵀ with G = [sinφ, sinθ, cosφ, cosθ]ᵀ:
//! 6 + 6 + 36 + 4 + 16 + 1 = 69 entries, while eq. (43) uses Γ ∈ R³⁴ˣ³⁴ (docs/nn-backstepping.md, item 7).
//! The presets:
//! - [`BasisPreset::Paper69`] (`paper-69`): eq. (41) literally, 69 entries.
//! - [`BasisPreset::Unique34`] (`unique-34`): [v, v̇, the 21 unique products vᵢvⱼ (i ≤ j), b₃]
//!   = 6 + 6 + 21 + 1 = 34. This is eq. (41) with the Kronecker square replaced by its 21
//!   distinct monomials (v⊗v lists vᵢvⱼ and vⱼvᵢ twice) and G, G⊗G dropped; it matches the
//!   paper's Γ size with the second-order velocity terms of the hydrodynamics kept whole.
//! - [`BasisPreset::Diving`] (`diving`): the 28 entries of `paper-69` that are not identically
//!   zero in pure diving (v = p = r = φ = 0): (u, w, q), (u̇, ẇ, q̇), their 9 Kronecker
//!   products, (sinθ, cosφ, cosθ), their 9 Kronecker products, and b₃.
//!
//! v̇ is the one-step-old (optionally filtered) difference quotient of the measured ν: the
//! current v̇ depends on the current δs through the plant, so using it would make Φ, and so
//! τ_q, depend on τ_q (an algebraic loop, docs/nn-backstepping.md, item 8). With the delay, the weight on q̇
//! feeds the previous τ_q back: the loop is unstable once |Ŵ_q̇| exceeds I_yy − M_q̇
//! (8.33 kg·m² on REMUS), so watch that weight when v̇ is in the basis.

use crate::vehicles::ParamError;

/// Largest basis size the controller can hold.
pub const N_MAX: usize = 96;
/// Most blocks a basis can list.
pub const MAX_BLOCKS: usize = 12;

/// One named group of basis entries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BasisBlock {
    /// v = [u, v, w, p, q, r] (6) [m/s, rad/s].
    V,
    /// v̇ (6) [m/s², rad/s²], one step old (see the module doc).
    VDot,
    /// v ⊗ v, the Kronecker square in row-major order vᵢvⱼ, i, j = 0..6 (36).
    VKronV,
    /// The unique products vᵢvⱼ, i ≤ j, in row-major order (21).
    VUnique,
    /// G = [sinφ, sinθ, cosφ, cosθ] (4).
    G,
    /// G ⊗ G (16).
    GKronG,
    /// b₃, the known part of α̇₂ (1) [rad/s²].
    B3,
    /// A constant 1 (1).
    Bias,
    /// w|w| (1) [m²/s²].
    WAbsW,
    /// q|q| (1) [rad²/s²].
    QAbsQ,
    /// The longitudinal velocities (u, w, q) (3).
    VLon,
    /// (u̇, ẇ, q̇) (3), one step old.
    VDotLon,
    /// (u, w, q) ⊗ (u, w, q) (9).
    VLonKronVLon,
    /// (sinθ, cosφ, cosθ) (3): G without sinφ.
    GLon,
    /// (sinθ, cosφ, cosθ) ⊗ (sinθ, cosφ, cosθ) (9).
    GLonKronGLon,
}

impl BasisBlock {
    /// Every block.
    pub const ALL: [Self; 15] = [
        Self::V,
        Self::VDot,
        Self::VKronV,
        Self::VUnique,
        Self::G,
        Self::GKronG,
        Self::B3,
        Self::Bias,
        Self::WAbsW,
        Self::QAbsQ,
        Self::VLon,
        Self::VDotLon,
        Self::VLonKronVLon,
        Self::GLon,
        Self::GLonKronGLon,
    ];

    /// The block called `name` (see [`Self::name`]), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }

    /// Number of entries.
    pub const fn size(self) -> usize {
        match self {
            Self::V | Self::VDot => 6,
            Self::VKronV => 36,
            Self::VUnique => 21,
            Self::G => 4,
            Self::GKronG => 16,
            Self::B3 | Self::Bias | Self::WAbsW | Self::QAbsQ => 1,
            Self::VLon | Self::VDotLon | Self::GLon => 3,
            Self::VLonKronVLon | Self::GLonKronGLon => 9,
        }
    }

    /// Name for files and plots.
    pub const fn name(self) -> &'static str {
        match self {
            Self::V => "v",
            Self::VDot => "v_dot",
            Self::VKronV => "v_kron_v",
            Self::VUnique => "v_unique",
            Self::G => "g",
            Self::GKronG => "g_kron_g",
            Self::B3 => "b3",
            Self::Bias => "bias",
            Self::WAbsW => "w_abs_w",
            Self::QAbsQ => "q_abs_q",
            Self::VLon => "v_lon",
            Self::VDotLon => "v_dot_lon",
            Self::VLonKronVLon => "v_lon_kron_v_lon",
            Self::GLon => "g_lon",
            Self::GLonKronGLon => "g_lon_kron_g_lon",
        }
    }

    /// The term each entry stands for, in evaluation order (`u·w` for the product u·w, `u̇` for
    /// the one-step-old derivative of u): legends name a network weight by its basis term.
    pub const fn term_names(self) -> &'static [&'static str] {
        match self {
            Self::V => &["u", "v", "w", "p", "q", "r"],
            Self::VDot => &[
                "u\u{307}", "v\u{307}", "w\u{307}", "p\u{307}", "q\u{307}", "r\u{307}",
            ],
            Self::VKronV => &[
                "u²", "u·v", "u·w", "u·p", "u·q", "u·r", "v·u", "v²", "v·w", "v·p", "v·q", "v·r",
                "w·u", "w·v", "w²", "w·p", "w·q", "w·r", "p·u", "p·v", "p·w", "p²", "p·q", "p·r",
                "q·u", "q·v", "q·w", "q·p", "q²", "q·r", "r·u", "r·v", "r·w", "r·p", "r·q", "r²",
            ],
            Self::VUnique => &[
                "u²", "u·v", "u·w", "u·p", "u·q", "u·r", "v²", "v·w", "v·p", "v·q", "v·r", "w²",
                "w·p", "w·q", "w·r", "p²", "p·q", "p·r", "q²", "q·r", "r²",
            ],
            Self::G => &["sin φ", "sin θ", "cos φ", "cos θ"],
            Self::GKronG => &[
                "sin²φ",
                "sin φ·sin θ",
                "sin φ·cos φ",
                "sin φ·cos θ",
                "sin θ·sin φ",
                "sin²θ",
                "sin θ·cos φ",
                "sin θ·cos θ",
                "cos φ·sin φ",
                "cos φ·sin θ",
                "cos²φ",
                "cos φ·cos θ",
                "cos θ·sin φ",
                "cos θ·sin θ",
                "cos θ·cos φ",
                "cos²θ",
            ],
            Self::B3 => &["b₃"],
            Self::Bias => &["1"],
            Self::WAbsW => &["w|w|"],
            Self::QAbsQ => &["q|q|"],
            Self::VLon => &["u", "w", "q"],
            Self::VDotLon => &["u\u{307}", "w\u{307}", "q\u{307}"],
            Self::VLonKronVLon => &["u²", "u·w", "u·q", "w·u", "w²", "w·q", "q·u", "q·w", "q²"],
            Self::GLon => &["sin θ", "cos φ", "cos θ"],
            Self::GLonKronGLon => &[
                "sin²θ",
                "sin θ·cos φ",
                "sin θ·cos θ",
                "cos φ·sin θ",
                "cos²φ",
                "cos φ·cos θ",
                "cos θ·sin θ",
                "cos θ·cos φ",
                "cos²θ",
            ],
        }
    }

    /// Whether the block needs v̇.
    pub const fn uses_nu_dot(self) -> bool {
        matches!(self, Self::VDot | Self::VDotLon)
    }
}

/// The shipped bases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BasisPreset {
    /// `paper-69`: eq. (41) literally, [v, v̇, v⊗v, G, G⊗G, b₃], 69 entries.
    #[default]
    Paper69,
    /// `unique-34`: [v, v̇, unique vᵢvⱼ, b₃], 34 entries (the paper's Γ size).
    Unique34,
    /// `diving`: the 28 entries of `paper-69` not identically zero in pure diving.
    Diving,
}

impl BasisPreset {
    /// Every preset.
    pub const ALL: [Self; 3] = [Self::Paper69, Self::Unique34, Self::Diving];

    /// The preset's name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Paper69 => "paper-69",
            Self::Unique34 => "unique-34",
            Self::Diving => "diving",
        }
    }

    /// The preset called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The preset's blocks.
    pub const fn blocks(self) -> &'static [BasisBlock] {
        use BasisBlock::*;
        match self {
            Self::Paper69 => &[V, VDot, VKronV, G, GKronG, B3],
            Self::Unique34 => &[V, VDot, VUnique, B3],
            Self::Diving => &[VLon, VDotLon, VLonKronVLon, GLon, GLonKronGLon, B3],
        }
    }
}

/// What the basis is evaluated at.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BasisInputs {
    /// ν = [u, v, w, p, q, r] [m/s, rad/s].
    pub nu: [f64; 6],
    /// v̇ estimate [m/s², rad/s²].
    pub nu_dot: [f64; 6],
    /// Roll φ \[rad\].
    pub roll: f64,
    /// Pitch θ \[rad\].
    pub theta: f64,
    /// b₃ [rad/s²].
    pub b3: f64,
}

impl BasisInputs {
    /// The inputs at ν, v̇, (roll φ, pitch θ) and b₃.
    pub fn at(nu: [f64; 6], nu_dot: [f64; 6], (roll, theta): (f64, f64), b3: f64) -> Self {
        Self {
            nu,
            nu_dot,
            roll,
            theta,
            b3,
        }
    }
}

/// A basis: up to [`MAX_BLOCKS`] blocks with at most [`N_MAX`] entries in total.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Basis {
    blocks: [BasisBlock; MAX_BLOCKS],
    len: usize,
    size: usize,
}

impl Default for Basis {
    fn default() -> Self {
        Self::preset(BasisPreset::default())
    }
}

impl Basis {
    /// A shipped preset.
    pub fn preset(preset: BasisPreset) -> Self {
        // The presets are within capacity (checked by a unit test).
        Self::from_blocks(preset.blocks()).unwrap_or(Self {
            blocks: [BasisBlock::Bias; MAX_BLOCKS],
            len: 1,
            size: 1,
        })
    }

    /// A basis from a list of blocks: 1 to [`MAX_BLOCKS`] blocks, at most [`N_MAX`] entries.
    pub fn from_blocks(blocks: &[BasisBlock]) -> Result<Self, ParamError> {
        if blocks.is_empty() || blocks.len() > MAX_BLOCKS {
            return Err(ParamError {
                name: "basis",
                value: blocks.len() as f64,
                requirement: "a list of 1 to 12 blocks",
            });
        }
        let size: usize = blocks.iter().map(|b| b.size()).sum();
        if size > N_MAX {
            return Err(ParamError {
                name: "basis",
                value: size as f64,
                requirement: "at most 96 entries",
            });
        }
        let mut arr = [BasisBlock::Bias; MAX_BLOCKS];
        arr[..blocks.len()].copy_from_slice(blocks);
        Ok(Self {
            blocks: arr,
            len: blocks.len(),
            size,
        })
    }

    /// The blocks, in order.
    pub fn blocks(&self) -> &[BasisBlock] {
        &self.blocks[..self.len]
    }

    /// Number of entries N.
    pub fn size(&self) -> usize {
        self.size
    }

    /// Whether any block needs v̇.
    pub fn uses_nu_dot(&self) -> bool {
        self.blocks().iter().any(|b| b.uses_nu_dot())
    }

    /// The basis term of entry `k` of Φ ([`BasisBlock::term_names`]), `None` past the end.
    pub fn term_name(&self, k: usize) -> Option<&'static str> {
        let mut k = k;
        for block in self.blocks() {
            let names = block.term_names();
            if k < names.len() {
                return Some(names[k]);
            }
            k -= names.len();
        }
        None
    }

    /// Evaluate Φ into `out[..self.size()]`; returns the size.
    pub fn eval(&self, x: &BasisInputs, out: &mut [f64; N_MAX]) -> usize {
        self.eval_trig(x, libm::sincos(x.roll), libm::sincos(x.theta), out)
    }

    /// [`Self::eval`] given (sinφ, cosφ) and (sinθ, cosθ) of `x.roll` and `x.theta`, for a
    /// caller that has them already.
    pub fn eval_trig(
        &self,
        x: &BasisInputs,
        (s_phi, c_phi): (f64, f64),
        (s_th, c_th): (f64, f64),
        out: &mut [f64; N_MAX],
    ) -> usize {
        let v = &x.nu;
        let g = [s_phi, s_th, c_phi, c_th];
        if let [
            BasisBlock::V,
            BasisBlock::VDot,
            BasisBlock::VKronV,
            BasisBlock::G,
            BasisBlock::GKronG,
            BasisBlock::B3,
        ] = self.blocks()
        {
            // paper-69, eq. (41), the default: straight-line code at fixed offsets. (The loop
            // below forms every block's products before it, since they do not change from
            // block to block, and keeps them on the stack: twice the instructions.)
            out[..6].copy_from_slice(v);
            out[6..12].copy_from_slice(&x.nu_dot);
            out[12..48].copy_from_slice(&kron::<6, 36>(v, v));
            out[48..52].copy_from_slice(&g);
            out[52..68].copy_from_slice(&kron::<4, 16>(&g, &g));
            out[68] = x.b3;
            return 69;
        }
        self.eval_blocks(x, (s_phi, c_phi), (s_th, c_th), out)
    }

    /// Φ of the saturation-aware controller's default basis [(u, w, q), its Kronecker square,
    /// (sinθ, cosφ, cosθ), w|w|, q|q|, b₃] (18 entries), bit for bit what [`Self::eval_trig`]
    /// gives, in straight-line code; `None` for any other basis. It needs no v̇.
    pub(crate) fn eval_trig_lon18(
        &self,
        x: &BasisInputs,
        (_, c_phi): (f64, f64),
        (s_th, c_th): (f64, f64),
    ) -> Option<[f64; 18]> {
        use BasisBlock::*;
        if !matches!(self.blocks(), [VLon, VLonKronVLon, GLon, WAbsW, QAbsQ, B3]) {
            return None;
        }
        let v = &x.nu;
        let (u, w, q) = (v[0], v[2], v[4]);
        Some([
            u,
            w,
            q,
            u * u,
            u * w,
            u * q,
            w * u,
            w * w,
            w * q,
            q * u,
            q * w,
            q * q,
            s_th,
            c_phi,
            c_th,
            w * w.abs(),
            q * q.abs(),
            x.b3,
        ])
    }

    /// [`Self::eval_trig`] block by block, for any basis.
    fn eval_blocks(
        &self,
        x: &BasisInputs,
        (s_phi, c_phi): (f64, f64),
        (s_th, c_th): (f64, f64),
        out: &mut [f64; N_MAX],
    ) -> usize {
        let v = &x.nu;
        let g = [s_phi, s_th, c_phi, c_th];
        let g_lon = [s_th, c_phi, c_th];
        let v_lon = [v[0], v[2], v[4]];
        let mut k = 0;
        // Whole blocks at a time: one bounds check per block, and the products of a block can
        // be formed side by side (each entry is the same single product either way).
        let mut put = |vals: &[f64]| {
            out[k..k + vals.len()].copy_from_slice(vals);
            k += vals.len();
        };
        for block in self.blocks() {
            match block {
                BasisBlock::V => put(v),
                BasisBlock::VDot => put(&x.nu_dot),
                BasisBlock::VKronV => put(&kron::<6, 36>(v, v)),
                BasisBlock::VUnique => put(&v_unique(v)),
                BasisBlock::G => put(&g),
                BasisBlock::GKronG => put(&kron::<4, 16>(&g, &g)),
                BasisBlock::B3 => put(&[x.b3]),
                BasisBlock::Bias => put(&[1.0]),
                BasisBlock::WAbsW => put(&[v[2] * v[2].abs()]),
                BasisBlock::QAbsQ => put(&[v[4] * v[4].abs()]),
                BasisBlock::VLon => put(&v_lon),
                BasisBlock::VDotLon => put(&[x.nu_dot[0], x.nu_dot[2], x.nu_dot[4]]),
                BasisBlock::VLonKronVLon => put(&kron::<3, 9>(&v_lon, &v_lon)),
                BasisBlock::GLon => put(&g_lon),
                BasisBlock::GLonKronGLon => put(&kron::<3, 9>(&g_lon, &g_lon)),
            }
        }
        k
    }
}

/// v_i·v_j for i ≤ j, row by row (21 entries).
fn v_unique(v: &[f64; 6]) -> [f64; 21] {
    let mut out = [0.0; 21];
    let mut k = 0;
    for i in 0..6 {
        for j in i..6 {
            out[k] = v[i] * v[j];
            k += 1;
        }
    }
    out
}

/// a ⊗ b in row-major order (`NN` = N², which stable Rust cannot write as a const expression).
fn kron<const N: usize, const NN: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; NN] {
    debug_assert_eq!(NN, N * N);
    let mut out = [0.0; NN];
    for (row, &ai) in out.chunks_exact_mut(N).zip(a) {
        for (o, &bj) in row.iter_mut().zip(b) {
            *o = ai * bj;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_has_a_term_name() {
        for b in BasisBlock::ALL {
            assert_eq!(b.term_names().len(), b.size(), "{}", b.name());
        }
        let p = Basis::preset(BasisPreset::Paper69);
        assert_eq!(p.term_name(0), Some("u"));
        assert_eq!(p.term_name(6), Some("u\u{307}"));
        // v ⊗ v starts at 12: u·u, u·v, u·w, ...; (q, w) is entry 12 + 4·6 + 2.
        assert_eq!(p.term_name(12), Some("u²"));
        assert_eq!(p.term_name(12 + 4 * 6 + 2), Some("q·w"));
        assert_eq!(p.term_name(48 + 1), Some("sin θ"));
        assert_eq!(p.term_name(68), Some("b₃"));
        assert_eq!(p.term_name(69), None);
    }

    #[test]
    fn preset_sizes() {
        assert_eq!(Basis::preset(BasisPreset::Paper69).size(), 69);
        assert_eq!(Basis::preset(BasisPreset::Unique34).size(), 34);
        assert_eq!(Basis::preset(BasisPreset::Diving).size(), 28);
        for p in BasisPreset::ALL {
            assert_eq!(BasisPreset::from_name(p.name()), Some(p));
            assert_eq!(
                Basis::from_blocks(p.blocks()).unwrap().size(),
                p.blocks().iter().map(|b| b.size()).sum::<usize>()
            );
        }
        assert!(BasisPreset::from_name("paper-34").is_none());
    }

    #[test]
    fn bad_block_lists_are_refused() {
        assert_eq!(Basis::from_blocks(&[]).unwrap_err().name, "basis");
        let many = [BasisBlock::VKronV; 3];
        assert!(Basis::from_blocks(&many).is_err());
        assert!(Basis::from_blocks(&[BasisBlock::Bias; 13]).is_err());
    }

    /// Basis inputs drawn from `value`.
    fn random_inputs(value: &mut impl FnMut() -> f64) -> BasisInputs {
        BasisInputs {
            nu: core::array::from_fn(|_| value()),
            nu_dot: core::array::from_fn(|_| value()),
            roll: value(),
            theta: value(),
            b3: value(),
        }
    }

    /// paper-69's straight-line evaluation is the block-by-block one bit for bit, at states
    /// of every sign with exact ±0 in a sixth of the inputs.
    #[test]
    fn paper69_fast_path_is_the_block_by_block_evaluation() {
        let basis = Basis::preset(BasisPreset::Paper69);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut value = || {
            let u = crate::math::xorshift(&mut state);
            match state % 12 {
                0 => 0.0,
                1 => -0.0,
                _ => (u - 0.5) * 4.0,
            }
        };
        for _ in 0..10_000 {
            let x = random_inputs(&mut value);
            let (mut fast, mut blocks) = ([0.0; N_MAX], [0.0; N_MAX]);
            let trig = (libm::sincos(x.roll), libm::sincos(x.theta));
            assert_eq!(basis.eval_trig(&x, trig.0, trig.1, &mut fast), 69);
            assert_eq!(basis.eval_blocks(&x, trig.0, trig.1, &mut blocks), 69);
            assert_eq!(fast.map(f64::to_bits), blocks.map(f64::to_bits), "{x:?}");
        }
    }

    /// The robust default basis's straight-line evaluation is the block-by-block one bit for
    /// bit, at states with exact ±0, huge and non-finite inputs; other bases get `None`.
    #[test]
    fn lon18_fast_path_is_the_block_by_block_evaluation() {
        use BasisBlock::*;
        let basis = Basis::from_blocks(&[VLon, VLonKronVLon, GLon, WAbsW, QAbsQ, B3]).unwrap();
        for other in BasisPreset::ALL {
            let x = BasisInputs::default();
            let t = (libm::sincos(0.1), libm::sincos(0.2));
            assert!(Basis::preset(other).eval_trig_lon18(&x, t.0, t.1).is_none());
        }
        let mut state = 0xd1b5_4a32_d192_ed03u64;
        let mut value = || {
            let u = crate::math::xorshift(&mut state);
            match state % 40 {
                0..=2 => 0.0,
                3..=5 => -0.0,
                6 => 1e200 * (u - 0.5),
                7 => f64::NAN,
                8 => f64::INFINITY,
                9 => f64::NEG_INFINITY,
                _ => (u - 0.5) * 4.0,
            }
        };
        for _ in 0..10_000 {
            let x = random_inputs(&mut value);
            let trig = (libm::sincos(x.roll), libm::sincos(x.theta));
            let fast = basis.eval_trig_lon18(&x, trig.0, trig.1).unwrap();
            let mut blocks = [0.0; N_MAX];
            assert_eq!(basis.eval_blocks(&x, trig.0, trig.1, &mut blocks), 18);
            assert_eq!(
                fast.map(f64::to_bits),
                core::array::from_fn(|i| blocks[i].to_bits()),
                "{x:?}"
            );
        }
    }

    #[test]
    fn unique_products_are_the_upper_triangle_of_the_kronecker_square() {
        let x = BasisInputs {
            nu: [1.0, 2.0, 3.0, 5.0, 7.0, 11.0],
            ..BasisInputs::default()
        };
        let mut k = [0.0; N_MAX];
        Basis::from_blocks(&[BasisBlock::VKronV])
            .unwrap()
            .eval(&x, &mut k);
        let mut u = [0.0; N_MAX];
        Basis::from_blocks(&[BasisBlock::VUnique])
            .unwrap()
            .eval(&x, &mut u);
        let mut n = 0;
        for i in 0..6 {
            for j in i..6 {
                assert_eq!(u[n], k[6 * i + j]);
                n += 1;
            }
        }
        assert_eq!(n, 21);
    }
}
