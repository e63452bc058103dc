//! SVG files whose text is drawn as outlines of the embedded DejaVu Sans ([`crate::fonts`]), so
//! a figure looks the same in every viewer and on a machine without that font: plotters' SVG
//! backend writes `<text font-family="sans-serif">`, and [`text_to_paths`] replaces each such
//! element by a `<path>` of its glyphs (kerned, anchored and rotated as plotters asked).

use std::path::Path;

use ab_glyph::{Font, FontRef, OutlineCurve, PxScale, ScaleFont};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::PlotError;
use crate::fonts::DEJAVU_SANS;

/// Draws with `draw` on an SVG canvas of `size` px and writes it to `path`, text as paths.
pub fn write_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(root)?;
    }
    let out = text_to_paths(&svg)?;
    std::fs::write(path, out).map_err(|source| PlotError::Io {
        path: path.display().to_string(),
        source,
    })
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// Replaces every `<text>` element of plotters' SVG output by the outline of its glyphs.
pub fn text_to_paths(svg: &str) -> Result<String, PlotError> {
    let font = FontRef::try_from_slice(DEJAVU_SANS)
        .map_err(|e| PlotError::Draw(format!("embedded font: {e}")))?;
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        out.push_str(&rest[..start]);
        let after = &rest[start..];
        let open_end = after
            .find('>')
            .ok_or_else(|| PlotError::Draw("malformed SVG text element".into()))?;
        let tag = &after[..open_end];
        let close = after
            .find("</text>")
            .ok_or_else(|| PlotError::Draw("unclosed SVG text element".into()))?;
        let escaped = after[open_end + 1..close].trim_matches('\n');
        out.push_str(&glyph_path(&font, tag, &unescape(escaped), escaped));
        rest = &after[close + "</text>".len()..];
    }
    out.push_str(rest);
    Ok(out)
}

fn glyph_path(font: &FontRef<'_>, tag: &str, text: &str, escaped: &str) -> String {
    let num = |name: &str, default: f32| {
        attr(tag, name)
            .and_then(|v| v.parse::<f32>().ok())
            .unwrap_or(default)
    };
    let (x, y, size) = (num("x", 0.0), num("y", 0.0), num("font-size", 12.0));
    let units = font.units_per_em().unwrap_or(2048.0);
    let k = size / units;
    // plotters' vertical anchors, in em / ex of the font
    let x_height = 0.547 * size;
    let baseline = match attr(tag, "dy") {
        Some("0.76em") => y + 0.76 * size,
        Some("0.5ex") => y + 0.5 * x_height,
        Some("-0.5ex") => y - 0.5 * x_height,
        _ => y,
    };
    let scaled = font.as_scaled(PxScale::from(units));
    let mut advance = Vec::with_capacity(text.len());
    let mut pen = 0.0f32;
    let mut prev = None;
    for ch in text.chars() {
        let id = font.glyph_id(ch);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        advance.push((id, pen));
        pen += scaled.h_advance(id);
        prev = Some(id);
    }
    let width = pen * k;
    let x0 = match attr(tag, "text-anchor") {
        Some("middle") => x - 0.5 * width,
        Some("end") => x - width,
        _ => x,
    };
    let mut d = String::new();
    for (id, at) in advance {
        let Some(outline) = font.outline(id) else {
            continue;
        };
        let px = |p: ab_glyph::Point| (x0 + (at + p.x) * k, baseline - p.y * k);
        let mut last: Option<(f32, f32)> = None;
        for c in &outline.curves {
            let (start, seg) = match c {
                OutlineCurve::Line(a, b) => (px(*a), format!("L{:.2} {:.2}", px(*b).0, px(*b).1)),
                OutlineCurve::Quad(a, c1, b) => (
                    px(*a),
                    format!(
                        "Q{:.2} {:.2} {:.2} {:.2}",
                        px(*c1).0,
                        px(*c1).1,
                        px(*b).0,
                        px(*b).1
                    ),
                ),
                OutlineCurve::Cubic(a, c1, c2, b) => (
                    px(*a),
                    format!(
                        "C{:.2} {:.2} {:.2} {:.2} {:.2} {:.2}",
                        px(*c1).0,
                        px(*c1).1,
                        px(*c2).0,
                        px(*c2).1,
                        px(*b).0,
                        px(*b).1
                    ),
                ),
            };
            let end = match c {
                OutlineCurve::Line(_, b) | OutlineCurve::Quad(_, _, b) => px(*b),
                OutlineCurve::Cubic(_, _, _, b) => px(*b),
            };
            let joined =
                last.is_some_and(|l| (l.0 - start.0).abs() < 1e-3 && (l.1 - start.1).abs() < 1e-3);
            if !joined {
                if last.is_some() {
                    d.push('Z');
                }
                d.push_str(&format!("M{:.2} {:.2}", start.0, start.1));
            }
            d.push_str(&seg);
            last = Some(end);
        }
        if last.is_some() {
            d.push('Z');
        }
    }
    // the text itself stays in the file, for search and screen readers
    let label = escaped.replace('"', "&quot;");
    let mut el = format!("<path aria-label=\"{label}\" d=\"{d}\"");
    for name in ["fill", "opacity", "transform"] {
        if let Some(v) = attr(tag, name) {
            el.push_str(&format!(" {name}=\"{v}\""));
        }
    }
    el.push_str("/>");
    el
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_becomes_a_path_with_its_colour_and_rotation() {
        let svg = r##"<svg><text x="10" y="20" dy="0.76em" text-anchor="middle" font-family="sans-serif" font-size="12" opacity="1" fill="#FF0000" transform="rotate(270, 10, 20)">θ &amp; x
</text><rect/></svg>"##;
        let out = text_to_paths(svg).unwrap();
        assert!(!out.contains("<text"), "{out}");
        assert!(out.contains(" d=\"M") && out.contains("fill=\"#FF0000\""));
        assert!(out.contains("aria-label=\"θ &amp; x\""));
        assert!(out.contains("rotate(270, 10, 20)") && out.ends_with("<rect/></svg>"));
    }
}
