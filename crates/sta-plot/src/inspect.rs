//! Reading a rendered picture back to measure what a reader sees: the height of its lines of
//! text from the rows their glyphs ink, ink in the outer margin (something clipped or touching
//! the frame), and the thickness of a curve where it runs flat. The regression tests of every
//! picture (`sta plot`, `sta animate`, `sta figures`) measure these instead of comparing bytes;
//! nothing here depends on how the picture was drawn.

use std::path::Path;

use crate::error::PlotError;

/// An RGB picture, row by row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picture {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width × height` pixels of 3 bytes, rows from the top.
    pub rgb: Vec<u8>,
}

fn read_err(path: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(format!("reading {}: {e}", path.display()))
}

impl Picture {
    /// Reads a PNG file.
    ///
    /// # Errors
    /// [`PlotError::Draw`] naming the file when it cannot be read or decoded.
    pub fn read_png(path: &Path) -> Result<Picture, PlotError> {
        let img = image::open(path).map_err(|e| read_err(path, e))?.to_rgb8();
        Ok(Picture {
            width: img.width(),
            height: img.height(),
            rgb: img.into_raw(),
        })
    }

    /// Reads every frame of a GIF file, each composed onto the frames before it.
    ///
    /// # Errors
    /// [`PlotError::Draw`] naming the file when it cannot be read or decoded.
    pub fn read_gif_frames(path: &Path) -> Result<Vec<Picture>, PlotError> {
        let file = std::fs::File::open(path).map_err(|e| read_err(path, e))?;
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(file).map_err(|e| read_err(path, e))?;
        let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
        let mut canvas = vec![255u8; (w * h * 3) as usize];
        let mut frames = Vec::new();
        while let Some(frame) = decoder.read_next_frame().map_err(|e| read_err(path, e))? {
            let (fl, ft) = (u32::from(frame.left), u32::from(frame.top));
            let (fw, fh) = (u32::from(frame.width), u32::from(frame.height));
            for y in 0..fh.min(h.saturating_sub(ft)) {
                for x in 0..fw.min(w.saturating_sub(fl)) {
                    let s = ((y * fw + x) * 4) as usize;
                    if frame.buffer[s + 3] == 0 {
                        continue;
                    }
                    let d = (((ft + y) * w + fl + x) * 3) as usize;
                    canvas[d..d + 3].copy_from_slice(&frame.buffer[s..s + 3]);
                }
            }
            frames.push(Picture {
                width: w,
                height: h,
                rgb: canvas.clone(),
            });
        }
        Ok(frames)
    }

    /// The pixel at column `x`, row `y`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 3) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The part `[x0, x1) × [y0, y1)` (clamped to the picture).
    pub fn crop(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> Picture {
        let (x1, y1) = (x1.min(self.width), y1.min(self.height));
        let (x0, y0) = (x0.min(x1), y0.min(y1));
        let mut rgb = Vec::with_capacity(((x1 - x0) * (y1 - y0) * 3) as usize);
        for y in y0..y1 {
            for x in x0..x1 {
                rgb.extend(self.pixel(x, y));
            }
        }
        Picture {
            width: x1 - x0,
            height: y1 - y0,
            rgb,
        }
    }

    /// The lines of text, top to bottom, as `(first row, height)` in px: runs of consecutive
    /// rows that hold a pixel at least as dark as `dark` in every channel (text is drawn in
    /// black or dark grey, curves and grid lines in colours or light grey).
    pub fn text_lines(&self, dark: u8) -> Vec<(u32, u32)> {
        let inked = |y: u32| (0..self.width).any(|x| self.pixel(x, y).iter().all(|&c| c <= dark));
        let mut lines = Vec::new();
        let mut start = None;
        for y in 0..=self.height {
            match (y < self.height && inked(y), start) {
                (true, None) => start = Some(y),
                (false, Some(s)) => {
                    lines.push((s, y - s));
                    start = None;
                }
                _ => {}
            }
        }
        lines
    }

    /// Pixels within `band` px of the picture's edge that are not white: 0 when nothing
    /// touches the frame.
    pub fn margin_ink(&self, band: u32) -> usize {
        let mut n = 0;
        for y in 0..self.height {
            for x in 0..self.width {
                let edge =
                    x < band || y < band || x + band >= self.width || y + band >= self.height;
                if edge && self.pixel(x, y) != [255, 255, 255] {
                    n += 1;
                }
            }
        }
        n
    }

    /// A curve drawn in `colour`: `(thinnest, gaps)`, the fewest pixels of that colour in one
    /// column over the columns it crosses (its thickness where it runs flat) and the columns
    /// between its first and last without any (breaks that make a solid line look dotted);
    /// `None` when no pixel has the colour.
    pub fn line_thickness(&self, colour: [u8; 3]) -> Option<(u32, usize)> {
        let counts: Vec<u32> = (0..self.width)
            .map(|x| {
                (0..self.height)
                    .filter(|&y| self.pixel(x, y) == colour)
                    .count() as u32
            })
            .collect();
        let first = counts.iter().position(|&c| c > 0)?;
        let last = counts.iter().rposition(|&c| c > 0)?;
        let span = &counts[first..=last];
        let thinnest = span.iter().copied().filter(|&c| c > 0).min()?;
        Some((thinnest, span.iter().filter(|&&c| c == 0).count()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LineChart, LineStyle, Panel, Series};

    fn chart_png(chart: &LineChart, name: &str) -> Picture {
        let path =
            std::env::temp_dir().join(format!("sta-inspect-{name}-{}.png", std::process::id()));
        chart.write_png(&path).unwrap();
        let p = Picture::read_png(&path).unwrap();
        std::fs::remove_file(&path).ok();
        p
    }

    #[test]
    fn measures_text_margins_and_lines() {
        // a flat solid line at y = 0 and a sloped dashed one above it, in a small panel
        let x: Vec<f64> = (0..400).map(|i| i as f64 / 399.0).collect();
        let flat = vec![0.0; x.len()];
        let sloped: Vec<f64> = x.iter().map(|v| 1.0 + v).collect();
        let colour = crate::PALETTE[0];
        let chart = LineChart::single(
            Panel::new("(a) title", "t (s)", "y (m)")
                .with(Series::from_xy("", &x, &flat).color(colour))
                .with(Series::from_xy("", &x, &sloped).style(LineStyle::Dashed))
                .y_range(-1.0, 2.5),
        )
        .size(400, 300);
        let p = chart_png(&chart, "flat");
        assert_eq!((p.width, p.height), (400, 300));
        let lines = p.text_lines(90);
        assert!(lines.len() >= 2, "{lines:?}");
        assert!(lines[0].1 >= 12, "the title is {} px high", lines[0].1);
        let (thinnest, gaps) = p.line_thickness([colour.0, colour.1, colour.2]).unwrap();
        assert!(thinnest >= 2 && gaps == 0, "{thinnest} px, {gaps} gaps");
        assert_eq!(p.margin_ink(3), 0);
        assert!(p.line_thickness([1, 2, 3]).is_none());
        let c = p.crop(10, 20, 30, 25);
        assert_eq!((c.width, c.height, c.rgb.len()), (20, 5, 300));
    }
}
