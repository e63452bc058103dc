//! `sta animate` of the swing-up (`docs/theory.md` §12.4): an inverted pendulum started hanging
//! (`--start-theta-deg 180`) and brought upright by the optimal design. The move starts beyond
//! the fall angle, so it is judged by its end state, not by the fall rule ((T12.10)): the
//! animation has every frame asked for, the first shows the load below the cart and the last
//! shows it above, read from the frames' pixels.

use crate::common;

use common::{ok, tmp};
use sta_plot::inspect::Picture;

/// The load's fill (the last bob's) and the rail's grey in the frames.
const LOAD: [u8; 3] = [213, 94, 0];
const RAIL: [u8; 3] = [150, 150, 150];

/// The mean row of the pixels of `colour` in `p` (rows from the top), `None` without any.
fn mean_row(p: &Picture, colour: [u8; 3]) -> Option<f64> {
    let rows: Vec<u32> = (0..p.height)
        .flat_map(|y| (0..p.width).map(move |x| (x, y)))
        .filter(|&(x, y)| p.pixel(x, y) == colour)
        .map(|(_, y)| y)
        .collect();
    (!rows.is_empty()).then(|| rows.iter().map(|&y| f64::from(y)).sum::<f64>() / rows.len() as f64)
}

/// The row with the most pixels of `colour`: the rail the cart runs on (the cart itself is
/// hardly wider than its pivot at this scale).
fn rail_row(p: &Picture) -> u32 {
    (0..p.height)
        .max_by_key(|&y| (0..p.width).filter(|&x| p.pixel(x, y) == RAIL).count())
        .unwrap_or(0)
}

/// Kelly's pole on a kinematic cart (0.3 kg on 0.5 m, 1 m in 2 s), hanging to upright: the
/// path of the force-driven command (`--cart-mass 1 --objective force-energy`), whose solve
/// takes seconds more.
const SWING_UP: [&str; 18] = [
    "animate",
    "--system",
    "inverted",
    "--l",
    "0.5",
    "--m",
    "0.3",
    "--d",
    "1",
    "--tf",
    "2",
    "--start-theta-deg",
    "180",
    "--ansatz",
    "optimal",
    "--end-accel",
    "free",
    "--max-seconds=600",
];

#[test]
fn the_swing_up_is_animated_from_hanging_to_upright() {
    let png = tmp("swing-up.png");
    let mut args = SWING_UP.to_vec();
    args.extend([
        "--frames",
        "5",
        "--cols",
        "5",
        "--width",
        "240",
        "--height",
        "200",
        "--out",
        png.to_str().unwrap(),
    ]);
    ok(&args);
    let p = Picture::read_png(&png).unwrap();
    // every frame asked for: none is cut by a fall
    assert_eq!((p.width, p.height), (5 * 240, 200));
    let cell = |k: u32| p.crop(k * 240 + 3, 3, (k + 1) * 240 - 3, 197);
    let rows = |c: &Picture| (f64::from(rail_row(c)), mean_row(c, LOAD).unwrap());
    let (rail, load) = rows(&cell(0));
    assert!(
        load > rail + 20.0,
        "t = 0 hangs: load row {load}, rail row {rail}"
    );
    let (rail, load) = rows(&cell(4));
    assert!(
        load < rail - 20.0,
        "t = tf is upright: load row {load}, rail row {rail}"
    );
}
