//! `sta plot --beside`: the user's own move drawn with the same move in other ansätze (the
//! paper's `poly7` among them), each dotted in its own colour, named in the title and legend.

use crate::common;

use common::{fails, ok, tmp};

/// The second colour of the palette, the first design beside a one-link move.
const BESIDE: [u8; 3] = [213, 94, 0];

fn count(p: &sta_plot::inspect::Picture, colour: [u8; 3]) -> usize {
    (0..p.height)
        .flat_map(|y| (0..p.width).map(move |x| (x, y)))
        .filter(|&(x, y)| p.pixel(x, y) == colour)
        .count()
}

const MOVE: [&str; 8] = ["--l", "10", "--d", "2", "--tf", "6", "--ansatz", "exact"];

#[test]
fn the_paper_design_is_drawn_beside_the_users_move() {
    let (own, both) = (tmp("own.png"), tmp("beside.png"));
    let mut a = vec!["plot"];
    a.extend(MOVE);
    a.extend(["--points", "301", "--out", own.to_str().unwrap()]);
    ok(&a);
    let mut b = vec!["plot"];
    b.extend(MOVE);
    b.extend(["--points", "301", "--beside", "poly7", "--out"]);
    b.push(both.to_str().unwrap());
    ok(&b);
    let p0 = sta_plot::inspect::Picture::read_png(&own).unwrap();
    let p1 = sta_plot::inspect::Picture::read_png(&both).unwrap();
    assert_eq!((p1.width, p1.height), (p0.width, p0.height));
    // the beside curves are there, in their colour, and only with --beside
    assert_eq!(count(&p0, BESIDE), 0);
    assert!(count(&p1, BESIDE) > 500, "{} px", count(&p1, BESIDE));
    // and the picture still keeps clear of its edge, its title at least 12 px high
    assert_eq!(p1.margin_ink(4), 0);
    assert!(p1.text_lines(90)[0].1 >= 12);
}

#[test]
fn every_design_beside_is_named_in_title_and_legend() {
    let svg = tmp("beside.svg");
    let mut a = vec!["plot"];
    a.extend(MOVE);
    a.extend(["--points", "201", "--beside", "poly7,fourier:8", "--out"]);
    a.push(svg.to_str().unwrap());
    ok(&a);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("and poly7 (dotted) and fourier:8 (dotted)"),
        "title"
    );
    // legend entries (text is drawn as labelled paths): the move's own design on the four
    // cart panels, both others there and on the swing angle and the phase portrait
    let entries = |name: &str| text.matches(&format!("aria-label=\"{name}\"")).count();
    assert_eq!(entries("exact:poly7"), 4);
    assert_eq!(entries("poly7"), 6);
    assert_eq!(entries("fourier:8"), 6);
}

#[test]
fn a_design_beside_that_cannot_be_made_is_one_line() {
    let out = tmp("never.png");
    let mut a = vec!["plot"];
    a.extend(MOVE);
    a.extend(["--beside", "nosuch", "--out", out.to_str().unwrap()]);
    fails(&a, 2, "nosuch");
    let mut b = vec!["plot"];
    b.extend(MOVE);
    b.extend([
        "--beside",
        "poly7",
        "--sensitivity",
        "l",
        "--out",
        out.to_str().unwrap(),
    ]);
    fails(&b, 2, "--beside");
}
