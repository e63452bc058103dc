//! The 2-D crane drawn frame by frame (`docs/theory.md` §11.2): a top view of the x–y plane —
//! the trolley's path, the trolley, the rope and the load's projection, the start and the
//! target — beside a side view in the vertical plane along the move — the rail, the trolley,
//! the rope and the load — each with its own scale bar, under the frame's title and readout.
//! The load is placed by (T11.30), `r − r0 = (l sin α cos β, l sin β, −l cos α cos β)`, and the
//! side view projects it on the line of the move by (T11.43).
//!
//! A [`Crane2dScene`] is only sampled data, drawn through the frame machinery every animation
//! shares ([`crate::Animated`]: GIF, SMIL, strips).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::animation::{fell_text, frame_font, header, nice, scale_bar, Header, BOB_LAST, STOP};
use crate::error::{draw_err, PlotError};
use crate::fonts::ensure_fonts;

/// The trolley's colour (the planar cart's).
const TROLLEY: RGBColor = RGBColor(0, 114, 178);
/// The colour of the rail, the planned path and the start mark.
const GUIDE: RGBColor = RGBColor(160, 160, 160);
/// The rope's colour.
const ROPE: RGBColor = RGBColor(40, 40, 40);

/// A sampled 2-D move to draw.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Crane2dScene {
    /// Title drawn on every frame.
    pub title: String,
    /// Instants, s.
    pub t: Vec<f64>,
    /// The trolley's position `(x0, y0)` at each instant, m.
    pub trolley: Vec<[f64; 2]>,
    /// The swing `(α, β)` at each instant, rad (the Cardan angles of (T11.30)).
    pub swing: Vec<[f64; 2]>,
    /// The rope's length, m.
    pub rope_length: f64,
    /// Where the trolley is to end, `(x, y)`, m.
    pub target: [f64; 2],
    /// The readout of each frame (time, α, β, Θ).
    pub captions: Vec<String>,
    /// When the load fell, s: the samples end there, and the last frame says so.
    pub fell_at: Option<f64>,
}

/// A world box `(x0, x1, y0, y1)`, m.
type Window = (f64, f64, f64, f64);

/// The box of `points`, m.
fn bounds(points: impl Iterator<Item = (f64, f64)>) -> Window {
    points.fold(
        (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
        |(x0, x1, y0, y1), (x, y)| (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
    )
}

/// `content` grown by `pad` m on every side.
fn padded(content: Window, pad: f64) -> Window {
    let (x0, x1, y0, y1) = content;
    (x0 - pad, x1 + pad, y0 - pad, y1 + pad)
}

/// Maps world points of `content` into a drawing of `size` px with equal scales and `margin`
/// px clear on every side: `(metres per px, the window shown)`.
fn window(content: Window, size: (u32, u32), margin: f64) -> (f64, Window) {
    let (x0, x1, y0, y1) = content;
    let (w, h) = (f64::from(size.0), f64::from(size.1));
    let per_px = ((x1 - x0) / (w - 2.0 * margin).max(1.0))
        .max((y1 - y0) / (h - 2.0 * margin).max(1.0))
        .max(f64::MIN_POSITIVE);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hw, hh) = (0.5 * w * per_px, 0.5 * h * per_px);
    (per_px, (cx - hw, cx + hw, cy - hh, cy + hh))
}

/// A straight line of `width` px from `a` to `b` as a filled band: plotters' wide strokes thin
/// out to a pixel on a line near the vertical, which a rope that hangs almost still is.
fn band<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    width: f64,
    colour: RGBColor,
) -> Result<(), PlotError> {
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy);
    if len < 1.0 {
        return Ok(());
    }
    let (nx, ny) = (-dy / len * 0.5 * width, dx / len * 0.5 * width);
    let at = |p: (i32, i32), s: f64| {
        (
            (f64::from(p.0) + s * nx).round() as i32,
            (f64::from(p.1) + s * ny).round() as i32,
        )
    };
    area.draw(&Polygon::new(
        vec![at(a, 1.0), at(b, 1.0), at(b, -1.0), at(a, -1.0)],
        colour.filled(),
    ))
    .map_err(draw_err)
}

impl Crane2dScene {
    /// The load relative to the trolley at sample `i`, m: `(x, y, z)` of (T11.30).
    fn offset(&self, i: usize) -> [f64; 3] {
        let [a, b] = self.swing[i];
        let l = self.rope_length;
        [l * a.sin() * b.cos(), l * b.sin(), -l * a.cos() * b.cos()]
    }

