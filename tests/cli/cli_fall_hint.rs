//! The one line of a fall names the likely cause when the run shows it: an inverted plant
//! that falls early and whose same move hanging ends standing (a crane's load run without
//! `--system hanging`) asks "did you mean --system hanging?"; a late fall, or one that hanging
//! would not cure, does not.

use crate::common;

use common::run;

const HINT: &str = "did you mean --system hanging?";

fn fall(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 3, "{out}{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("the pendulum fell at t = "), "{err}");
    err
}

#[test]
fn a_crane_move_run_inverted_asks_for_hanging() {
    // a crane's move: 8 m of rope, 20 m in 60 s; inverted it falls at 26 s, hanging it
    // arrives
    let crane = ["--l", "8", "--d", "20", "--tf", "60"];
    for command in ["simulate", "plot"] {
        let mut args = vec![command];
        args.extend(crane);
        let png = common::tmp("hint.png");
        if command == "plot" {
            args.extend(["--out", png.to_str().unwrap()]);
        }
        let err = fall(&args);
        assert!(err.trim_end().ends_with(HINT), "{err}");
    }
    let mut hanging = vec!["simulate", "--system", "hanging"];
    hanging.extend(crane);
    common::ok(&hanging);
}

#[test]
fn a_fall_that_hanging_would_not_cure_has_no_hint() {
    // 20 m in 1 s on a 1 m link: hanging, the load swings over too
    let err = fall(&["simulate", "--l", "1", "--d", "20", "--tf", "1"]);
    assert!(!err.contains(HINT), "{err}");
    // an inverted design too fast for the exact model falls late, at 2.7 of 3 s
    let err = fall(&["simulate", "--l", "1", "--d", "2", "--tf", "3"]);
    assert!(!err.contains(HINT), "{err}");
    let err = fall(&[
        "simulate", "--l", "1", "--d", "20", "--tf", "1", "--system", "hanging",
    ]);
    assert!(!err.contains(HINT), "{err}");
}
