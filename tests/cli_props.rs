//! Property test of the command line: random argument vectors for every subcommand, from
//! plausible ranges and from the extremes (0, negative, ±1e308, subnormal, NaN text, huge
//! counts, unknown names), run on the real binary. Whatever the input, `sta` must answer
//! honestly: no panic, an exit code in {0, 2, 3, 4}, exactly one line on stderr when it fails,
//! a bounded run time, and on success with `--format json` no null outside the documented
//! ones, the cart at d and at rest, peaks ≥ 0.
//!
//! `PROPTEST_CASES` scales the run (default 300, under a minute on two cores with the debug
//! binary); see the README for a run of 10⁵ cases.

mod common;

use std::io::Read;
use std::process::Stdio;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use serde_json::Value;

/// Longest a single invocation may take (debug binary, two busy cores): the heaviest inputs,
/// a least-peak LP on bernstein:40 refined by exchange, take about a minute in a debug build.
const TIME_LIMIT: Duration = Duration::from_secs(180);

fn extreme() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1.7976931348623157e308".to_string()),
        Just("1e-308".to_string()),
        Just("5e-324".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e-200".to_string()),
        Just("1e200".to_string()),
        Just("abc".to_string()),
    ]
}

/// A real number: mostly from `lo..hi`, sometimes an extreme.
fn num(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![4 => (lo..hi).prop_map(|v| format!("{v}")), 1 => extreme()]
}

/// A count: mostly small, sometimes zero, huge or not a number.
fn count(lo: usize, hi: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (lo..hi).prop_map(|v| v.to_string()),
        1 => Just("0".to_string()),
        1 => Just("18446744073709551615".to_string()),
        1 => Just("100001".to_string()),
        1 => Just("-3".to_string()),
    ]
}

fn ansatz() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => Just("poly7".to_string()),
        1 => Just("poly:9".to_string()),
        1 => Just("poly:8".to_string()),
        1 => Just("fourier:8".to_string()),
        2 => Just("bernstein:16".to_string()),
        1 => Just("bernstein:40".to_string()),
        1 => Just("bernstein:1000".to_string()),
        1 => Just("poly:11".to_string()),
        1 => Just("exact".to_string()),
        1 => Just("nope".to_string()),
    ]
}

/// Optional design options: limits, objective, robustness.
fn options() -> impl Strategy<Value = Vec<String>> {
    let opt = |flag: &'static str, s: BoxedStrategy<String>| prop_oneof![3 => Just(Vec::<String>::new()), 1 => s.prop_map(move |v| vec![flag.to_string(), v])];
    (
        opt("--a-max", num(0.05, 5.0).boxed()),
        opt("--v-max", num(0.1, 5.0).boxed()),
        opt("--x-min", num(-3.0, 1.0).boxed()),
        opt("--theta-max", num(1.0, 89.0).boxed()),
        prop_oneof![4 => Just(vec![]), 1 => Just(vec!["--robust".to_string()])],
        prop_oneof![
            4 => Just(vec![]),
            1 => Just(vec!["--objective".to_string(), "peak-accel".to_string()]),
            1 => Just(vec!["--objective".to_string(), "bogus".to_string()]),
        ],
        prop_oneof![4 => Just(vec![]), 1 => Just(vec!["--system".to_string(), "hanging".to_string()])],
    )
        .prop_map(|(a, b, c, d, e, f, g)| [a, b, c, d, e, f, g].concat())
}

/// Link lengths: mostly one number, sometimes a chain's list (`1.2,0.7`, three links), a
/// malformed list (an empty item, an extreme entry).
fn lengths() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => num(0.1, 30.0),
        2 => (0.2f64..5.0, 0.2f64..5.0).prop_map(|(a, b)| format!("{a},{b}")),
        1 => (0.2f64..3.0, 0.2f64..3.0, 0.2f64..3.0).prop_map(|(a, b, c)| format!("{a},{b},{c}")),
        1 => (0.2f64..5.0, extreme()).prop_map(|(a, b)| format!("{a},{b}")),
        1 => Just("1,,2".to_string()),
        1 => Just(",".to_string()),
    ]
}

