//! End-to-end tests of `sta animate` (GIF magic bytes and frame count, SVG and PNG strips,
//! hanging and inverted pendulums and chains, designs from a file, tracked runs, falls and the
//! track's limits). `sta plot`'s are in `cli_plot_pictures.rs`.

use crate::common;

use common::svg::labels;
use common::{ok, sta, tmp};

/// Frames of a GIF: image descriptors (0x2C) that follow a graphic control extension.
fn gif_frames(bytes: &[u8]) -> usize {
    bytes
        .windows(3)
        .filter(|w| w[0] == 0x21 && w[1] == 0xF9 && w[2] == 0x04)
        .count()
}

#[test]
fn animate_writes_a_gif_with_one_frame_per_sample() {
    let gif = tmp("move.gif");
    ok(&[
        "animate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--fps",
        "5",
        "--hold",
        "0.4",
        "--width",
        "240",
        "--height",
        "150",
        "--out",
        gif.to_str().unwrap(),
    ]);
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    // 5 fps over 6 s: 31 samples, and 2 held frames
    assert_eq!(gif_frames(&bytes), 33);
    // to standard output
    let out = ok(&[
        "animate", "--l", "10", "--d", "2", "--tf", "6", "--fps", "2", "--width", "120",
        "--height", "80", "--out", "-",
    ]);
    assert_eq!(&out[..6], b"GIF89a");
}

