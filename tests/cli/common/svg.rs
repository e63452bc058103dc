//! Reading the SVG files that `sta plot` and `sta animate` write: text is drawn as glyph
//! outlines, so the captions are found through their `aria-label`s.

/// The text of the captions (`aria-label`s) of an SVG, in order.
pub fn labels(svg: &str) -> Vec<&str> {
    svg.split("aria-label=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap_or(s.len())])
        .collect()
}
