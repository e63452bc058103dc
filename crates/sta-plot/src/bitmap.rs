//! PNG and GIF files written so that a place that cannot be written is a typed error naming
//! the file ("cannot create x.png: Permission denied (os error 13)"): plotters' own bitmap
//! output reports it as `ImageError(IoError(Os { … }))`.

use std::io::Write;
use std::path::Path;

use image::ImageEncoder;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::PlotError;

fn io_err(path: &Path, source: std::io::Error) -> PlotError {
    PlotError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Draws with `draw` on an RGB canvas of `size` px, encodes it as PNG in memory and writes it
/// to `path` with one checked write.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<BitMapBackend, Shift>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let (w, h) = size;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    draw(BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area())?;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| PlotError::Draw(format!("encoding {}: {e}", path.display())))?;
    std::fs::write(path, png).map_err(|e| io_err(path, e))
}

/// Creates (or empties) `path`, so that a GIF, which plotters writes frame by frame to the
/// file it opens itself, fails on an unwritable place before any drawing, naming the file.
pub fn create(path: &Path) -> Result<(), PlotError> {
    std::fs::File::create(path)
        .and_then(|mut f| f.flush())
        .map_err(|e| io_err(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unwritable_place_names_the_file() {
        let path = Path::new("/nonexistent-sta-dir/x.png");
        let draw = |root: DrawingArea<BitMapBackend, Shift>| {
            root.fill(&WHITE).map_err(crate::error::draw_err)
        };
        let e = write_png(path, (16, 16), draw).unwrap_err().to_string();
        assert!(
            e.starts_with("cannot create /nonexistent-sta-dir/x.png: "),
            "{e}"
        );
        assert!(!e.contains("Os {"), "{e}");
        let e = create(Path::new("/nonexistent-sta-dir/x.gif"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("cannot create /nonexistent-sta-dir/x.gif: "),
            "{e}"
        );
    }

    #[test]
    fn writes_a_png() {
        let path = std::env::temp_dir().join(format!("sta-bitmap-{}.png", std::process::id()));
        write_png(&path, (20, 10), |root| {
            root.fill(&RED).map_err(crate::error::draw_err)
        })
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(&bytes[1..4], b"PNG");
    }
}