/// Optional link masses: none, a list (maybe of the wrong length), a malformed one.
fn masses() -> impl Strategy<Value = Vec<String>> {
    prop_oneof![
        6 => Just(vec![]),
        2 => (0.1f64..5.0, 0.1f64..5.0).prop_map(|(a, b)| flag("--m", format!("{a},{b}"))),
        1 => (0.1f64..5.0).prop_map(|a| flag("--m", format!("{a}"))),
        1 => Just(flag("--m", "1,0".into())),
    ]
}

fn flag(name: &str, v: String) -> Vec<String> {
    vec![name.to_string(), v]
}

fn design() -> impl Strategy<Value = Vec<String>> {
    (
        lengths(),
        num(-10.0, 20.0),
        num(0.2, 20.0),
        ansatz(),
        options(),
        prop::bool::ANY,
        masses(),
    )
        .prop_map(|(l, d, tf, a, o, g, m)| {
            let mut v = vec!["design".to_string()];
            v.extend(flag("--l", l));
            v.extend(m);
            v.extend(flag("--d", d));
            v.extend(flag("--tf", tf));
            v.extend(flag("--ansatz", a));
            if g {
                v.extend(flag("--g", "14.3".into()));
            }
            v.extend(o);
            v
        })
}

fn simulate() -> impl Strategy<Value = Vec<String>> {
    (
        design(),
        prop_oneof![3 => Just(vec![]), 1 => Just(vec!["--high-accuracy".to_string()])],
        prop_oneof![3 => Just(vec![]), 1 => num(1e-13, 1e-6).prop_map(|r| flag("--rtol", r)), 1 => Just(flag("--rtol", "1".into()))],
        prop_oneof![4 => Just(vec![]), 1 => num(0.5, 30.0).prop_map(|l| flag("--plant-l", l)), 1 => lengths().prop_map(|l| flag("--plant-l", l))],
    )
        .prop_map(|(mut v, h, r, p)| {
            v[0] = "simulate".into();
            v.extend(h);
            v.extend(r);
            v.extend(p);
            v
        })
}

fn sweep() -> impl Strategy<Value = Vec<String>> {
    (
        num(0.5, 30.0),
        num(-10.0, 20.0),
        num(0.5, 5.0),
        num(5.0, 15.0),
        count(1, 12),
        ansatz(),
    )
        .prop_map(|(l, d, a, b, n, z)| {
            let mut v = vec!["sweep".to_string()];
            for (f, x) in [
                ("--l", l),
                ("--d", d),
                ("--tf-min", a),
                ("--tf-max", b),
                ("--points", n),
                ("--ansatz", z),
            ] {
                v.extend(flag(f, x));
            }
            v
        })
}

fn optimal_tf() -> impl Strategy<Value = Vec<String>> {
    (
        num(0.5, 30.0),
        num(-10.0, 20.0),
        count(2, 30),
        ansatz(),
        prop::bool::ANY,
    )
        .prop_map(|(l, d, n, z, range)| {
            let mut v = vec!["optimal-tf".to_string()];
            for (f, x) in [
                ("--l", l),
                ("--d", d),
                ("--scan-points", n),
                ("--ansatz", z),
            ] {
                v.extend(flag(f, x));
            }
            if range {
                v.extend(flag("--tf-min", "1".into()));
                v.extend(flag("--tf-max", "12".into()));
            }
            v
        })
}

fn grid() -> impl Strategy<Value = String> {
    (num(0.5, 5.0), num(5.0, 12.0), count(1, 3)).prop_map(|(a, b, n)| format!("{a}:{b}:{n}"))
}

fn map() -> impl Strategy<Value = Vec<String>> {
    (
        grid(),
        grid(),
        count(2, 20),
        prop_oneof![Just("poly7".to_string()), ansatz()],
    )
        .prop_map(|(d, l, n, z)| {
            let mut v = vec!["map".to_string()];
            for (f, x) in [
                ("--d", d),
                ("--l", l),
                ("--scan-points", n),
                ("--ansatz", z),
            ] {
                v.extend(flag(f, x));
            }
            v
        })
}