    /// The unit vector along the move, from the first trolley position to the target (x for
    /// a move of zero length).
    fn along(&self) -> [f64; 2] {
        let [sx, sy] = self.trolley[0];
        let (dx, dy) = (self.target[0] - sx, self.target[1] - sy);
        let d = dx.hypot(dy);
        if d > 0.0 {
            [dx / d, dy / d]
        } else {
            [1.0, 0.0]
        }
    }

    /// The side view's point of the trolley and of the load at sample `i`: the distance along
    /// the move from the start and the height, m.
    fn side(&self, i: usize) -> ((f64, f64), (f64, f64)) {
        let u = self.along();
        let [sx, sy] = self.trolley[0];
        let [x, y] = self.trolley[i];
        let s = (x - sx) * u[0] + (y - sy) * u[1];
        let [ox, oy, oz] = self.offset(i);
        ((s, 0.0), (s + ox * u[0] + oy * u[1], oz))
    }

    /// Checks that every per-sample list has one entry per instant and that the data is finite.
    pub fn validate(&self) -> Result<(), PlotError> {
        let n = self.t.len();
        let bad = |what: &str| Err(PlotError::InvalidInput(format!("2-D animation: {what}")));
        if n == 0 {
            return bad("no samples");
        }
        if self.trolley.len() != n || self.swing.len() != n || self.captions.len() != n {
            return bad("trolley positions, swings and captions need one entry per instant");
        }
        if !(self.rope_length.is_finite() && self.rope_length > 0.0) {
            return bad("the rope needs a positive length");
        }
        if self.fell_at.is_some_and(|t| !t.is_finite()) {
            return bad("the time of a fall must be finite");
        }
        let finite = |v: &f64| v.is_finite();
        if !self.t.iter().all(finite)
            || !self.trolley.iter().flatten().all(finite)
            || !self.swing.iter().flatten().all(finite)
            || !self.target.iter().all(finite)
        {
            return bad("non-finite samples");
        }
        Ok(())
    }

