//! Pictures of the move itself: the cart on its rail and every link of the pendulum drawn at
//! sampled instants, with a readout (time, angle, Θ), as an animated GIF, an animated SVG
//! (SMIL) or a strip of frames (SVG, PNG). The pendulum is drawn from the model of `docs/theory.md` (T1.1): link k hangs from
//! the end of link k − 1 (the first from the cart) at angle θ_k from the vertical of its
//! equilibrium, its end at `(x + l sin θ, σ l cos θ)` relative to its pivot (σ = +1 inverted,
//! −1 hanging). A point mass on a massless rod is drawn as a bob at the rod's end; a rigid link
//! (`docs/theory.md` §10) as a bar of its length with its centre of mass marked on it.
//!
//! A [`Scene`] is only sampled data — cart positions, link angles, captions — so anything that
//! produces a trajectory (a design simulated on its plant, a tracked run, a file) can be drawn;
//! the GIF, SMIL and strip writers are the shared [`crate::Animated`]'s (`frames.rs`).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{draw_err, PlotError};

/// The colour of the last link's bob (a point mass).
pub(crate) const BOB_LAST: RGBColor = RGBColor(213, 94, 0);
/// The colour of a rigid bar's centre-of-mass mark.
pub(crate) const COM_MARK: RGBColor = RGBColor(0, 158, 115);
/// The colour of the track's stops and of the note of a fall.
pub(crate) const STOP: RGBColor = RGBColor(190, 30, 30);
/// The colour of a strip's cell borders.
pub(crate) const BORDER: RGBColor = RGBColor(120, 120, 120);

/// The frames' font at `size` px.
pub(crate) fn frame_font(size: f64) -> FontDesc<'static> {
    ("sans-serif", size.round()).into_font()
}

/// The note of a fall, as the picture gives it.
pub(crate) fn fell_text(t: f64) -> String {
    format!("fell at t = {} s", sta_core::figure_text(t))
}
use crate::fonts::ensure_fonts;

/// A sampled move to draw.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// Title drawn on every frame.
    pub title: String,
    /// Instants, s.
    pub t: Vec<f64>,
    /// Cart position at each instant, m.
    pub cart_x: Vec<f64>,
    /// Angle of each link at each instant, rad from its equilibrium vertical
    /// (`angles[i][k]`: sample i, link k).
    pub angles: Vec<Vec<f64>>,
    /// Length of each link, m.
    pub lengths: Vec<f64>,
    /// +1 for an inverted pendulum (links above the cart), −1 for a hanging one.
    pub sigma: f64,
    /// For each link, its centre of mass from the joint nearer the cart (m) when it is a rigid
    /// bar, `None` for a point mass at its end; empty: every link a point mass.
    pub centres_of_mass: Vec<Option<f64>>,
    /// The readout of each frame (time, angles, excitation).
    pub captions: Vec<String>,
    /// Marks on the rail (start and target), m.
    pub marks: Vec<f64>,
    /// The first link's length at each instant, m, when it changes (a hoisting rope,
    /// `docs/theory.md` §11.1); empty: `lengths[0]` throughout.
    pub rope: Vec<f64>,
    /// The ends of the cart's track (`--x-min`, `--x-max`), m, drawn as stops on the rail
    /// when given.
    pub limits: (Option<f64>, Option<f64>),
    /// When the pendulum fell, s: the samples end there, and the drawing says so (the last
    /// frame, and a strip's cells that no sample is left for).
    pub fell_at: Option<f64>,
}

/// Text of the frames at 480 px wide, px (plotters' size: a line with brackets inks 0.75 of
/// it, 12 px); never below [`MIN_TEXT_PX`].
pub(crate) const TEXT_PX: f64 = 16.0;
/// The smallest text of a frame, px: a title too long for its lines at the frame's 16 px text wraps
/// instead of shrinking below it.
pub const MIN_TEXT_PX: f64 = 15.0;
/// Blank border of the drawing inside its frame, px at 480 px wide: the load, the cart and
/// the track stops keep clear of the frame's edge.
pub(crate) const MARGIN_PX: f64 = 10.0;