fn figures() -> impl Strategy<Value = Vec<String>> {
    // only the refusals: a real run draws every figure and takes minutes
    prop_oneof![
        Just(vec!["figures", "--out", "/proc/sta-cannot-write"]),
        Just(vec![
            "figures",
            "--out",
            "/tmp",
            "--fig4-points",
            "18446744073709551615"
        ]),
        Just(vec!["figures", "--out", "/tmp", "--rtol", "1"]),
        Just(vec!["figures", "--out", "/tmp", "--designs", "nope"]),
    ]
    .prop_map(|v| v.into_iter().map(String::from).collect())
}

/// Where the commands that write files write them: one directory per test process.
fn out_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sta-props-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// An output file: mostly a writable one of the command's kinds, sometimes an unwritable
/// place or a name of no known kind.
fn out_file(kinds: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::sample::select(kinds).prop_map(|k| out_dir().join(format!("out.{k}")).display().to_string()),
        1 => prop::sample::select(kinds).prop_map(|k| format!("/proc/sta-cannot-write/out.{k}")),
        1 => Just(out_dir().join("out.txt").display().to_string()),
    ]
}

/// A design's options after the subcommand's name: `design()` without its first word.
fn design_options() -> impl Strategy<Value = Vec<String>> {
    design().prop_map(|v| v[1..].to_vec())
}

fn export() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        prop_oneof![
            3 => Just(vec![]),
            2 => num(1.0, 200.0).prop_map(|r| flag("--rate", r)),
            2 => num(0.01, 1.0).prop_map(|r| flag("--dt", r)),
        ],
        prop_oneof![4 => Just(vec![]), 1 => out_file(&["csv", "json"]).prop_map(|f| flag("--out", f))],
    )
        .prop_map(|(o, r, f)| [vec!["export".to_string()], o, r, f].concat())
}

fn min_time() -> impl Strategy<Value = Vec<String>> {
    (
        lengths(),
        num(-10.0, 20.0),
        prop_oneof![
            Just("poly7".to_string()),
            Just("bernstein:16".to_string()),
            ansatz()
        ],
        options(),
        prop_oneof![
            2 => Just(vec![]),
            1 => num(0.01, 5.0).prop_map(|t| flag("--theta-final-max", t)),
            1 => num(1.01, 10.0).prop_map(|g| flag("--growth", g)),
        ],
    )
        .prop_map(|(l, d, a, o, extra)| {
            let mut v = vec!["min-time".to_string()];
            v.extend(flag("--l", l));
            v.extend(flag("--d", d));
            v.extend(flag("--ansatz", a));
            v.extend(o);
            v.extend(extra);
            v
        })
}

fn track() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        prop_oneof![
            3 => Just(vec![]),
            // a few runs, or counts out of range (each run is three simulations)
            2 => (1usize..8).prop_map(|n| flag("--runs", n.to_string())),
            1 => prop::sample::select(&["0", "-3", "2000000", "18446744073709551615"][..])
                .prop_map(|n| flag("--runs", n.to_string())),
        ],
        prop_oneof![
            3 => Just(vec![]),
            1 => num(0.0, 5.0).prop_map(|t| flag("--theta0-deg", t)),
            1 => num(0.0, 0.5).prop_map(|t| flag("--noise-deg", t)),
            1 => num(0.0, 5.0).prop_map(|t| flag("--settle", t)),
            1 => num(0.0, 50.0).prop_map(|t| flag("--delay-ms", t)),
        ],
    )
        .prop_map(|(o, r, e)| {
            let mut v = [vec!["track".to_string()], o, r, e].concat();
            // track's output is a table or JSON
            if let Some(i) = v.iter().position(|a| a == "--format") {
                v.drain(i..=i + 1);
            }
            v
        })
}