    /// Draws frame `i` into `area`: the header, then the top view on the left and the side
    /// view on the right.
    pub fn draw_frame<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
    ) -> Result<(), PlotError> {
        ensure_fonts();
        self.validate()?;
        let i = i.min(self.t.len() - 1);
        let (w, h) = area.dim_in_pixel();
        let head = header(area, &self.title, &self.captions[i])?;
        let top = (head.y as u32).min(h.saturating_sub(4 * head.caption_px as u32 + 8));
        let (_, below) = area.split_vertically(top);
        let (left, right) = below.split_horizontally(w / 2);
        let fell = self.fell_at.filter(|_| i + 1 == self.t.len());
        self.draw_top(&left, i, &head)?;
        self.draw_side(&right, i, &head, fell)
    }

    /// A view's label band, its body and its foot (the scale bar), and the label drawn.
    #[allow(clippy::type_complexity)]
    fn panel<DB: DrawingBackend>(
        area: &DrawingArea<DB, Shift>,
        label: &str,
        colour: RGBColor,
        head: &Header,
    ) -> Result<(DrawingArea<DB, Shift>, DrawingArea<DB, Shift>), PlotError> {
        let (_, h) = area.dim_in_pixel();
        let band = (1.4 * head.caption_px) as u32;
        let foot = (2.0 * head.caption_px) as u32;
        area.draw(&Text::new(
            label.to_string(),
            (head.margin as i32, (0.2 * head.caption_px) as i32),
            frame_font(head.caption_px).color(&colour),
        ))
        .map_err(draw_err)?;
        let (_, rest) = area.split_vertically(band);
        let (body, foot_area) = rest.split_vertically(h.saturating_sub(band + foot));
        Ok((body, foot_area))
    }

    /// The scale bar of a view drawn at `per_px` m per px, about a third of `span` m.
    fn bar<DB: DrawingBackend>(
        foot: &DrawingArea<DB, Shift>,
        per_px: f64,
        span: f64,
        head: &Header,
    ) -> Result<(), PlotError> {
        let metres = nice(span / 3.0);
        let px = (metres / per_px).round() as i32;
        let (_, fh) = foot.dim_in_pixel();
        scale_bar(
            foot,
            (head.margin as i32, fh as i32 / 2),
            metres,
            px,
            head.caption_px,
            head.scale,
        )
    }

    /// The top view: the x–y plane seen from above, y upwards.
    fn draw_top<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
        head: &Header,
    ) -> Result<(), PlotError> {
        let (body, foot) = Self::panel(area, "top view (x–y)", RGBColor(40, 40, 40), head)?;
        let load = |k: usize| {
            let [x, y] = self.trolley[k];
            let [ox, oy, _] = self.offset(k);
            (x + ox, y + oy)
        };
        let points = (0..self.t.len())
            .flat_map(|k| [(self.trolley[k][0], self.trolley[k][1]), load(k)])
            .chain([(self.target[0], self.target[1])]);
        let content = bounds(points);
        let span = (content.1 - content.0).max(content.3 - content.2);
        let span = if span > 0.0 { span } else { self.rope_length };
        let size = body.dim_in_pixel();
        // the trolley's square and the target's cross reach 8 px past their points
        let (per_px, (x0, _, _, y1)) = window(
            padded(content, 0.04 * span),
            size,
            head.margin + 8.0 * head.scale,
        );
        let to_px = |(x, y): (f64, f64)| -> (i32, i32) {
            (
                ((x - x0) / per_px).round() as i32,
                ((y1 - y) / per_px).round() as i32,
            )
        };
        let thin = (2.0 * head.scale).round().max(2.0) as u32;
        let path: Vec<(i32, i32)> = self.trolley.iter().map(|p| to_px((p[0], p[1]))).collect();
        body.draw(&PathElement::new(path.clone(), GUIDE.stroke_width(thin)))
            .map_err(draw_err)?;
        body.draw(&PathElement::new(
            path[..=i].to_vec(),
            TROLLEY.stroke_width(thin),
        ))
        .map_err(draw_err)?;
        let r = (5.0 * head.scale).round().max(3.0) as i32;
        body.draw(&Circle::new(path[0], r, GUIDE.filled()))
            .map_err(draw_err)?;
        let (tx, ty) = to_px((self.target[0], self.target[1]));
        let arm = (7.0 * head.scale).round().max(5.0) as i32;
        for (a, b) in [
            ((tx - arm, ty - arm), (tx + arm, ty + arm)),
            ((tx - arm, ty + arm), (tx + arm, ty - arm)),
        ] {
            body.draw(&PathElement::new(vec![a, b], STOP.stroke_width(thin)))
                .map_err(draw_err)?;
        }
        let (cx, cy) = path[i];
        let half = (6.0 * head.scale).round().max(4.0) as i32;
        body.draw(&Rectangle::new(
            [(cx - half, cy - half), (cx + half, cy + half)],
            TROLLEY.filled(),
        ))
        .map_err(draw_err)?;
        let at = to_px(load(i));
        band(&body, (cx, cy), at, 2.0 * head.scale.max(1.0), ROPE)?;
        body.draw(&Circle::new(at, r, BOB_LAST.filled()))
            .map_err(draw_err)?;
        Self::bar(&foot, per_px, span, head)
    }

    /// The side view: the vertical plane along the move, the distance from the start to the
    /// right and the height upwards; on the frame of a fall, the fall instead of its label.
    fn draw_side<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
        head: &Header,
        fell: Option<f64>,
    ) -> Result<(), PlotError> {
        let (label, colour) = match fell {
            Some(t) => (fell_text(t), STOP),
            None => ("side view along the move".to_string(), RGBColor(40, 40, 40)),
        };
        let (body, foot) = Self::panel(area, &label, colour, head)?;
        let l = self.rope_length;
        let [sx, sy] = self.trolley[0];
        let u = self.along();
        let goal = (self.target[0] - sx) * u[0] + (self.target[1] - sy) * u[1];
        let (cw, ch) = (0.16 * l, 0.07 * l);
        let points = (0..self.t.len())
            .flat_map(|k| {
                let ((s, z), load) = self.side(k);
                [
                    (s - 0.5 * cw, z + 0.5 * ch),
                    (s + 0.5 * cw, z - 0.5 * ch),
                    load,
                ]
            })
            .chain([(0.0, 0.0), (goal, 0.0)]);
        let content = bounds(points);
        let span = (content.1 - content.0).max(content.3 - content.2);
        let size = body.dim_in_pixel();
        let (per_px, (x0, x1, _, y1)) = window(
            padded(content, 0.03 * span),
            size,
            head.margin + 5.0 * head.scale,
        );
        let to_px = |(x, y): (f64, f64)| -> (i32, i32) {
            (
                ((x - x0) / per_px).round() as i32,
                ((y1 - y) / per_px).round() as i32,
            )
        };
        let thin = (2.0 * head.scale).round().max(2.0) as u32;
        // the rail, within the view's margins, and the start and target marks on it
        let inset = head.margin * per_px;
        body.draw(&PathElement::new(
            vec![to_px((x0 + inset, 0.0)), to_px((x1 - inset, 0.0))],
            GUIDE.stroke_width(thin),
        ))
        .map_err(draw_err)?;
        for (m, colour) in [(0.0, GUIDE), (goal, STOP)] {
            body.draw(&PathElement::new(
                vec![to_px((m, -0.9 * ch)), to_px((m, 0.9 * ch))],
                colour.stroke_width(thin),
            ))
            .map_err(draw_err)?;
        }
        let ((s, _), load) = self.side(i);
        body.draw(&Rectangle::new(
            [
                to_px((s - 0.5 * cw, 0.5 * ch)),
                to_px((s + 0.5 * cw, -0.5 * ch)),
            ],
            TROLLEY.filled(),
        ))
        .map_err(draw_err)?;
        band(
            &body,
            to_px((s, 0.0)),
            to_px(load),
            3.0 * head.scale.max(0.7),
            ROPE,
        )?;
        let r = (5.0 * head.scale).round().max(3.0) as i32;
        body.draw(&Circle::new(to_px((s, 0.0)), r / 2 + 1, BLACK.filled()))
            .map_err(draw_err)?;
        body.draw(&Circle::new(to_px(load), r, BOB_LAST.filled()))
            .map_err(draw_err)?;
        Self::bar(&foot, per_px, span, head)
    }
}

