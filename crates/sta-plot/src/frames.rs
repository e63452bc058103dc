//! The frame machinery every animation of `sta` shares: a drawing that can draw its frame i
//! ([`Animated::draw_frame`]) is written as an animated GIF, an animated SVG (SMIL) or a strip
//! of frames (SVG, PNG), with the held final frames and the cells of a fall, whatever it draws
//! (the planar [`crate::Scene`] of `docs/theory.md` (T1.1), the 2-D crane's
//! [`crate::Crane2dScene`] of (T11.30)).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::animation::{
    fell_text, frame_font, AnimationSettings, BORDER, MIN_TEXT_PX, STOP, TEXT_PX,
};
use crate::error::{draw_err, PlotError};
use crate::fonts::ensure_fonts;

/// A sampled move drawn frame by frame.
pub trait Animated {
    /// Number of samples (frames before the held ones).
    fn samples(&self) -> usize;

    /// When the load fell, s: the samples end there.
    fn fell_at(&self) -> Option<f64>;

    /// Checks that the data can be drawn (one entry per instant, finite values).
    fn validate(&self) -> Result<(), PlotError>;

    /// Draws frame `i` into `area`, which it fills.
    fn draw_frame<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
    ) -> Result<(), PlotError>;

    /// The sample index shown by each GIF frame (the last one repeated `hold` times).
    fn frame_indices(&self, hold: usize) -> Vec<usize> {
        let n = self.samples();
        let mut v: Vec<usize> = (0..n).collect();
        v.extend(std::iter::repeat_n(n.saturating_sub(1), hold));
        v
    }

    /// Writes an animated GIF, one frame per sample (plus the held final frames), looping.
    fn write_gif(&self, path: &Path, settings: &AnimationSettings) -> Result<(), PlotError> {
        self.validate()?;
        if !(settings.fps.is_finite() && settings.fps > 0.0 && settings.fps <= 100.0) {
            return Err(PlotError::InvalidInput(format!(
                "animation: fps = {} must be in (0, 100]",
                sta_core::number_text(settings.fps)
            )));
        }
        let delay = (1000.0 / settings.fps).round().max(10.0) as u32;
        crate::bitmap::create(path)?;
        let root = BitMapBackend::gif(path, settings.size, delay)
            .map_err(draw_err)?
            .into_drawing_area();
        for i in self.frame_indices(settings.hold_frames) {
            self.draw_frame(&root, i)?;
            root.present().map_err(draw_err)?;
        }
        Ok(())
    }

    /// Draws a strip of `frames` evenly chosen frames (first and last included) in `cols`
    /// columns into `root`, each in a border. A scene that ends in a fall has fewer samples
    /// than frames asked for: each sample gets its cell, and the cells left say when the
    /// pendulum fell, so that the strip never silently shows fewer frames.
    fn draw_strip<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        frames: usize,
        cols: usize,
    ) -> Result<(), PlotError> {
        self.validate()?;
        ensure_fonts();
        let n = self.samples();
        let (cells, cols) = self.strip_layout(frames, cols);
        let shown = cells.min(n);
        root.fill(&WHITE).map_err(draw_err)?;
        for (k, cell) in root
            .split_evenly((cells.div_ceil(cols), cols))
            .iter()
            .enumerate()
            .take(cells)
        {
            let (w, h) = cell.dim_in_pixel();
            // the border inside the cell, so that neighbours share no pixel of it
            let inner = cell.margin(2, 2, 2, 2);
            if k < shown {
                let i = if shown == 1 {
                    n - 1
                } else if shown < frames {
                    k
                } else {
                    (k * (n - 1) + (shown - 1) / 2) / (shown - 1)
                };
                self.draw_frame(&inner, i)?;
            } else {
                let scale = (w as f64 / 480.0).clamp(0.4, 4.0);
                let size = (TEXT_PX * scale).max(MIN_TEXT_PX);
                let note = match self.fell_at() {
                    Some(t) => format!("{}: no frame after it", fell_text(t)),
                    None => "no frame".to_string(),
                };
                let lines = [note, format!("({shown} of the {frames} frames drawn)")];
                for (j, line) in lines.iter().enumerate() {
                    cell.draw(&Text::new(
                        line.clone(),
                        (
                            w as i32 / 2,
                            h as i32 / 2 + ((j as f64 - 0.5) * 1.4 * size) as i32,
                        ),
                        TextStyle::from(frame_font(size))
                            .color(&STOP)
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(draw_err)?;
                }
            }
            cell.draw(&Rectangle::new(
                [(0, 0), (w as i32 - 1, h as i32 - 1)],
                BORDER.stroke_width(1),
            ))
            .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)
    }

    /// Size in px of a strip of `frames` frames of `frame_size` in `cols` columns.
    fn strip_size(&self, frames: usize, cols: usize, frame_size: (u32, u32)) -> (u32, u32) {
        let (frames, cols) = self.strip_layout(frames, cols);
        (
            frame_size.0 * cols as u32,
            frame_size.1 * frames.div_ceil(cols) as u32,
        )
    }

    /// The cells of a strip of `frames` frames in `cols` columns: one per frame asked for when
    /// the scene ends in a fall (the cells without a sample say so), else at most one per
    /// sample.
    fn strip_layout(&self, frames: usize, cols: usize) -> (usize, usize) {
        let n = self.samples().max(1);
        let cells = match self.fell_at() {
            Some(_) => frames.max(1),
            None => frames.clamp(1, n),
        };
        (cells, cols.clamp(1, cells))
    }

    /// Frames of a strip of `frames` that show a sample: fewer than asked for when the
    /// pendulum fell before the last of them.
    fn strip_frames_shown(&self, frames: usize) -> usize {
        self.strip_layout(frames, 1).0.min(self.samples())
    }

    /// Writes an animated SVG (SMIL): one group per sample, each visible for one frame at
    /// `settings.fps`, the last one held for `settings.hold_frames` frames, looping. Viewers
    /// without SMIL show the first frame.
    fn write_svg_smil(&self, path: &Path, settings: &AnimationSettings) -> Result<(), PlotError> {
        self.validate()?;
        if !(settings.fps.is_finite() && settings.fps > 0.0 && settings.fps <= 100.0) {
            return Err(PlotError::InvalidInput(format!(
                "animation: fps = {} must be in (0, 100]",
                sta_core::number_text(settings.fps)
            )));
        }
        let (w, h) = settings.size;
        let n = self.samples();
        let slots = n + settings.hold_frames;
        let total = slots as f64 / settings.fps;
        let mut out = format!(
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n"
        );
        for i in 0..n {
            let mut frame = String::new();
            {
                let root = SVGBackend::with_string(&mut frame, (w, h)).into_drawing_area();
                self.draw_frame(&root, i)?;
                root.present().map_err(draw_err)?;
            }
            let frame = crate::svg_text::text_to_paths(&frame)?;
            let body_start = frame
                .find("<svg")
                .and_then(|s| frame[s..].find('>').map(|e| s + e + 1))
                .unwrap_or(0);
            let body_end = frame.rfind("</svg>").unwrap_or(frame.len());
            let (a, b) = (i as f64 / slots as f64, (i + 1) as f64 / slots as f64);
            let timing = match (i == 0, i + 1 == n) {
                (true, true) => String::new(),
                (true, false) => format!("values=\"visible;hidden\" keyTimes=\"0;{b:.6}\""),
                (false, true) => format!("values=\"hidden;visible\" keyTimes=\"0;{a:.6}\""),
                (false, false) => {
                    format!("values=\"hidden;visible;hidden\" keyTimes=\"0;{a:.6};{b:.6}\"")
                }
            };
            let visibility = if i == 0 { "visible" } else { "hidden" };
            out.push_str(&format!("<g visibility=\"{visibility}\">"));
            if !timing.is_empty() {
                out.push_str(&format!(
                    "<animate attributeName=\"visibility\" {timing} dur=\"{total:.6}s\" \
                     calcMode=\"discrete\" repeatCount=\"indefinite\"/>"
                ));
            }
            out.push_str(&frame[body_start..body_end]);
            out.push_str("</g>\n");
        }
        out.push_str("</svg>\n");
        std::fs::write(path, out).map_err(|source| PlotError::Io {
            path: path.display().to_string(),
            source,
        })
    }

    /// Writes an SVG strip of frames ([`Scene::draw_strip`](crate::Scene::draw_strip)), text as paths.
    fn write_svg_strip(
        &self,
        path: &Path,
        frames: usize,
        cols: usize,
        frame_size: (u32, u32),
    ) -> Result<(), PlotError> {
        self.validate()?;
        let size = self.strip_size(frames, cols, frame_size);
        crate::svg_text::write_svg(path, size, |root| self.draw_strip(&root, frames, cols))
    }

    /// Writes a PNG strip of frames ([`Scene::draw_strip`](crate::Scene::draw_strip)).
    fn write_png_strip(
        &self,
        path: &Path,
        frames: usize,
        cols: usize,
        frame_size: (u32, u32),
    ) -> Result<(), PlotError> {
        self.validate()?;
        let size = self.strip_size(frames, cols, frame_size);
        crate::bitmap::write_png(path, size, |root| self.draw_strip(&root, frames, cols))
    }
}
