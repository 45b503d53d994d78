//! Reading back the texts of an SVG this crate wrote: what a test (or a user's own check of a
//! figure) needs to see that every legend entry is whole and every tick label readable,
//! without golden images.

/// One `<text>` element.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgText {
    /// Its content, trimmed.
    pub text: String,
    /// Anchor position x \[px\] (NaN when absent).
    pub x: f64,
    /// Anchor position y \[px\], growing down the page (NaN when absent).
    pub y: f64,
    /// Font size \[px\] as written (NaN when absent).
    pub font_size: f64,
    /// Anchored at its end (right-aligned, as y-axis tick labels are).
    pub end: bool,
}

/// The `<text>` elements of `svg`, in document order.
pub fn svg_texts(svg: &str) -> Vec<SvgText> {
    let attr = |tag: &str, name: &str| -> f64 {
        let key = format!(" {name}=\"");
        tag.find(&key)
            .and_then(|i| {
                let rest = &tag[i + key.len()..];
                rest[..rest.find('"')?].parse().ok()
            })
            .unwrap_or(f64::NAN)
    };
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let close = t.find('>')?;
            let (tag, body) = (&t[..close], &t[close + 1..]);
            Some(SvgText {
                text: body[..body.find("</text>")?].trim().to_string(),
                x: attr(tag, "x"),
                y: attr(tag, "y"),
                font_size: attr(tag, "font-size"),
                end: tag.contains("text-anchor=\"end\""),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texts_come_back_with_their_position_size_and_anchor() {
        let svg = r#"<svg><text x="10" y="20" font-size="12" text-anchor="end"> 4 </text><text x="1">z</text></svg>"#;
        let t = svg_texts(svg);
        assert_eq!(t.len(), 2);
        assert_eq!(
            (t[0].text.as_str(), t[0].x, t[0].y, t[0].font_size, t[0].end),
            ("4", 10.0, 20.0, 12.0, true)
        );
        assert!(t[1].y.is_nan() && !t[1].end && t[1].text == "z");
    }
}
