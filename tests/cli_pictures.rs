//! End-to-end tests of `sta animate` (GIF magic bytes and frame count, SVG and PNG strips,
//! hanging and inverted pendulums, designs from a file), `sta plot`, and the ecosystem
//! commands `sta completions` and `sta man`.

mod common;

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

#[test]
fn plot_writes_png_and_svg() {
    let png = tmp("plot.png");
    ok(&[
        "plot",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--plant-l",
        "10.5",
        "--points",
        "300",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let svg = tmp("plot.svg");
    ok(&[
        "plot",
        "--ansatz",
        "exact",
        "--l",
        "10",
        "--d",
        "5",
        "--tf",
        "6",
        "--points",
        "300",
        "--out",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("aria-label=\"cart jerk\"") && !text.contains("<text"));
    assert_eq!(
        sta(&["plot", "--l", "10", "--d", "2", "--tf", "6", "--out", "p.txt"])
            .status
            .code(),
        Some(2)
    );
    let out = ok(&[
        "plot", "--l", "10", "--d", "2", "--tf", "6", "--points", "100", "--out", "-",
    ]);
    assert_eq!(&out[1..4], b"PNG");
}

#[test]
fn completions_and_man_page() {
    for shell in ["bash", "zsh", "fish"] {
        let s = String::from_utf8(ok(&["completions", shell])).unwrap();
        assert!(
            s.len() > 1000 && s.contains("min-time") && s.contains("export"),
            "{shell}"
        );
    }
    let man = String::from_utf8(ok(&["man"])).unwrap();
    assert!(
        man.contains(".TH sta") && man.contains("min\\-time"),
        "{}",
        &man[..200]
    );
    let dir = tmp("man");
    ok(&["man", "--dir", dir.to_str().unwrap()]);
    assert!(dir.join("sta.1").exists() && dir.join("sta-export.1").exists());
    assert_eq!(sta(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn help_shows_tolerances_in_scientific_notation() {
    let help = String::from_utf8(ok(&["simulate", "--help"])).unwrap();
    assert!(
        help.contains("[default: 1e-10]") && help.contains("[default: 1e-12]"),
        "{help}"
    );
    assert!(!help.contains("0.0000000001"));
}