impl crate::Animated for Crane2dScene {
    fn samples(&self) -> usize {
        self.t.len()
    }

    fn fell_at(&self) -> Option<f64> {
        self.fell_at
    }

    fn validate(&self) -> Result<(), PlotError> {
        Crane2dScene::validate(self)
    }

    fn draw_frame<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
    ) -> Result<(), PlotError> {
        Crane2dScene::draw_frame(self, area, i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Crane2dScene {
        let n = 5;
        let tau = |i: usize| i as f64 / (n - 1) as f64;
        Crane2dScene {
            title: "poly7, 2-D: l = 10 m, d = 10, 4 m, tf = 20 s".into(),
            t: (0..n).map(|i| 20.0 * tau(i)).collect(),
            trolley: (0..n).map(|i| [10.0 * tau(i), 4.0 * tau(i)]).collect(),
            swing: (0..n).map(|i| [0.05 * tau(i), -0.02 * tau(i)]).collect(),
            rope_length: 10.0,
            target: [10.0, 4.0],
            captions: (0..n).map(|i| format!("t = {i}.00 s   α = 1°")).collect(),
            fell_at: None,
        }
    }

    /// The frame's RGB pixels at 480 × 300.
    fn drawn(s: &Crane2dScene, i: usize) -> Vec<u8> {
        let (w, h) = (480u32, 300u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            s.draw_frame(&root, i).unwrap();
            root.present().unwrap();
        }
        buf
    }

    #[test]
    fn both_views_draw_the_load_and_the_trolley() {
        let buf = drawn(&scene(), 2);
        let (w, h) = (480usize, 300usize);
        let count = |x0: usize, x1: usize, colour: RGBColor| {
            (100..h)
                .flat_map(|y| (x0..x1).map(move |x| (y * w + x) * 3))
                .filter(|&k| buf[k..k + 3] == [colour.0, colour.1, colour.2])
                .count()
        };
        for (x0, x1) in [(0, w / 2), (w / 2, w)] {
            assert!(count(x0, x1, BOB_LAST) > 10, "load in {x0}..{x1}");
            assert!(count(x0, x1, TROLLEY) > 10, "trolley in {x0}..{x1}");
        }
    }

    #[test]
    fn the_load_hangs_where_t11_30_puts_it() {
        let s = scene();
        let [x, y, z] = s.offset(4);
        let (a, b) = (0.05f64, -0.02f64);
        assert!((x.hypot(y).hypot(z) - 10.0).abs() < 1e-12);
        assert!((y - 10.0 * b.sin()).abs() < 1e-12);
        assert!((z + 10.0 * a.cos() * b.cos()).abs() < 1e-12);
        // the side view of a straight move keeps the load's distance from the trolley's line
        let ((st, _), (sl, zl)) = s.side(4);
        let big = 4.0f64.hypot(10.0);
        assert!((zl - z).abs() < 1e-12 && (st - big).abs() < 1e-12);
        assert!((sl - st - (10.0 * x + 4.0 * y) / big).abs() < 1e-12);
    }

    #[test]
    fn bad_scenes_are_errors() {
        let mut s = scene();
        s.captions.pop();
        assert!(s.validate().is_err());
        let mut s = scene();
        s.swing[1][1] = f64::NAN;
        assert!(s.validate().is_err());
        let mut s = scene();
        s.rope_length = 0.0;
        assert!(s.validate().is_err());
    }
}