fn plot() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        out_file(&["png", "svg"]),
        prop_oneof![3 => Just(vec![]), 1 => count(2, 400).prop_map(|n| flag("--points", n))],
    )
        .prop_map(|(o, f, p)| [vec!["plot".to_string()], o, flag("--out", f), p].concat())
}

fn animate() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        // strips of frames (a GIF of every frame takes seconds in a debug build)
        out_file(&["svg", "png"]),
        prop_oneof![
            2 => (2usize..6).prop_map(|n| flag("--frames", n.to_string())),
            1 => count(2, 6).prop_map(|n| flag("--frames", n)),
        ],
        prop_oneof![3 => Just(vec![]), 1 => num(1.0, 30.0).prop_map(|f| flag("--fps", f)), 1 => num(0.0, 2.0).prop_map(|h| flag("--hold", h))],
    )
        .prop_map(|(o, f, n, e)| {
            let mut v = [vec!["animate".to_string()], o, flag("--out", f), n, e].concat();
            if let Some(i) = v.iter().position(|a| a == "--format") {
                v.drain(i..=i + 1);
            }
            v
        })
}

fn command() -> impl Strategy<Value = Vec<String>> {
    let format = prop_oneof![
        3 => Just(vec!["--format".to_string(), "json".to_string()]),
        1 => Just(vec![]),
        1 => Just(vec!["--format".to_string(), "csv".to_string()]),
    ];
    (
        prop_oneof![
            4 => design(),
            4 => simulate(),
            2 => sweep(),
            2 => optimal_tf(),
            1 => map(),
            1 => figures(),
            1 => export(),
            1 => min_time(),
            1 => track(),
            1 => plot(),
            1 => animate(),
        ],
        format,
    )
        .prop_map(|(mut v, f)| {
            // figures, plot and animate write files; track takes table or JSON only
            match v[0].as_str() {
                "figures" | "plot" | "animate" => {}
                "track" if f.last().is_some_and(|x| x == "csv") => {}
                _ => v.extend(f),
            }
            v
        })
}

/// Runs `sta args` with a time limit: (exit code, stdout, stderr, elapsed).
fn run(args: &[String]) -> (Option<i32>, String, String, Duration) {
    let start = Instant::now();
    let mut child = common::command()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run sta");
    // drain both pipes on threads so a large output cannot block the child
    let mut so = child.stdout.take().expect("stdout");
    let mut se = child.stderr.take().expect("stderr");
    let to = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = so.read_to_string(&mut s);
        s
    });
    let te = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = se.read_to_string(&mut s);
        s
    });
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let (out, err) = (to.join().unwrap_or_default(), te.join().unwrap_or_default());
    (status.and_then(|s| s.code()), out, err, start.elapsed())
}

/// Keys that may be null in a successful JSON answer: Θ out of range or after a fall, the
/// time of a fall, no optimum found, a sweep point that failed or fell, the fields an exact
/// or non-polynomial design has no value for, and unset options.
const NULLABLE: &[&str] = &[
    "fictitious_angle_deg",
    "fell_at_s",
    "tf_opt_s",
    "omega_tf_opt",
    "theta_final_rad",
    "theta_dot_final_rad_s",
    "note",
    "objective",
    "objective_value",
    "coefficients",
    "cart_coefficients",
    "condition_number",
    "theta_error_estimate_deg",
    "theta_final_max_deg",
    "fictitious_angle_settled_deg",
    "lower_bound_s",
];

fn check_nulls(v: &Value, key: &str, path: &str) -> Result<(), String> {
    match v {
        Value::Null if !NULLABLE.contains(&key) => Err(format!("null at {path}")),
        Value::Array(a) => a
            .iter()
            .try_for_each(|x| check_nulls(x, key, &format!("{path}[]"))),
        // a Monte Carlo's quantiles of a nullable figure (Θ when every run fell) are null too
        Value::Object(_) if NULLABLE.contains(&key) => Ok(()),
        Value::Object(o) => o.iter().try_for_each(|(k, x)| {
            if k == "params" || k == "optimiser" {
                Ok(())
            } else {
                check_nulls(x, k, &format!("{path}.{k}"))
            }
        }),
        _ => Ok(()),
    }
}

