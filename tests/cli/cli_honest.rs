//! Regression tests of issue "every input answered honestly": each command that panicked or
//! hung now exits with the documented code and one line (the figures that were wrong are in
//! `cli_honest_figures.rs`).

use crate::common;

use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{fails, json, sta, sta_env};

const HUGE: &str = "18446744073709551615";

#[test]
fn huge_counts_are_refused_with_their_bound() {
    for args in [
        vec![
            "sweep", "--l", "10", "--d", "2", "--tf-min", "3", "--tf-max", "9", "--points", HUGE,
        ],
        vec![
            "sweep",
            "--l",
            "10",
            "--d",
            "2",
            "--tf-min",
            "3",
            "--tf-max",
            "9",
            "--points",
            "100000000",
        ],
        vec!["optimal-tf", "--l", "10", "--d", "2", "--scan-points", HUGE],
        vec!["map", "--d", &format!("1:2:{HUGE}"), "--l", "5:10:2"],
        vec!["map", "--d", "1:2:100000", "--l", "1:2:100000"],
        vec![
            "simulate",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--trace",
            "/tmp/sta-never.csv",
            "--trace-points",
            HUGE,
        ],
        vec!["figures", "--out", "/tmp/sta-never", "--fig4-points", HUGE],
    ] {
        fails(&args, 2, "at most");
    }
}

#[test]
fn a_full_stdout_is_exit_4_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    for args in [
        vec!["design", "--l", "10", "--d", "2", "--tf", "6"],
        vec!["simulate", "--l", "10", "--d", "2", "--tf", "6"],
        vec!["optimal-tf", "--l", "10", "--d", "2", "--scan-points", "8"],
        vec![
            "design", "--l", "10", "--d", "2", "--tf", "6", "--format", "csv",
        ],
    ] {
        let out = common::command()
            .args(&args)
            .stdout(Stdio::from(full.try_clone().unwrap()))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(4), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("cannot write stdout"), "{err}");
    }
    // a trace to a full device, small or large, is the same failure
    for n in ["11", "100000"] {
        fails(
            &[
                "simulate",
                "--l",
                "10",
                "--d",
                "2",
                "--tf",
                "6",
                "--trace",
                "/dev/full",
                "--trace-points",
                n,
            ],
            4,
            "cannot write /dev/full",
        );
    }
}

