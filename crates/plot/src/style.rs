//! Colours, fonts and sizes.

use plotters::style::{FontFamily, FontStyle, RGBColor, TextStyle, register_font};
use std::sync::OnceLock;

use crate::PlotError;

/// Okabe–Ito colour-blind-safe palette as (r, g, b), ordered for lines on white (yellow last:
/// weak contrast). [`crate::Series::color`] indexes it, wrapping around.
pub const PALETTE: [(u8, u8, u8); 8] = [
    (0x00, 0x72, 0xB2), // blue
    (0xD5, 0x5E, 0x00), // vermillion
    (0x00, 0x9E, 0x73), // bluish green
    (0xCC, 0x79, 0xA7), // reddish purple
    (0xE6, 0x9F, 0x00), // orange
    (0x56, 0xB4, 0xE9), // sky blue
    (0x00, 0x00, 0x00), // black
    (0xF0, 0xE4, 0x42), // yellow
];

/// Colour of a palette index (wraps around).
pub fn palette(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Reference lines (`Panel::hlines`).
pub const HLINE: RGBColor = RGBColor(0x55, 0x55, 0x55);
/// Heat-map cells whose value is not finite (failed runs).
pub const FAILED: RGBColor = RGBColor(0xD9, 0xD9, 0xD9);
pub const TEXT: RGBColor = RGBColor(0x20, 0x20, 0x20);
pub const GRID_BOLD: RGBColor = RGBColor(0xD0, 0xD0, 0xD0);
pub const GRID_LIGHT: RGBColor = RGBColor(0xEE, 0xEE, 0xEE);

/// Family name used everywhere: registered with the embedded DejaVu Sans for the bitmap path;
/// SVG output names it, so viewers fall back to their own sans-serif.
pub const FAMILY: &str = "sans-serif";

static FONTS: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers DejaVu Sans (regular and bold) with plotters' ab_glyph font table, once.
/// Both backends need it: SVG text anchoring measures text with the same font.
pub fn ensure_fonts() -> Result<(), PlotError> {
    FONTS
        .get_or_init(|| {
            register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "DejaVu Sans regular".to_string())?;
            register_font(FAMILY, FontStyle::Bold, dejavu::sans::bold())
                .map_err(|_| "DejaVu Sans bold".to_string())?;
            Ok(())
        })
        .clone()
        .map_err(PlotError::Font)
}

/// The characters of `text` (other than white space) that DejaVu Sans, the embedded font, has
/// no glyph for: a label using one would show a box in the PNG.
pub fn missing_glyphs(text: &str) -> Vec<char> {
    use ab_glyph::{Font, FontRef};
    let Ok(font) = FontRef::try_from_slice(dejavu::sans::regular()) else {
        return text.chars().filter(|c| !c.is_whitespace()).collect();
    };
    text.chars()
        .filter(|c| !c.is_whitespace() && font.glyph_id(*c).0 == 0)
        .collect()
}

/// Nominal font sizes at scale 1 (see [`Sizes`]).
pub const TITLE_FONT: f64 = 19.0;
pub const CAPTION_FONT: f64 = 16.0;
pub const TICK_FONT: f64 = 15.0;
pub const DESC_FONT: f64 = 15.0;
pub const LEGEND_FONT: f64 = 15.0;
pub const MARKER_FONT: f64 = 13.0;

/// Pixel sizes scaled with the image so large exports stay readable.
///
/// The scale is 1 for a 900 × 300 px figure and grows with the smaller of width/900 and
/// height/300, so the CLI's 1100 px wide figures print tick labels at 15 · 1.22 / 1.24 ≈ 15 px
/// (plotters writes an SVG `font-size` of the nominal size / 1.24) and a 900 px wide one at
/// 12 px.
#[derive(Debug, Clone, Copy)]
pub struct Sizes {
    pub s: f64,
}

impl Sizes {
    pub fn new(width: u32, height: u32) -> Self {
        let s = (f64::from(width) / 900.0)
            .min(f64::from(height) / 300.0)
            .clamp(0.6, 2.5);
        Self { s }
    }
    pub fn px(&self, base: f64) -> u32 {
        (base * self.s).round().max(1.0) as u32
    }
    pub fn font(&self, base: f64) -> TextStyle<'static> {
        TextStyle::from((FontFamily::SansSerif, base * self.s)).color(&TEXT)
    }
    pub fn bold(&self, base: f64) -> TextStyle<'static> {
        TextStyle::from((FontFamily::SansSerif, base * self.s, FontStyle::Bold)).color(&TEXT)
    }
}

/// Viridis colour map (perceptually uniform, colour-blind safe), `t` in 0..=1.
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let u = f - i as f64;
    let lerp = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * u).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}
