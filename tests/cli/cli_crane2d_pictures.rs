//! `sta animate` of a 2-D move (`--d X,Y`, `docs/theory.md` §11.2): a strip and a GIF whose
//! frames hold both views — the top view on the left, the side view along the move on the
//! right, each with the trolley and the load — read at the default size and keep clear of the
//! frame's edge, as the planar pictures do (`cli_pictures.rs`).

use crate::common::{self, ok, tmp};
use sta_plot::inspect::Picture;

/// The load's colour in `sta animate` (the last bob of a planar chain).
const LOAD: [u8; 3] = [213, 94, 0];
/// The trolley's colour (the planar cart's).
const TROLLEY: [u8; 3] = [0, 114, 178];

fn animate(d: &str, extra: &[&str]) -> Vec<u8> {
    let mut a = vec![
        "animate", "--d", d, "--tf", "20", "--l", "10", "--system", "hanging",
    ];
    a.extend_from_slice(extra);
    ok(&a)
}

/// Pixels of `colour` in the columns `x0..x1` of `p` below its first `top` rows.
fn count(p: &Picture, x0: u32, x1: u32, top: u32, colour: [u8; 3]) -> usize {
    (top..p.height)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| p.pixel(x, y) == colour)
        .count()
}

#[test]
fn a_strip_of_a_2d_move_draws_both_views_in_every_cell() {
    let png = tmp("crane2d-strip.png");
    animate(
        "10,4",
        &[
            "--frames",
            "4",
            "--cols",
            "2",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    let p = Picture::read_png(&png).unwrap();
    assert_eq!((p.width, p.height), (2 * 480, 2 * 300));
    for row in 0..2 {
        for col in 0..2 {
            let (x0, y0) = (col * 480, row * 300);
            let cell = p.crop(x0 + 3, y0 + 3, x0 + 477, y0 + 297);
            assert_eq!(cell.margin_ink(4), 0, "cell {row},{col} touches its border");
            // below the title and the readout: the top view left, the side view right
            let (w, top) = (cell.width, 80);
            for (a, b) in [(0, w / 2), (w / 2, w)] {
                assert!(
                    count(&cell, a, b, top, LOAD) > 10,
                    "load in {row},{col} {a}..{b}"
                );
                assert!(
                    count(&cell, a, b, top, TROLLEY) > 10,
                    "trolley in {row},{col} {a}..{b}"
                );
            }
        }
    }
    let svg = tmp("crane2d-strip.svg");
    animate(
        "10,4",
        &[
            "--frames",
            "3",
            "--cols",
            "3",
            "--out",
            svg.to_str().unwrap(),
        ],
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<path") && !text.contains("<text"));
}

#[test]
fn a_gif_of_a_2d_move_reads_and_keeps_clear_of_the_edge() {
    let gif = tmp("crane2d.gif");
    animate(
        "10,4",
        &["--fps", "1", "--hold", "0", "--out", gif.to_str().unwrap()],
    );
    let frames = Picture::read_gif_frames(&gif).unwrap();
    // one frame a second over tf = 20 s, both ends included
    assert_eq!(frames.len(), 21);
    for f in frames.iter().step_by(5) {
        assert_eq!((f.width, f.height), (480, 300));
        // the title, the readout and the views' labels; the title and the top view's label
        // hold brackets, which span the font's height: none below 12 px of ink
        let lines = f.text_lines(90);
        assert!(lines.len() >= 4, "{lines:?}");
        for l in [lines[0], lines[2]] {
            assert!(l.1 >= 12, "{lines:?}");
        }
        assert_eq!(f.margin_ink(4), 0, "something touches the frame");
    }
    // both views drawn in the last frame: ink in each half below the text
    let last = &frames[20];
    let inked = |x0: u32, x1: u32| {
        (100..last.height - 40)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| last.pixel(x, y) != [255, 255, 255])
            .count()
    };
    assert!(inked(0, 240) > 100 && inked(240, 480) > 100);
    // to standard output as a GIF
    let bytes = animate("10,4", &["--fps", "1", "--hold", "0", "--out", "-"]);
    assert_eq!(&bytes[..6], b"GIF89a");
    let (code, _, err) = common::run(&[
        "animate", "--d", "10,4", "--tf", "20", "--l", "10", "--system", "hanging", "--out",
        "x.bmp",
    ]);
    assert_eq!(code, 2, "{err}");
}
