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

/// Encodes 8-bit RGB pixels as a PNG file in memory: the bytes `png`'s own
/// `write_image_data` gives at its default filter (Sub, the same on every row) and
/// compression, made without its two deflate writes per row. Each such write made flate2's
/// Rust backend zero its whole 32 KiB output buffer, which was a fifth of a short run's
/// instructions (`auvdive run scenarios/pvs-remus100-depth.toml`, callgrind). `width` ≥ 1.
pub(crate) fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let enc_err = |e: png::EncodingError| PlotError::Encode(e.to_string());
    let row = width as usize * 3;
    if rgb.len() != row * height as usize {
        return Err(PlotError::Encode(format!(
            "{} bytes of RGB for a {width} x {height} image",
            rgb.len()
        )));
    }
    let mut out = Vec::with_capacity(rgb.len() / 8);
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Default);
        let mut writer = enc.write_header().map_err(enc_err)?;
        let idat = zlib_of_sub_filtered(rgb, row).map_err(|e| PlotError::Encode(e.to_string()))?;
        for chunk in idat.chunks(MAX_IDAT_CHUNK_LEN) {
            writer
                .write_chunk(png::chunk::IDAT, chunk)
                .map_err(enc_err)?;
        }
        writer.finish().map_err(enc_err)?;
    }
    Ok(out)
}

/// The longest IDAT chunk `png` writes (2³¹ − 1 bytes).
const MAX_IDAT_CHUNK_LEN: usize = (u32::MAX >> 1) as usize;

/// The image data stream: each row of `row` bytes as PNG's Sub filter makes it (filter byte
/// 1; each byte less the one three before it, the first pixel as it is), all rows deflated in
/// one zlib stream at `png`'s default level. Deflate's output does not depend on how its
/// input is split between writes, so this is the stream `png` writes row by row.
fn zlib_of_sub_filtered(rgb: &[u8], row: usize) -> std::io::Result<Vec<u8>> {
    use std::io::Write;
    const BPP: usize = 3;
    let mut filtered = Vec::with_capacity(rgb.len() + rgb.len() / row.max(1));
    for line in rgb.chunks_exact(row) {
        filtered.push(1);
        filtered.extend_from_slice(&line[..BPP]);
        filtered.extend(
            line[BPP..]
                .iter()
                .zip(line)
                .map(|(c, p)| c.wrapping_sub(*p)),
        );
    }
    let mut z = flate2::write::ZlibEncoder::new(
        Vec::with_capacity(rgb.len() / 8),
        flate2::Compression::default(),
    );
    z.write_all(&filtered)?;
    z.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `png` itself writes for the same pixels and settings.
    fn png_crate_bytes(rgb: &[u8], width: u32, height: u32) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, width, height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_compression(png::Compression::Default);
            let mut writer = enc.write_header().unwrap();
            writer.write_image_data(rgb).unwrap();
            writer.finish().unwrap();
        }
        out
    }

    #[test]
    fn the_bytes_of_the_png_crate() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut noise = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 56) as u8
        };
        // Noise (no matches for deflate), flat colour (long matches), a drawn figure, odd
        // widths whose rows are no multiple of 32 bytes, and one pixel.
        for (width, height) in [(1, 1), (7, 5), (64, 64), (333, 97), (1200, 700)] {
            let n = width as usize * height as usize * 3;
            let random: Vec<u8> = (0..n).map(|_| noise()).collect();
            let flat = vec![200u8; n];
            let stripes: Vec<u8> = (0..n).map(|i| ((i / 7) % 251) as u8).collect();
            for rgb in [random, flat, stripes] {
                let ours = encode_png(&rgb, width, height).unwrap();
                assert_eq!(
                    ours,
                    png_crate_bytes(&rgb, width, height),
                    "{width} x {height}"
                );
            }
        }
        // A drawn picture: a white page, a frame and a curve, as a figure has.
        let (width, height) = (640u32, 480u32);
        let mut rgb = vec![0u8; width as usize * height as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
            root.fill(&WHITE).unwrap();
            let curve = (0..600).map(|i| (20 + i, 240 + (100.0 * (i as f64 / 40.0).sin()) as i32));
            root.draw(&PathElement::new(
                curve.collect::<Vec<_>>(),
                BLUE.stroke_width(2),
            ))
            .unwrap();
            root.draw(&Rectangle::new([(10, 10), (630, 470)], BLACK))
                .unwrap();
            root.present().unwrap();
        }
        assert_eq!(
            encode_png(&rgb, width, height).unwrap(),
            png_crate_bytes(&rgb, width, height)
        );
    }
}