#[test]
fn an_impossible_thread_count_falls_back() {
    let out = sta_env(
        &["map", "--d", "1:3:2", "--l", "5:10:2", "--format", "json"],
        &[("RAYON_NUM_THREADS", "100000")],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn ill_scaled_designs_end_instead_of_spinning() {
    let start = Instant::now();
    for args in [
        vec![
            "design",
            "--l",
            "1e-200",
            "--d",
            "2",
            "--tf",
            "6",
            "--ansatz",
            "fourier:8",
        ],
        vec![
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "1.7976931348623157e308",
            "--ansatz",
            "bernstein:16",
        ],
        vec![
            "design",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--g",
            "1e300",
            "--ansatz",
            "bernstein:16",
        ],
    ] {
        fails(&args, 4, "");
    }
    assert!(start.elapsed() < Duration::from_secs(60));
}

#[test]
fn figures_that_cannot_be_computed_are_errors_not_nulls() {
    for args in [
        vec![
            "design", "--l", "1e-308", "--d", "2", "--tf", "6", "--format", "json",
        ],
        vec![
            "design", "--l", "10", "--d", "2", "--tf", "1e308", "--format", "json",
        ],
        vec![
            "design", "--l", "10", "--d", "2", "--tf", "6", "--g", "1e308", "--format", "json",
        ],
    ] {
        fails(&args, 4, "out of double precision's range");
    }
}

#[test]
fn one_exit_code_rule() {
    // a cart range that excludes the start is a contradiction: 2, for linear and exact alike
    fails(
        &[
            "design", "--l", "10", "--d", "2", "--tf", "6", "--x-min", "1",
        ],
        2,
        "x_min",
    );
    fails(
        &[
            "design", "--l", "10", "--d", "2", "--tf", "6", "--x-min", "1", "--ansatz", "exact",
        ],
        2,
        "x_min",
    );
    // tolerances of a percent or more
    fails(
        &[
            "simulate", "--l", "10", "--d", "2", "--tf", "6", "--rtol", "1",
        ],
        2,
        "rtol",
    );
    fails(
        &[
            "simulate", "--l", "10", "--d", "2", "--tf", "6", "--atol", "0.5",
        ],
        2,
        "atol",
    );
    // numbers in messages in exponent form, not 309 digits
    let out = sta(&[
        "design",
        "--l",
        "10",
        "--d",
        "2",
        "--tf",
        "6",
        "--ansatz",
        "bernstein:16",
        "--theta-max",
        "1e308",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("1e308") && err.len() < 200, "{err}");
    // an unwritable figure directory
    fails(
        &["figures", "--out", "/proc/sta-cannot-write"],
        4,
        "cannot write",
    );
    // parse errors are one line too
    fails(
        &["optimal-tf", "--l", "10", "--d", "2", "--tf", "3"],
        2,
        "--tf",
    );
    fails(&["design", "--l", "10", "--d", "2"], 2, "--tf");
    // the rule is in the help
    let help = String::from_utf8_lossy(&sta(&["--help"]).stdout).to_string();
    for needle in [
        "Exit codes",
        "2  the input",
        "3  the pendulum (a link of a chain) fell",
        "4  a numerical failure",
        "100000",
    ] {
        assert!(help.contains(needle), "{needle}");
    }
}

/// The longest run of decimal digits in `s`.
fn longest_digits(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

#[test]
fn numbers_in_messages_are_short() {
    for (args, code) in [
        (vec!["design", "--l", "1e-308", "--d", "2", "--tf", "6"], 4),
        (
            vec![
                "design", "--l", "10", "--d", "2", "--tf", "6", "--g", "1e308",
            ],
            4,
        ),
        (
            vec!["design", "--l", "1,1e-308", "--d", "2", "--tf", "6"],
            4,
        ),
        (
            vec![
                "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--growth", "1e300",
            ],
            2,
        ),
        (
            vec![
                "min-time",
                "--l",
                "10",
                "--d",
                "2",
                "--a-max",
                "1",
                "--theta-final-max",
                "-1e300",
            ],
            2,
        ),
        (
            vec![
                "animate",
                "--l",
                "10",
                "--d",
                "2",
                "--tf",
                "6",
                "--out",
                "/tmp/sta-x.gif",
                "--fps",
                "1e300",
            ],
            2,
        ),
        (
            vec![
                "animate",
                "--l",
                "10",
                "--d",
                "2",
                "--tf",
                "6",
                "--out",
                "/tmp/sta-x.gif",
                "--hold",
                "-1e300",
            ],
            2,
        ),
        (
            vec![
                "track", "--l", "10", "--d", "2", "--tf", "6", "--settle", "-1e300",
            ],
            2,
        ),
        (
            vec![
                "sweep", "--l", "10", "--d", "2", "--tf-min", "1", "--tf-max", "-1e308",
            ],
            2,
        ),
        (
            vec![
                "min-time",
                "--l",
                "10",
                "--d",
                "2",
                "--x-min",
                "1.7976931348623157e308",
            ],
            2,
        ),
    ] {
        let out = sta(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(longest_digits(&err) <= 20, "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: {err}");
    }
}

#[test]
fn min_time_to_a_full_stdout_and_errors_to_a_full_stderr_are_no_panics() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    let out = common::command()
        .args(["min-time", "--l", "10", "--d", "2", "--a-max", "1"])
        .stdout(Stdio::from(full.try_clone().unwrap()))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("cannot write stdout"), "{err}");
    // the error line cannot be written either: the exit code still tells what happened
    let out = common::command()
        .args(["design", "--l", "x", "--d", "2", "--tf", "6"])
        .stderr(Stdio::from(full))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn an_unwritable_picture_names_the_file() {
    let dir = std::env::temp_dir().join(format!("sta-no-such-dir-{}", std::process::id()));
    for (cmd, ext) in [
        ("plot", "png"),
        ("plot", "svg"),
        ("animate", "gif"),
        ("animate", "png"),
        ("animate", "svg"),
    ] {
        let path = dir.join(format!("x.{ext}"));
        let path = path.to_str().unwrap();
        let err = fails(
            &[cmd, "--l", "10", "--d", "2", "--tf", "6", "--out", path],
            4,
            &format!("cannot create {path}: "),
        );
        assert!(!err.contains("Os {") && !err.contains("Error("), "{err}");
    }
}

#[test]
fn a_fall_is_exit_3_however_long_the_move() {
    // the linear comparison has no fall: its state overflows on an unstable plant at ω tf in
    // the hundreds, long after the exact model fell; the fall decides, as in `sweep`
    for tf in ["30", "500", "100000"] {
        let sweep = json(&[
            "sweep", "--l", "10", "--d", "2", "--tf-min", tf, "--tf-max", tf, "--points", "1",
            "--format", "json",
        ]);
        let at = sweep["points"][0]["fell_at_s"].as_f64().unwrap();
        for trace in [false, true] {
            let path = std::env::temp_dir().join(format!("sta-fall-{}.csv", std::process::id()));
            let mut args = vec!["simulate", "--l", "10", "--d", "2", "--tf", tf];
            if trace {
                args.extend(["--trace", path.to_str().unwrap()]);
            }
            let err = fails(&args, 3, "the pendulum fell");
            let _ = std::fs::remove_file(&path);
            let at = sta::core::figure_text(at);
            assert!(
                err.contains(&format!("t = {at} s")),
                "tf {tf}: {err} vs {at}"
            );
        }
    }
}

#[test]
fn a_chain_range_that_excludes_the_start_is_exit_2() {
    // the same contradiction as for a single link, for the exact design by shooting too
    for (l, d, flag, x, ansatz) in [
        ("1,0.8", "2", "--x-min", "1", "exact"),
        ("1,0.8", "2", "--x-max", "1", "exact"),
        ("1,0.8", "-2", "--x-max", "-1", "exact"),
        ("1", "2", "--x-min", "1", "exact-shooting"),
        ("1,0.8", "2", "--x-min", "1", "bernstein:24"),
    ] {
        fails(
            &[
                "design", "--l", l, "--d", d, "--tf", "6", flag, x, "--ansatz", ansatz,
            ],
            2,
            &flag[2..].replace('-', "_"),
        );
    }
}