/// How to render a [`Scene`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationSettings {
    /// Frame size, px.
    pub size: (u32, u32),
    /// Frames per second of the GIF.
    pub fps: f64,
    /// Extra frames showing the final state, at the end of the GIF.
    pub hold_frames: usize,
}

impl Default for AnimationSettings {
    fn default() -> Self {
        Self {
            size: (480, 300),
            fps: 12.0,
            hold_frames: 6,
        }
    }
}

impl Scene {
    /// Checks that every per-sample list has one entry per instant and that the data is finite.
    pub fn validate(&self) -> Result<(), PlotError> {
        let n = self.t.len();
        let bad = |what: &str| Err(PlotError::InvalidInput(format!("animation: {what}")));
        if n == 0 {
            return bad("no samples");
        }
        if self.cart_x.len() != n || self.angles.len() != n || self.captions.len() != n {
            return bad("cart positions, angles and captions need one entry per instant");
        }
        if self.lengths.is_empty() || self.lengths.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return bad("links need positive lengths");
        }
        if !self.rope.is_empty()
            && (self.rope.len() != n || self.rope.iter().any(|l| !(l.is_finite() && *l > 0.0)))
        {
            return bad("a rope needs one positive length per instant (or none)");
        }
        if self.angles.iter().any(|a| a.len() != self.lengths.len()) {
            return bad("every instant needs one angle per link");
        }
        if !self.centres_of_mass.is_empty() && self.centres_of_mass.len() != self.lengths.len() {
            return bad("centres of mass need one entry per link (or none)");
        }
        if self
            .centres_of_mass
            .iter()
            .flatten()
            .any(|c| !c.is_finite())
        {
            return bad("centres of mass need finite values");
        }
        let stops = [self.limits.0, self.limits.1];
        if stops.iter().flatten().any(|x| !x.is_finite()) {
            return bad("track limits need finite values");
        }
        if let (Some(lo), Some(hi)) = self.limits {
            if lo >= hi {
                return bad("the track's lower limit must lie below its upper one");
            }
        }
        if self.fell_at.is_some_and(|t| !t.is_finite()) {
            return bad("the time of a fall must be finite");
        }
        let finite = |v: &f64| v.is_finite();
        if !self.t.iter().all(finite)
            || !self.cart_x.iter().all(finite)
            || !self.angles.iter().flatten().all(finite)
        {
            return bad("non-finite samples");
        }
        Ok(())
    }

    /// Link `k`'s length at sample `i`, m: the rope's for the first link when it changes.
    fn length(&self, i: usize, k: usize) -> f64 {
        match (k, self.rope.get(i)) {
            (0, Some(&l)) => l,
            _ => self.lengths[k],
        }
    }

    /// The longest reach of the links over the frames, m.
    fn reach(&self) -> f64 {
        let longest = self.rope.iter().fold(self.lengths[0], |m, &l| m.max(l));
        longest + self.lengths[1..].iter().sum::<f64>()
    }

    /// The cart's size and the links' pivot on it, m: `(width, height, top, pivot)`, the
    /// cart's top edge and the first link's pivot as heights above the rail.
    fn cart_geometry(&self) -> (f64, f64, f64, f64) {
        let reach = self.reach();
        let (cw, ch) = (0.16 * reach, 0.07 * reach);
        let top = if self.sigma > 0.0 { ch } else { -0.5 * ch };
        let pivot = if self.sigma > 0.0 { top } else { top - ch };
        (cw, ch, top, pivot)
    }

    /// The joints and the load of every link at sample `i`, m, from the pivot on the cart.
    fn joints(&self, i: usize) -> Vec<(f64, f64)> {
        let (_, _, _, pivot) = self.cart_geometry();
        let (mut px, mut py) = (self.cart_x[i], pivot);
        let mut out = vec![(px, py)];
        for (k, th) in self.angles[i].iter().enumerate() {
            let l = self.length(i, k);
            (px, py) = (px + l * th.sin(), py + self.sigma * l * th.cos());
            out.push((px, py));
        }
        out
    }

    /// The box `(x0, x1, y0, y1)`, m, that holds everything drawn in any frame: the cart, every
    /// joint and load, the rail's marks and the track's stops.
    fn content(&self) -> (f64, f64, f64, f64) {
        let reach = self.reach();
        let (cw, ch, top, _) = self.cart_geometry();
        let (mut x0, mut x1) = (f64::MAX, f64::MIN);
        let (mut y0, mut y1) = (top - ch - 0.06 * reach, top + 0.06 * reach);
        for i in 0..self.t.len() {
            x0 = x0.min(self.cart_x[i] - 0.5 * cw);
            x1 = x1.max(self.cart_x[i] + 0.5 * cw);
            for (x, y) in self.joints(i) {
                (x0, x1) = (x0.min(x), x1.max(x));
                (y0, y1) = (y0.min(y), y1.max(y));
            }
        }
        let stops = [self.limits.0, self.limits.1];
        for m in self.marks.iter().chain(stops.iter().flatten()) {
            (x0, x1) = (x0.min(*m), x1.max(*m));
        }
        // a little of the rail beyond the last thing on it
        let run = 0.05 * reach.max(x1 - x0);
        (x0 - run, x1 + run, y0, y1)
    }

    /// The world window `(x0, x1, y0, y1)`, m, shown in a drawing of `size` px: the content
    /// with equal scales on both axes and `margin` px clear on every side.
    fn window(&self, size: (u32, u32), margin: f64) -> (f64, f64, f64, f64) {
        let (x0, x1, y0, y1) = self.content();
        let (w, h) = (size.0 as f64, size.1 as f64);
        let per_px =
            ((x1 - x0) / (w - 2.0 * margin).max(1.0)).max((y1 - y0) / (h - 2.0 * margin).max(1.0));
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (hw, hh) = (0.5 * w * per_px, 0.5 * h * per_px);
        (cx - hw, cx + hw, cy - hh, cy + hh)
    }

    /// Draws frame `i` into `area`.
    pub fn draw_frame<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
    ) -> Result<(), PlotError> {
        ensure_fonts();
        self.validate()?;
        let i = i.min(self.t.len() - 1);
        let (w, h) = area.dim_in_pixel();
        let Header {
            scale,
            margin,
            y,
            caption_px,
        } = header(area, &self.title, &self.captions[i])?;
        // below the text: the drawing, then a band for the scale bar and the fall's note
        let foot = (2.2 * caption_px) as u32;
        let top = (y as u32).min(h.saturating_sub(foot + 8));
        let (_, below) = area.split_vertically(top);
        let (body, foot_area) = below.split_vertically(h.saturating_sub(top + foot));
        let (x0, x1, y0, y1) = self.window(body.dim_in_pixel(), margin);
        let (bw, bh) = body.dim_in_pixel();
        let to_px = |x: f64, y: f64| -> (i32, i32) {
            (
                ((x - x0) / (x1 - x0) * bw as f64).round() as i32,
                ((y1 - y) / (y1 - y0) * bh as f64).round() as i32,
            )
        };
        let reach = self.reach();
        let grey = RGBColor(150, 150, 150);
        let thin = (2.0 * scale).round().max(2.0) as u32;
        // the rail, within the drawing's margins, and its marks
        let (rx0, rx1) = (
            x0 + margin / bw as f64 * (x1 - x0),
            x1 - margin / bw as f64 * (x1 - x0),
        );
        body.draw(&PathElement::new(
            vec![to_px(rx0, 0.0), to_px(rx1, 0.0)],
            grey.stroke_width(thin),
        ))
        .map_err(draw_err)?;
        for m in &self.marks {
            let tick = 0.06 * reach;
            body.draw(&PathElement::new(
                vec![to_px(*m, -tick), to_px(*m, tick)],
                grey.stroke_width(thin),
            ))
            .map_err(draw_err)?;
        }
        // the track's stops: a post at each limit, on the side the cart may not pass
        let (cw, ch, cart_top, _) = self.cart_geometry();
        for (stop, side) in [(self.limits.0, -1.0), (self.limits.1, 1.0)] {
            if let Some(x) = stop {
                let (a, b) = (
                    to_px(x, cart_top + 0.06 * reach),
                    to_px(x, cart_top - ch - 0.06 * reach),
                );
                let foot_x = to_px(x + side * 0.03 * reach, 0.0).0;
                body.draw(&Rectangle::new([(a.0, a.1), (foot_x, b.1)], STOP.filled()))
                    .map_err(draw_err)?;
            }
        }
        // cart
        let x = self.cart_x[i];
        body.draw(&Rectangle::new(
            [
                to_px(x - 0.5 * cw, cart_top),
                to_px(x + 0.5 * cw, cart_top - ch),
            ],
            RGBColor(0, 114, 178).filled(),
        ))
        .map_err(draw_err)?;
        // links
        let link_style = RGBColor(40, 40, 40).stroke_width((3.0 * scale).round().max(2.0) as u32);
        let r = (5.0 * scale).round().max(3.0) as i32;
        let bar_style = RGBColor(90, 90, 90).stroke_width((7.0 * scale).round().max(3.0) as u32);
        let joints = self.joints(i);
        for (k, pair) in joints.windows(2).enumerate() {
            let ((px, py), (nx, ny)) = (pair[0], pair[1]);
            let th = self.angles[i][k];
            let centre = self.centres_of_mass.get(k).copied().flatten();
            let style = if centre.is_some() {
                bar_style
            } else {
                link_style
            };
            body.draw(&PathElement::new(vec![to_px(px, py), to_px(nx, ny)], style))
                .map_err(draw_err)?;
            body.draw(&Circle::new(to_px(px, py), r / 2 + 1, BLACK.filled()))
                .map_err(draw_err)?;
            match centre {
                // a rigid bar: its centre of mass marked where it is, no bob at the end
                Some(c) => {
                    let (cx, cy) = (px + c * th.sin(), py + self.sigma * c * th.cos());
                    body.draw(&Circle::new(to_px(cx, cy), r, COM_MARK.filled()))
                        .map_err(draw_err)?;
                    body.draw(&Circle::new(to_px(cx, cy), r, BLACK.stroke_width(1)))
                        .map_err(draw_err)?;
                }
                None => {
                    let color = if k + 1 == self.lengths.len() {
                        BOB_LAST
                    } else {
                        RGBColor(80, 80, 80)
                    };
                    body.draw(&Circle::new(to_px(nx, ny), r, color.filled()))
                        .map_err(draw_err)?;
                }
            }
        }
        // the foot: a scale bar of about half the reach, and the fall on the last frame
        let bar = nice(reach * 0.5);
        let bar_px = (bar / (x1 - x0) * bw as f64).round() as i32;
        let (_, fh) = foot_area.dim_in_pixel();
        let (bx, by) = (margin as i32, fh as i32 / 2);
        scale_bar(&foot_area, (bx, by), bar, bar_px, caption_px, scale)?;
        if let (Some(t), true) = (self.fell_at, i + 1 == self.t.len()) {
            foot_area
                .draw(&Text::new(
                    fell_text(t),
                    (w as i32 - margin as i32, by),
                    TextStyle::from(frame_font(caption_px))
                        .color(&STOP)
                        .pos(Pos::new(HPos::Right, VPos::Center)),
                ))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

impl crate::Animated for Scene {
    fn samples(&self) -> usize {
        self.t.len()
    }

    fn fell_at(&self) -> Option<f64> {
        self.fell_at
    }

    fn validate(&self) -> Result<(), PlotError> {
        Scene::validate(self)
    }

    fn draw_frame<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        i: usize,
    ) -> Result<(), PlotError> {
        Scene::draw_frame(self, area, i)
    }
}

/// The top of a frame as [`header`] drew it.
pub(crate) struct Header {
    /// The frame's width over 480 px (0.4 to 4).
    pub scale: f64,
    /// The blank border inside the frame, px.
    pub margin: f64,
    /// Where the text ends, px from the top.
    pub y: f64,
    /// The readout's text size, px.
    pub caption_px: f64,
}

/// Fills `area` white and draws `title` on up to three lines and the readout `caption` on one,
/// neither below [`MIN_TEXT_PX`], a margin clear of the frame's edge.
pub(crate) fn header<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    caption: &str,
) -> Result<Header, PlotError> {
    area.fill(&WHITE).map_err(draw_err)?;
    let (w, _) = area.dim_in_pixel();
    let scale = (w as f64 / 480.0).clamp(0.4, 4.0);
    let margin = MARGIN_PX * scale.max(0.5);
    let room = w as f64 - 2.0 * margin;
    let (title, title_px) = fit(area, title, room, scale, 3);
    let (caption, caption_px) = fit(area, caption, room, scale, 1);
    // glyphs ink a little above their text box: a full margin keeps them off the edge
    let mut y = margin;
    for line in &title {
        area.draw(&Text::new(
            line.clone(),
            (margin as i32, y as i32),
            frame_font(title_px),
        ))
        .map_err(draw_err)?;
        y += 1.25 * title_px;
    }
    y += 0.25 * caption_px;
    for line in &caption {
        area.draw(&Text::new(
            line.clone(),
            (margin as i32, y as i32),
            frame_font(caption_px).color(&RGBColor(40, 40, 40)),
        ))
        .map_err(draw_err)?;
        y += 1.25 * caption_px;
    }
    Ok(Header {
        scale,
        margin,
        y,
        caption_px,
    })
}

