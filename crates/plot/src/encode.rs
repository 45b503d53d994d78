//! Backends and encoding: SVG into a `String`, RGB bitmap into an in-memory PNG.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::{MAX_SIDE, PlotError, style};

/// Smallest accepted width or height; plot kinds check their own layout further.
pub const MIN_SIDE: u32 = 64;

/// Which backend is drawn on: wide lines are stroked differently (see `figure::stroke`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Svg,
    Bitmap,
}

/// Something that draws itself on any plotters backend.
pub trait Draw {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), PlotError>;
}

/// Maps any plotters error to [`PlotError::Backend`].
pub fn backend<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    let reason = if width == 0 || height == 0 {
        "zero width or height".to_string()
    } else if width < MIN_SIDE || height < MIN_SIDE {
        format!("smaller than {MIN_SIDE} px")
    } else if width > MAX_SIDE || height > MAX_SIDE {
        format!("larger than {MAX_SIDE} px")
    } else {
        return Ok(());
    };
    Err(PlotError::InvalidSize {
        width,
        height,
        reason,
    })
}

/// Runs a drawing closure, turning a panic inside plotters into an error: the crate promises
/// callers an `Err`, never an abort of their run, whatever the data.
fn guarded<T>(f: impl FnOnce() -> Result<T, PlotError>) -> Result<T, PlotError> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| {
        Err(PlotError::Backend(
            "panic inside the plotting backend".into(),
        ))
    })
}

pub fn svg<T: Draw>(item: &T, width: u32, height: u32) -> Result<String, PlotError> {
    check_size(width, height)?;
    style::ensure_fonts()?;
    guarded(|| {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(backend)?;
            item.draw(&root, Target::Svg)?;
            root.present().map_err(backend)?;
        }
        Ok(out)
    })
}

pub fn png<T: Draw>(item: &T, width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    check_size(width, height)?;
    style::ensure_fonts()?;
    let mut rgb = vec![0u8; width as usize * height as usize * 3];
    guarded(|| {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(backend)?;
        item.draw(&root, Target::Bitmap)?;
        root.present().map_err(backend)
    })?;
    encode_png(&rgb, width, height)
}

/// Encodes 8-bit RGB pixels as a PNG file in memory.
pub fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let enc_err = |e: png::EncodingError| PlotError::Encode(e.to_string());
    let mut out = Vec::with_capacity(rgb.len() / 8);
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        let mut writer = enc.write_header().map_err(enc_err)?;
        writer.write_image_data(rgb).map_err(enc_err)?;
        writer.finish().map_err(enc_err)?;
    }
    Ok(out)
}