#[test]
fn animate_strips_for_any_design_and_orientation() {
    let svg = tmp("strip.svg");
    ok(&[
        "animate",
        "--system",
        "hanging",
        "--ansatz",
        "exact",
        "--l",
        "2",
        "--d",
        "3",
        "--tf",
        "4",
        "--frames",
        "4",
        "--out",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg")
            && !text.contains("<text")
            && text.contains("aria-label=\"t = 4.00 s")
    );
    let smil = tmp("smil.svg");
    ok(&[
        "animate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--fps",
        "2",
        "--hold",
        "1",
        "--smil",
        "--out",
        smil.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&smil).unwrap();
    // 2 fps over 6 s: 13 frames, each a group shown in turn
    assert_eq!(
        text.matches("<animate attributeName=\"visibility\"")
            .count(),
        13
    );
    assert!(text.contains("repeatCount=\"indefinite\"") && !text.contains("<text"));
    let png = tmp("strip.png");
    ok(&[
        "animate",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--ansatz",
        "bernstein:20",
        "--a-max",
        "1.6",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    // bad input: exit 2, one line
    for args in [
        vec![
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--out", "x.bmp",
        ],
        vec![
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--out", "x.gif", "--fps", "0",
        ],
        vec![
            "animate",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--out",
            "x.gif",
            "--fps",
            "100",
            "--duration",
            "1000",
        ],
    ] {
        let out = sta(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
    // a fall is drawn, then reported with exit 3
    let fell = tmp("fell.gif");
    let out = sta(&[
        "animate",
        "--l",
        "0.5",
        "--d",
        "1",
        "--tf",
        "2",
        "--fps",
        "5",
        "--out",
        fell.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(std::fs::metadata(&fell).unwrap().len() > 100);
}

fn link_lines(svg: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|rest| {
            let tag = &rest[..rest.find('>').unwrap_or(rest.len())];
            tag.contains("stroke=\"#282828\"") && tag.contains("stroke-width=\"3\"")
        })
        .count()
}

/// The title of a strip's first frame: its lines (a long title wraps) before the first
/// readout, joined.
fn frame_title(labels: &[&str]) -> String {
    labels
        .iter()
        .take_while(|l| !l.starts_with("t = "))
        .copied()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn animate_draws_every_link_of_a_chain() {
    // a hanging double pendulum: 5 frames of 2 links, a caption with both angles and Θ
    let svg = tmp("chain.svg");
    let common = [
        "--l", "1,0.8", "--m", "1,0.5", "--system", "hanging", "--d", "1", "--tf", "3",
    ];
    let mut args = vec!["animate"];
    args.extend(common);
    args.extend([
        "--frames",
        "5",
        "--cols",
        "5",
        "--out",
        svg.to_str().unwrap(),
    ]);
    ok(&args);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && !text.contains("<text"));
    assert_eq!(link_lines(&text), 5 * 2);
    let labels = labels(&text);
    assert_eq!(
        frame_title(&labels),
        "poly:11: hanging double pendulum, l = (1, 0.8) m, m = (1, 0.5) kg, d = 1 m, tf = 3 s",
        "{labels:?}"
    );
    let captions: Vec<&str> = labels
        .iter()
        .copied()
        .filter(|l| l.starts_with("t = "))
        .collect();
    assert_eq!(captions.len(), 5);
    assert!(captions
        .iter()
        .all(|c| c.contains("θ1 = ") && c.contains("θ2 = ") && c.contains("Θ = ")));
    // the last frame's Θ is the one `sta simulate` reports for the move
    let mut args = vec!["simulate"];
    args.extend(common);
    args.extend(["--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&ok(&args)).unwrap();
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    let last = captions[4];
    assert!(last.starts_with("t = 3.00 s"), "{last}");
    assert!(
        last.ends_with(&format!("Θ = {theta:.3}°")),
        "{last} vs {theta}"
    );
    // a triple pendulum with another plant: three links per frame, the design named
    let svg3 = tmp("chain3.svg");
    ok(&[
        "animate",
        "--l",
        "1,0.8,0.6",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "4",
        "--plant-l",
        "1.02,0.8,0.6",
        "--frames",
        "3",
        "--out",
        svg3.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg3).unwrap();
    assert_eq!(link_lines(&text), 3 * 3);
    let title = frame_title(&self::labels(&text));
    assert!(
        title.contains(
            "hanging triple pendulum, l = (1.02, 0.8, 0.6) m, m = (1, 1, 1) kg (designed for l = (1, 0.8, 0.6) m, m = (1, 1, 1) kg)"
        ),
        "{title}"
    );
    // beyond three links the readout gives link 1 and the largest angle
    let svg4 = tmp("chain4.svg");
    ok(&[
        "animate",
        "--l",
        "1,0.8,0.6,0.5",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "5",
        "--frames",
        "4",
        "--out",
        svg4.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg4).unwrap();
    assert_eq!(link_lines(&text), 4 * 4);
    assert!(text.contains("aria-label=\"t = 1.67 s   θ1 = \u{2212}2.86°  max |θi| = 3.99°   Θ = "));
    // a GIF of a chain (one frame per sample) and a PNG strip
    let gif = tmp("chain.gif");
    ok(&[
        "animate",
        "--l",
        "1,0.8",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "3",
        "--fps",
        "4",
        "--hold",
        "0",
        "--width",
        "160",
        "--height",
        "100",
        "--out",
        gif.to_str().unwrap(),
    ]);
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(gif_frames(&bytes), 13);
    let png = tmp("chain.png");
    ok(&[
        "animate",
        "--l",
        "1,0.8",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "3",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    // an inverted double pendulum under a linear design falls: drawn, then exit 3
    let fell = tmp("chain-fell.gif");
    let out = sta(&[
        "animate",
        "--l",
        "1,0.8",
        "--d",
        "0.5",
        "--tf",
        "2",
        "--fps",
        "4",
        "--width",
        "160",
        "--height",
        "100",
        "--out",
        fell.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert_eq!(&std::fs::read(&fell).unwrap()[..6], b"GIF89a");
}

#[test]
fn animate_draws_a_tracked_run() {
    // the paper's move on a pole 5 % longer than designed for, tracked by feedforward + TVLQR:
    // frames over tf + settle, and the readout at tf and at the end is what `sta track` reports
    let svg = tmp("tracked.svg");
    let common = ["--l", "10", "--d", "2", "--tf", "6", "--plant-l", "10.5"];
    let mut args = vec!["animate"];
    args.extend(common);
    args.extend([
        "--track",
        "tracked",
        "--settle",
        "2",
        "--frames",
        "5",
        "--out",
        svg.to_str().unwrap(),
    ]);
    ok(&args);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(link_lines(&text), 5);
    let labels = labels(&text);
    assert_eq!(
        frame_title(&labels),
        "poly7 + TVLQR: inverted pendulum, l = 10.5 m (designed for l = 10 m), d = 2 m, tf = 6 s, settle 2 s",
        "{labels:?}"
    );
    let captions: Vec<&str> = labels
        .iter()
        .copied()
        .filter(|l| l.starts_with("t = "))
        .collect();
    assert_eq!(captions.len(), 5);
    let mut track = vec!["track"];
    track.extend(common);
    track.extend(["--settle", "2", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&ok(&track)).unwrap();
    let at_tf = v["tracked"]["fictitious_angle_deg"].as_f64().unwrap();
    let settled = v["tracked"]["fictitious_angle_settled_deg"]
        .as_f64()
        .unwrap();
    assert!(
        captions[3].starts_with("t = 6.00 s") && captions[3].ends_with(&format!("Θ = {at_tf:.3}°")),
        "{}",
        captions[3]
    );
    assert!(
        captions[4].starts_with("t = 8.00 s")
            && captions[4].ends_with(&format!("Θ = {settled:.3}°")),
        "{}",
        captions[4]
    );
    // a GIF of a double pendulum started 1.5° off: one frame per sample over tf + settle
    let gif = tmp("tracked.gif");
    let chain = [
        "animate",
        "--l",
        "1,1",
        "--d",
        "0.05",
        "--tf",
        "2",
        "--theta0-deg",
        "1.5,0",
        "--settle",
        "1",
        "--fps",
        "4",
        "--hold",
        "0",
        "--width",
        "160",
        "--height",
        "100",
    ];
    let mut args = chain.to_vec();
    args.extend(["--track", "tracked", "--out", gif.to_str().unwrap()]);
    ok(&args);
    let bytes = std::fs::read(&gif).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert_eq!(gif_frames(&bytes), 13);
    // the same start without feedback falls: drawn up to the fall, then exit 3
    let fell = tmp("open-loop.gif");
    let mut args = chain.to_vec();
    args.extend(["--track", "open-loop", "--out", fell.to_str().unwrap()]);
    let out = sta(&args);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&fell).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    assert!(gif_frames(&bytes) < 13);
    // the tracking options need --track, and --track takes no integrator options: exit 2
    for args in [
        vec![
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--settle", "3", "--out", "x.gif",
        ],
        vec![
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--track", "tracked", "--rtol",
            "1e-8", "--out", "x.gif",
        ],
        vec![
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--track", "tracked", "--settle",
            "-1", "--out", "x.gif",
        ],
    ] {
        let out = sta(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr)
                .trim_end()
                .lines()
                .count(),
            1
        );
    }
}

#[test]
fn animate_frames_read_and_keep_clear_of_the_edge() {
    // a tracked run of a long hanging double: a long title, a load near the bottom
    let gif = tmp("reads.gif");
    ok(&[
        "animate",
        "--l",
        "8,3",
        "--system",
        "hanging",
        "--d",
        "2",
        "--tf",
        "6",
        "--track",
        "tracked",
        "--fps",
        "4",
        "--hold",
        "0",
        "--out",
        gif.to_str().unwrap(),
    ]);
    let frames = sta_plot::inspect::Picture::read_gif_frames(&gif).unwrap();
    // tf + the default settle (two periods of the slowest mode) at 4 frames per second
    assert!(frames.len() > 6 * 4, "{}", frames.len());
    for f in frames.iter().step_by(4) {
        assert_eq!((f.width, f.height), (480, 300));
        let lines = f.text_lines(90);
        // the title (two lines when long) and the readout: none below 12 px of ink (each
        // holds a bracket or a θ, which span the font's height)
        assert!(lines.len() >= 3, "{lines:?}");
        for l in &lines[..2] {
            assert!(l.1 >= 12, "{lines:?}");
        }
        assert_eq!(f.margin_ink(4), 0, "something touches the frame");
    }
}

/// The colour of the track's stops and of a fall's note in `sta animate`.
const STOP: [u8; 3] = [190, 30, 30];

/// A pixel of the stops' red, or of text in it blended into white.
fn reddish(c: &[u8]) -> bool {
    c[0] > 150 && c[1] < 150 && c[2] < 150 && c[0] > c[1] + 60
}

#[test]
fn a_strip_of_a_fall_says_so_and_frames_have_borders() {
    // an inverted pendulum that falls before the end: 8 frames asked for
    let png = tmp("fall-strip.png");
    let (code, _, err) = common::run(&[
        "animate",
        "--l",
        "1",
        "--d",
        "2",
        "--tf",
        "3",
        "--frames",
        "8",
        "--cols",
        "4",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("fell at t = 2.")
            && err.contains("the strip shows 7 of the 8 frames asked for"),
        "{err}"
    );
    let p = sta_plot::inspect::Picture::read_png(&png).unwrap();
    assert_eq!((p.width, p.height), (4 * 480, 2 * 300));
    // every cell has a grey border, and keeps its drawing 4 px clear inside it
    for row in 0..2 {
        for col in 0..4 {
            let (x0, y0) = (col * 480, row * 300);
            let border = p.pixel(x0 + 240, y0);
            assert!(border[0] < 200 && border == [border[0]; 3], "{border:?}");
            let inner = p.crop(x0 + 3, y0 + 3, x0 + 477, y0 + 297);
            assert_eq!(inner.margin_ink(4), 0, "cell {row},{col}");
        }
    }
    // the eighth cell says when it fell, in the note's colour
    let last = p.crop(3 * 480 + 3, 303, 4 * 480 - 3, 597);
    let noted = last.rgb.chunks(3).filter(|c| reddish(c)).count();
    assert!(noted > 50, "{noted}");
}

#[test]
fn animate_draws_the_track_limits() {
    let stops = |extra: &[&str]| {
        let png = tmp(&format!("stops{}.png", extra.len()));
        let mut args = vec![
            "animate",
            "--l",
            "2",
            "--system",
            "hanging",
            "--d",
            "1",
            "--tf",
            "4",
            "--frames",
            "2",
            "--out",
            png.to_str().unwrap(),
        ];
        args.extend(extra);
        ok(&args);
        let p = sta_plot::inspect::Picture::read_png(&png).unwrap();
        p.rgb.chunks(3).filter(|c| *c == STOP).count()
    };
    assert_eq!(stops(&[]), 0);
    assert!(stops(&["--x-min", "-0.5", "--x-max", "1.5"]) > 100);
}
