//! End-to-end tests of `sta plot`: PNG and SVG files and standard output, every link of a chain
//! drawn and labelled, and a figure that reads at its default size (line widths, tick labels
//! with the true minus, no text clipped).

use crate::common;

use common::svg::labels;
use common::{ok, sta, tmp};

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

/// The link lines of an SVG strip: `Scene` draws every link as a 3 px polyline in #282828.

#[test]
fn plot_draws_every_link_of_a_chain() {
    let svg = tmp("chain-plot.svg");
    ok(&[
        "plot",
        "--l",
        "1,0.8",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "3",
        "--plant-l",
        "1.05,0.8",
        "--points",
        "200",
        "--out",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    let labels = labels(&text);
    for link in ["link 1", "link 2"] {
        for model in ["exact model", "linear model"] {
            let name = format!("{link}, {model}");
            // in the legends of the swing-angle panel and of the phase portrait
            assert_eq!(labels.iter().filter(|l| **l == name).count(), 2, "{name}");
        }
    }
    assert!(!labels.iter().any(|l| l.starts_with("link 3")));
    let title = labels
        .iter()
        .find(|l| {
            l.starts_with(
                "poly:11: hanging double pendulum, l = (1, 0.8) m, m = (1, 1) kg (plant l = (1.05, 0.8) m, m = (1, 1) kg)",
            )
        })
        .unwrap_or_else(|| panic!("{labels:?}"));
    assert!(title.contains("Θ = "), "{title}");
    assert!(labels.contains(&"cart jerk") && labels.contains(&"θi (deg)"));
    let png = tmp("chain-plot.png");
    ok(&[
        "plot",
        "--l",
        "1,0.8,0.6",
        "--system",
        "hanging",
        "--d",
        "1",
        "--tf",
        "4",
        "--points",
        "200",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
}

/// The colour of the first series of a chart (`sta_plot::PALETTE[0]`).
const FIRST_SERIES: [u8; 3] = [0, 114, 178];
#[test]
fn plot_reads_at_the_default_size() {
    let png = tmp("reads.png");
    let svg = tmp("reads.svg");
    for out in [&png, &svg] {
        ok(&[
            "plot",
            "--l",
            "8,3",
            "--system",
            "hanging",
            "--d",
            "2",
            "--tf",
            "6.123456789",
            "--out",
            out.to_str().unwrap(),
        ]);
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    let labels = labels(&text);
    let title = labels
        .iter()
        .find(|l| l.starts_with("poly:11"))
        .unwrap_or_else(|| panic!("{labels:?}"));
    // lengths bracketed, masses shown, figures to five digits
    assert!(
        title.contains("l = (8, 3) m, m = (1, 1) kg") && title.contains("tf = 6.1235 s"),
        "{title}"
    );
    assert!(!title.contains("6.123456789"), "{title}");
    // tick labels with the true minus (the swing angle goes negative)
    let ticks: Vec<&&str> = labels
        .iter()
        .filter(|l| l.starts_with('\u{2212}'))
        .collect();
    assert!(!ticks.is_empty(), "{labels:?}");
    assert!(!labels.iter().any(|l| l.starts_with('-')), "{labels:?}");

    let p = sta_plot::inspect::Picture::read_png(&png).unwrap();
    assert_eq!((p.width, p.height), (1500, 900));
    // the title (the first line of text) and the x-axis label under the bottom row ("t (s)",
    // the last line) at least 12 px of ink
    let lines = p.text_lines(90);
    let (first, last) = (lines[0], lines[lines.len() - 1]);
    assert!(first.1 >= 12, "title {first:?}");
    assert!(last.1 >= 12, "axis label {last:?}");
    // tick labels: the digits under the bottom-left panel, 10 px of ink at the 16 px font
    // (DejaVu's digits are 0.63 of plotters' font size; a 12 px font would give 7.5)
    let ticks = p.crop(0, last.0 - 40, p.width / 3, last.0).text_lines(90);
    assert!(ticks.iter().any(|t| t.1 >= 9), "{ticks:?}");
    // nothing within 4 px of the edge
    assert_eq!(p.margin_ink(4), 0);
    // the cart position (top right) runs flat at the end: at least 2 px there, no breaks
    let panel = p.crop(2 * p.width / 3, 60, p.width, p.height / 2 - 60);
    let (thinnest, gaps) = panel.line_thickness(FIRST_SERIES).unwrap();
    assert!(thinnest >= 2 && gaps == 0, "{thinnest} px, {gaps} gaps");
}
