//! PDF output (feature `pdf`): the figure's SVG converted by svg2pdf, its text laid out with
//! DejaVu Sans from the `dejavu` crate, the same font the PNGs use, and no other: no system
//! font is looked up, so a PDF is the same on every machine. Text is drawn as glyph outlines
//! (vector, not selectable), and the resource dictionaries svg2pdf writes in hash-map order are
//! sorted: the same figure gives the same bytes in every process.

use std::sync::{Arc, OnceLock};

use svg2pdf::usvg::{self, fontdb};
use svg2pdf::{ConversionOptions, PageOptions};

use crate::PlotError;

/// The embedded DejaVu Sans (regular and bold) as the only fonts, answering every family the
/// SVG names (plotters writes `sans-serif`).
fn fonts() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        for set in [
            fontdb::Database::set_sans_serif_family,
            fontdb::Database::set_serif_family,
            fontdb::Database::set_monospace_family,
            fontdb::Database::set_cursive_family,
            fontdb::Database::set_fantasy_family,
        ] {
            set(&mut db, "DejaVu Sans");
        }
        Arc::new(db)
    })
    .clone()
}

/// A one-page PDF of an SVG document, one SVG pixel to one PDF point.
pub fn svg_to_pdf(svg: &str) -> Result<Vec<u8>, PlotError> {
    let options = usvg::Options {
        fontdb: fonts(),
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)
        .map_err(|e| PlotError::Backend(format!("SVG for the PDF: {e}")))?;
    let conversion = ConversionOptions {
        embed_text: false,
        ..ConversionOptions::default()
    };
    let mut pdf = svg2pdf::to_pdf(&tree, conversion, PageOptions::default())
        .map_err(|e| PlotError::Backend(format!("PDF conversion: {e}")))?;
    sort_reference_dicts(&mut pdf);
    Ok(pdf)
}

/// Sorts the entries of every dictionary that holds only `/name N 0 R` lines (the resource
/// dictionaries `/XObject`, `/ExtGState`, ... that svg2pdf writes in hash-map order, which
/// differs from process to process), outside streams. The lines keep their bytes, so the
/// cross-reference offsets stay right.
fn sort_reference_dicts(pdf: &mut [u8]) {
    let is_ref_line = |l: &[u8]| {
        let t = l.trim_ascii();
        let mut parts = t.split(|b| *b == b' ');
        matches!(
            (parts.next(), parts.next(), parts.next(), parts.next(), parts.next()),
            (Some(n), Some(id), Some(b"0"), Some(b"R"), None)
                if n.first() == Some(&b'/') && !id.is_empty() && id.iter().all(u8::is_ascii_digit)
        )
    };
    let mut i = 0;
    while i < pdf.len() {
        let rest = &pdf[i..];
        if rest.starts_with(b"stream\n") {
            // Skip the stream's bytes (compressed content).
            match find(rest, b"\nendstream") {
                Some(k) => i += k + b"\nendstream".len(),
                None => return,
            }
            continue;
        }
        if rest.starts_with(b"<<\n") {
            let start = i + 3;
            let mut end = start;
            let mut lines: Vec<Vec<u8>> = Vec::new();
            while let Some(k) = pdf[end..].iter().position(|b| *b == b'\n') {
                let line = &pdf[end..end + k + 1];
                if !is_ref_line(line) {
                    break;
                }
                lines.push(line.to_vec());
                end += k + 1;
            }
            if lines.len() > 1 && pdf[end..].trim_ascii_start().starts_with(b">>") {
                lines.sort();
                pdf[start..end].copy_from_slice(&lines.concat());
            }
            i = end.max(i + 1);
            continue;
        }
        i += 1;
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_dicts_are_sorted_in_place() {
        let mut pdf = b"<<\n  /XObject <<\n      /xo1 9 0 R\n      /xo0 7 0 R\n    >>\n>>\nstream\n<<\n /b 2 0 R\n /a 1 0 R\n>>\nendstream\n".to_vec();
        let len = pdf.len();
        sort_reference_dicts(&mut pdf);
        assert_eq!(pdf.len(), len);
        let text = String::from_utf8(pdf).unwrap();
        assert!(
            text.contains("      /xo0 7 0 R\n      /xo1 9 0 R\n"),
            "{text}"
        );
        // Stream content is left alone.
        assert!(text.contains(" /b 2 0 R\n /a 1 0 R\n"), "{text}");
    }
}
