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

    /// The inked columns and rows of `text` drawn at 40 px: `(width, first row, last row)`.
    fn ink_box(text: &str) -> (usize, usize, usize) {
        let (w, h) = (80u32, 60u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            root.draw(&Text::new(text, (10, 5), ("sans-serif", 40).into_font()))
                .unwrap();
            root.present().unwrap();
        }
        let dark = |x: u32, y: u32| buf[((y * w + x) * 3) as usize] < 128;
        let cols = (0..w).filter(|&x| (0..h).any(|y| dark(x, y))).count();
        let rows: Vec<u32> = (0..h).filter(|&y| (0..w).any(|x| dark(x, y))).collect();
        (cols, rows[0] as usize, *rows.last().unwrap() as usize)
    }

    #[test]
    fn the_true_minus_has_a_glyph_as_wide_as_a_digit_on_the_digits_middle() {
        use ab_glyph::Font;
        let font = ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).unwrap();
        assert_ne!(
            font.glyph_id(crate::ticks::MINUS).0,
            0,
            "U+2212 is in the font"
        );
        assert!(ensure_fonts());
        let (minus, top, bottom) = ink_box("\u{2212}");
        let (hyphen, _, _) = ink_box("-");
        let (digit, digit_top, digit_bottom) = ink_box("8");
        // DejaVu's minus is a digit's width; the hyphen under half of it
        assert!(minus as f64 > 0.8 * digit as f64, "{minus} vs {digit}");
        assert!((hyphen as f64) < 0.6 * minus as f64, "{hyphen} vs {minus}");
        // a bar, level with the middle of the digits
        assert!(bottom - top <= 4, "{top}..{bottom}");
        let middle = (digit_top + digit_bottom) / 2;
        assert!(
            top <= middle + 2 && bottom + 2 >= middle,
            "{top}..{bottom} vs {middle}"
        );
    }
}