fn check_json(args: &[String], out: &str) -> Result<(), String> {
    let v: Value = serde_json::from_str(out).map_err(|e| format!("invalid JSON: {e}"))?;
    check_nulls(&v, "", "")?;
    if let Some(x) = v.get("cart_final_m") {
        let d = v["params"]["d"].as_f64().ok_or("no params.d")?;
        let x = x.as_f64().ok_or("cart_final_m not a number")?;
        if (x - d).abs() > 1e-9 * d.abs() {
            return Err(format!("cart ends at {x:e}, not at d = {d:e}"));
        }
        let v_end = v["cart_final_velocity_m_s"]
            .as_f64()
            .ok_or("no final velocity")?;
        if v_end != 0.0 {
            return Err(format!("cart not at rest: {v_end:e}"));
        }
        for k in [
            "peak_velocity_m_s",
            "peak_acceleration_m_s2",
            "peak_jerk_m_s3",
        ] {
            let p = v[k].as_f64().ok_or(format!("{k} not a number"))?;
            if p < 0.0 {
                return Err(format!("{k} = {p:e} < 0"));
            }
        }
    }
    // an exported trajectory ends at d and at rest
    if let (Some(x), Some(v_s)) = (
        v["data"]["x_m"].as_array().and_then(|a| a.last()),
        v["data"]["v_m_s"].as_array().and_then(|a| a.last()),
    ) {
        let d = v["description"]["d"].as_f64().ok_or("no description.d")?;
        let x = x.as_f64().ok_or("x_m not a number")?;
        if (x - d).abs() > 1e-9 * d.abs().max(1.0) {
            return Err(format!("export ends at {x:e}, not at d = {d:e}"));
        }
        let speed = v_s.as_f64().ok_or("v_m_s not a number")?;
        if speed.abs() > 1e-9 * d.abs().max(1.0) {
            return Err(format!("export not at rest at tf: {speed:e}"));
        }
    }
    let _ = args;
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}

/// One case: the properties of the module documentation.
fn check(args: &[String]) -> Result<(), TestCaseError> {
    let (code, out, err, elapsed) = run(args);
    let shown = args.join(" ");
    prop_assert!(
        code.is_some(),
        "no exit code (killed after {elapsed:?}, hang or signal): sta {shown}"
    );
    let code = code.unwrap_or(-1);
    prop_assert!(code != 101, "panic: sta {shown}\n{err}");
    prop_assert!(
        [0, 2, 3, 4].contains(&code),
        "exit {code}: sta {shown}\n{err}"
    );
    // numbers in messages are short: at most the 20 digits of a count the user typed, never
    // the 309 of 1e308's plain form
    let digits = err
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    prop_assert!(
        digits <= 20,
        "a long number on stderr: sta {}\n{}",
        shown,
        err
    );
    if code != 0 {
        prop_assert_eq!(
            err.lines().count(),
            1,
            "stderr of sta {} (exit {}):\n{}",
            shown,
            code,
            err
        );
    }
    // JSON on stdout: not when the command writes it to a file
    let json = args
        .windows(2)
        .any(|w| w[0] == "--format" && w[1] == "json")
        && !args.iter().any(|a| a == "--out");
    if code == 0 && json {
        if let Err(e) = check_json(args, &out) {
            prop_assert!(false, "{e}: sta {shown}\n{out}");
        }
    }
    Ok(())
}

#[test]
fn every_input_is_answered_honestly() {
    // the nested strategies are deep in a debug build: run on a thread with room
    let worker = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            let config = ProptestConfig {
                cases: cases(),
                failure_persistence: None,
                ..ProptestConfig::default()
            };
            let mut runner = proptest::test_runner::TestRunner::new(config);
            runner
                .run(&command(), |args| check(&args))
                .map_err(|e| e.to_string())
        })
        .expect("spawn");
    if let Err(e) = worker.join().expect("join") {
        panic!("{e}");
    }
}