/// A scale bar of `metres` drawn `px` long from `at` (its left end, px) with its label at
/// `text_px` after it.
pub(crate) fn scale_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    metres: f64,
    px: i32,
    text_px: f64,
    scale: f64,
) -> Result<(), PlotError> {
    let thin = (2.0 * scale).round().max(2.0) as u32;
    let (bx, by) = at;
    area.draw(&PathElement::new(
        vec![(bx, by), (bx + px, by)],
        BLACK.stroke_width(thin),
    ))
    .map_err(draw_err)?;
    area.draw(&Text::new(
        format!("{} m", crate::ticks::tick(metres)),
        (bx + px + (6.0 * scale) as i32, by),
        TextStyle::from(frame_font(text_px)).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(draw_err)
}

/// The lines and the size (px) at which `text` fits `room` px in `area`: the frame's text
/// size, wrapped after its items (`wrap.rs`) onto at most `lines` lines, or smaller down to
/// [`MIN_TEXT_PX`] (then on as many lines as it takes).
pub(crate) fn fit<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    room: f64,
    scale: f64,
    lines: usize,
) -> (Vec<String>, f64) {
    let width = |s: &str, size: f64| {
        area.estimate_text_size(s, &TextStyle::from(frame_font(size)))
            .map_or(0.0, |(w, _)| w as f64)
    };
    let wrap = |size: f64| crate::wrap::wrap(text, |l| width(l, size) <= room);
    let (big, small) = (
        (TEXT_PX * scale).max(MIN_TEXT_PX),
        MIN_TEXT_PX.max(scale * MIN_TEXT_PX),
    );
    let mut size = big;
    while size > small {
        let w = wrap(size);
        if w.len() <= lines && w.iter().all(|l| width(l, size) <= room) {
            return (w, size);
        }
        size -= 0.5;
    }
    (wrap(small), small)
}

/// 1, 2 or 5 times a power of ten, near `v`.
pub(crate) fn nice(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(v.log10().floor());
    let m = v / e;
    let m = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    m * e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Animated;

    fn scene(links: usize) -> Scene {
        let n = 5;
        Scene {
            title: "test".into(),
            t: (0..n).map(|i| i as f64).collect(),
            cart_x: (0..n).map(|i| 0.5 * i as f64).collect(),
            angles: (0..n).map(|i| vec![0.1 * i as f64; links]).collect(),
            lengths: vec![1.0; links],
            sigma: 1.0,
            centres_of_mass: Vec::new(),
            captions: (0..n).map(|i| format!("t = {i} s, θ = 1°")).collect(),
            marks: vec![0.0, 2.0],
            rope: Vec::new(),
            ..Default::default()
        }
    }

    #[test]
    fn writes_a_gif_with_one_frame_per_sample_and_an_svg_strip() {
        let dir = std::env::temp_dir().join(format!("sta-anim-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let s = scene(2);
        let gif = dir.join("a.gif");
        s.write_gif(&gif, &AnimationSettings::default()).unwrap();
        let bytes = std::fs::read(&gif).unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let svg = dir.join("a.svg");
        let mut h = s.clone();
        h.sigma = -1.0;
        h.write_svg_strip(&svg, 3, 3, (300, 200)).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<path") && !text.contains("<text"));
        let smil = dir.join("s.svg");
        s.write_svg_smil(&smil, &AnimationSettings::default())
            .unwrap();
        let text = std::fs::read_to_string(&smil).unwrap();
        assert_eq!(text.matches("<g visibility=").count(), s.t.len());
        assert_eq!(text.matches("<animate ").count(), s.t.len());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_long_title_and_readout_are_shrunk_to_the_frame() {
        let mut s = scene(3);
        // about 90 and 65 characters: beyond 480 px at 14 px
        s.title = "poly:11 + TVLQR: inverted triple pendulum, l = 1.05,0.8,0.6 m (designed for l = 1,0.8,0.6 m)"
            .into();
        s.captions = vec![
            "t = 10.00 s   θ1 = -12.34°  θ2 = 56.78°  θ3 = -80.12°   Θ = 12.345°"
                .into();
            5
        ];
        let (w, h) = (480u32, 300u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            s.draw_frame(&root, 0).unwrap();
            root.present().unwrap();
        }
        // the text area (the top 22 %) stays white in the frame's last 4 columns
        let white = (0..(h as f64 * 0.22) as u32).all(|y| {
            (w - 4..w).all(|x| {
                let i = ((y * w + x) * 3) as usize;
                buf[i..i + 3] == [255, 255, 255]
            })
        });
        assert!(white);
    }

    fn pixels_of(s: &Scene, colour: [u8; 3]) -> usize {
        let (w, h) = (480u32, 300u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            s.draw_frame(&root, 0).unwrap();
            root.present().unwrap();
        }
        buf.chunks(3).filter(|p| *p == colour).count()
    }

    #[test]
    fn rigid_links_are_bars_with_their_centre_marked_and_point_masses_bobs() {
        let bob = [BOB_LAST.0, BOB_LAST.1, BOB_LAST.2];
        let mark = [COM_MARK.0, COM_MARK.1, COM_MARK.2];
        let points = scene(2);
        assert!(pixels_of(&points, bob) > 0);
        assert_eq!(pixels_of(&points, mark), 0);
        let mut rods = scene(2);
        rods.centres_of_mass = vec![Some(0.5), Some(0.5)];
        assert_eq!(pixels_of(&rods, bob), 0);
        assert!(pixels_of(&rods, mark) > 0);
        // a mixed chain: a bar at the cart, a point mass at the end
        let mut mixed = scene(2);
        mixed.centres_of_mass = vec![Some(0.5), None];
        assert!(pixels_of(&mixed, bob) > 0 && pixels_of(&mixed, mark) > 0);
    }

    #[test]
    fn bad_scenes_are_errors() {
        let mut s = scene(1);
        s.captions.pop();
        assert!(s.validate().is_err());
        let mut s = scene(1);
        s.angles[2][0] = f64::NAN;
        assert!(s.validate().is_err());
        let mut s = scene(1);
        s.lengths[0] = 0.0;
        assert!(s.validate().is_err());
        let mut s = scene(2);
        s.centres_of_mass = vec![Some(0.5)];
        assert!(s.validate().is_err());
    }
}
