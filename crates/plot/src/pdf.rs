//! PDF output (feature `pdf`): the figure's SVG converted by svg2pdf, its text laid out with
//! DejaVu Sans from the `dejavu` crate, the same font the PNGs use, and no other: no system
//! font is looked up, so a PDF is the same on every machine. Text is drawn as glyph outlines
//! (vector, not selectable): svg2pdf writes embedded fonts in hash-map order, which would make
//! the same figure's PDF differ from run to run.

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
    svg2pdf::to_pdf(&tree, conversion, PageOptions::default())
        .map_err(|e| PlotError::Backend(format!("PDF conversion: {e}")))
}
