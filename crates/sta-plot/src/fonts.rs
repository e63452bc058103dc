//! The font every figure uses, shipped in the crate so that text renders on a bare machine
//! (no fontconfig, no system fonts): DejaVu Sans, embedded with `include_bytes!` and registered
//! with plotters' `ab_glyph` font table under the family names plotters looks up.
//!
//! Call [`ensure_fonts`] (idempotent, thread-safe) before drawing text; every drawing function
//! of this crate does so itself.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The embedded DejaVu Sans TTF (freely licensed; see `assets/LICENSE-DejaVuSans.txt`).
pub static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Family names under which [`DEJAVU_SANS`] is registered: plotters' generic families
/// (`FontFamily::SansSerif`, `Serif`, `Monospace`) and the font's own name.
pub const FAMILIES: [&str; 4] = ["sans-serif", "serif", "monospace", "DejaVu Sans"];

/// Registers the embedded font with plotters (once per process) for every style in
/// [`FAMILIES`], so any `TextStyle` built from those families renders.
///
/// Returns `false` only if the embedded font failed to parse, which the crate's tests rule out.
pub fn ensure_fonts() -> bool {
    static DONE: OnceLock<bool> = OnceLock::new();
    *DONE.get_or_init(|| {
        let mut ok = true;
        for family in FAMILIES {
            for style in [
                FontStyle::Normal,
                FontStyle::Bold,
                FontStyle::Italic,
                FontStyle::Oblique,
            ] {
                ok &= plotters::style::register_font(family, style, DEJAVU_SANS).is_ok();
            }
        }
        ok
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    #[test]
    fn embedded_font_registers_and_renders_text_on_a_bitmap() {
        assert!(ensure_fonts());
        let (w, h) = (120u32, 40u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.draw(&Text::new(
                "θ (deg)",
                (5, 5),
                ("sans-serif", 20).into_font(),
            ))
            .expect("text renders");
            root.present().unwrap();
        }
        assert!(buf.iter().any(|&b| b < 128), "some pixels were inked");
    }
}
