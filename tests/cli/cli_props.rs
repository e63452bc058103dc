//! Property test of the command line: random argument vectors for every subcommand, from
//! plausible ranges and from the extremes (0, negative, ±1e308, subnormal, NaN text, huge
//! counts and rates, links of 1e-9 m, large bases on chains, unknown names), run on the real
//! binary; design files saved by `sta design --save`, corrupted (an edited length, mass,
//! orientation, limit, label or coefficient, an unknown key, a truncated file, another
//! version) and loaded by every command that reads them; and `--save -` piped into
//! `--load -`. Whatever the input, `sta` must answer honestly: no panic, an exit code in
//! {0, 2, 3, 4}, exactly one line on stderr when it fails, a run within its wall-time limit
//! and below 1 GiB of resident memory, on success with `--format json` no null outside the
//! documented ones, the cart at d and at rest, peaks ≥ 0; an edited design file is refused
//! (exit 2) and an unedited one is read.
//!
//! `PROPTEST_CASES` scales the run (default 300 with the debug binary); see the README for a
//! run of 20 000 cases on the release binary.

use crate::common;

use std::time::Duration;

use proptest::prelude::*;
use serde_json::Value;

use common::measured::{run_measured, Measured};

mod arguments;
use arguments::*;

/// Longest a single invocation may take on two busy cores: in a debug build the heaviest
/// inputs (a least-peak LP on bernstein:40 refined by exchange) take about a minute; the
/// release binary is ten times faster, and the largest export (10^7 samples as JSON) takes
/// seconds.
const TIME_LIMIT: Duration = if cfg!(debug_assertions) {
    Duration::from_secs(180)
} else {
    Duration::from_secs(60)
};

/// Longest an export may take: up to 10^7 samples of a four-link chain, whose angles are sums
/// of up to ten derivatives of the flat output, each evaluated once, take minutes.
const EXPORT_TIME_LIMIT: Duration = Duration::from_secs(300);

/// The wall-time limit of `args`.
fn time_limit(args: &[String]) -> Duration {
    if args.first().is_some_and(|a| a == "export") {
        EXPORT_TIME_LIMIT.max(TIME_LIMIT)
    } else {
        TIME_LIMIT
    }
}

/// Most resident memory of a single invocation: 1 GiB, whatever the input.
const RSS_LIMIT: u64 = 1 << 30;

/// Most stdout kept for the JSON checks (a larger output is counted, not kept).
const KEEP_STDOUT: usize = 64 << 20;

/// An edit of a saved design file (`None`: none, the file must load).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Edit {
    None,
    /// The first link 1 % longer.
    Length,
    /// Masses given where there were none, or changed.
    Mass,
    /// Inverted for hanging, or the other way.
    System,
    /// A limit that was not there.
    Limit,
    /// An unknown key among the limits.
    UnknownLimit,
    /// Another label.
    Label,
    /// A coefficient changed.
    Coefficient,
    /// The file cut in half.
    Truncated,
    /// The file said to be of version 1, or of a future one.
    Version(u64),
    /// The check removed from a version-3 file.
    NoCheck,
}

/// A case: an argument vector; a design saved, edited and loaded by another command; or a
/// design written to stdout with `--save -` and read from stdin with `--load -`.
#[derive(Debug, Clone)]
enum Case {
    Args(Vec<String>),
    Load {
        design: Vec<String>,
        edit: Edit,
        consumer: Vec<String>,
    },
    Pipe {
        design: Vec<String>,
        consumer: Vec<String>,
    },
}

/// A design that usually succeeds: a pendulum or a chain of two to four links, hanging or
/// inverted, in a few bases, sometimes under a limit.
fn saved_design() -> impl Strategy<Value = Vec<String>> {
    (
        prop_oneof![
            2 => (0.3f64..5.0).prop_map(|a| format!("{a}")),
            3 => (0.3f64..3.0, 0.3f64..3.0).prop_map(|(a, b)| format!("{a},{b}")),
            1 => (0.3f64..2.0, 0.3f64..2.0, 0.3f64..2.0).prop_map(|(a, b, c)| format!("{a},{b},{c}")),
            1 => Just("1,1,1,1".to_string()),
        ],
        0.1f64..3.0,
        2.0f64..8.0,
        prop::sample::select(&["", "bernstein:20", "fourier:8", "poly:15", "exact"][..]),
        prop::bool::ANY,
        prop_oneof![3 => Just(vec![]), 1 => (1.0f64..5.0).prop_map(|a| flag("--a-max", format!("{a}")))],
    )
        .prop_map(|(l, d, tf, ansatz, hanging, limit)| {
            let mut v = vec!["design".to_string()];
            v.extend(flag("--l", l));
            v.extend(flag("--d", format!("{d}")));
            v.extend(flag("--tf", format!("{tf}")));
            if !ansatz.is_empty() {
                v.extend(flag("--ansatz", ansatz.to_string()));
            }
            if hanging {
                v.extend(flag("--system", "hanging".into()));
            }
            v.extend(limit);
            v
        })
}

/// A command that reads a design file, with its other arguments (`FILE` is replaced).
fn consumer() -> impl Strategy<Value = Vec<String>> {
    let svg = out_dir().join("load.svg").display().to_string();
    let gif = out_dir().join("load.gif").display().to_string();
    prop_oneof![
        Just(vec![
            "simulate".to_string(),
            "--format".into(),
            "json".into()
        ]),
        Just(vec!["export".to_string(), "--rate".into(), "20".into()]),
        Just(vec![
            "export".to_string(),
            "--format".into(),
            "json".into(),
            "--rate".into(),
            "5".into()
        ]),
        Just(vec![
            "plot".to_string(),
            "--out".into(),
            svg.clone(),
            "--points".into(),
            "50".into()
        ]),
        Just(vec![
            "animate".to_string(),
            "--out".into(),
            svg,
            "--frames".into(),
            "2".into()
        ]),
        Just(vec![
            "animate".to_string(),
            "--out".into(),
            gif,
            "--fps".into(),
            "2".into(),
            "--hold".into(),
            "0".into()
        ]),
        Just(vec!["track".to_string(), "--format".into(), "json".into()]),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        4 => Just(Edit::None),
        2 => Just(Edit::Length),
        1 => Just(Edit::Mass),
        2 => Just(Edit::System),
        1 => Just(Edit::Limit),
        2 => Just(Edit::UnknownLimit),
        2 => Just(Edit::Label),
        1 => Just(Edit::Coefficient),
        1 => Just(Edit::Truncated),
        1 => Just(Edit::Version(1)),
        1 => Just(Edit::Version(4)),
        1 => Just(Edit::NoCheck),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    prop_oneof![
        12 => command().prop_map(Case::Args),
        2 => (saved_design(), edit(), consumer())
            .prop_map(|(design, edit, consumer)| Case::Load { design, edit, consumer }),
        1 => (saved_design(), consumer()).prop_map(|(design, consumer)| Case::Pipe { design, consumer }),
    ]
}

/// Runs `sta args` (stdin: `input`) within the limits. With `STA_PROPS_LOG=FILE` each run
/// appends a line to FILE — exit code, wall time, peak memory, arguments — for a long run's
/// account of what it covered.
fn run(args: &[String], input: Option<&[u8]>) -> Measured {
    let m = run_measured(args, input, time_limit(args), KEEP_STDOUT);
    if let Ok(log) = std::env::var("STA_PROPS_LOG") {
        use std::io::Write;
        if let Ok(mut f) = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(log)
        {
            let _ = writeln!(
                f,
                "{:?}\t{:.3}\t{}\t{}",
                m.code,
                m.elapsed.as_secs_f64(),
                m.max_rss >> 20,
                args.join(" ")
            );
        }
    }
    m
}

/// Keys that may be null in a successful JSON answer: Θ out of range or after a fall, the
/// time of a fall, no optimum found, a sweep point that failed or fell, the fields an exact
/// or non-polynomial design has no value for, and unset options (a Monte Carlo's track ends,
/// null when the track is unbounded).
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
    "design_plant_deg",
    "true_plant_deg",
    "x_min",
    "x_max",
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
            // the input as given (an unset option is null there)
            if k == "params" || k == "optimiser" || k == "description" {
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

/// The properties every run has: it ended by itself within its time and memory, without a
/// panic, with a documented exit code and one line on stderr when it failed, no long
/// number in that line, and valid JSON when it succeeded with `--format json` on stdout.
fn check_run(args: &[String], m: &Measured) -> Result<(), TestCaseError> {
    let shown = args.join(" ");
    let err = &m.stderr;
    prop_assert!(
        !m.timed_out,
        "over the time limit of {:?} (killed): sta {shown}",
        time_limit(args)
    );
    prop_assert!(
        m.max_rss <= RSS_LIMIT,
        "{} MiB of resident memory (limit {} MiB), {:?}: sta {shown}",
        m.max_rss >> 20,
        RSS_LIMIT >> 20,
        m.elapsed
    );
    prop_assert!(
        m.code.is_some(),
        "no exit code (signal {:?} after {:?}): sta {shown}\n{err}",
        m.signal,
        m.elapsed
    );
    let code = m.code.unwrap_or(-1);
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
        prop_assert!(err.starts_with("error: "), "sta {shown}: {err}");
    }
    // JSON on stdout: not when the command writes it to a file
    let json = args
        .windows(2)
        .any(|w| w[0] == "--format" && w[1] == "json")
        && !args.iter().any(|a| a == "--out")
        && !args.windows(2).any(|w| w[0] == "--save" && w[1] == "-");
    if code == 0 && json && m.stdout_whole() {
        if let Err(e) = check_json(args, &String::from_utf8_lossy(&m.stdout)) {
            prop_assert!(false, "{e}: sta {shown}");
        }
    }
    Ok(())
}

/// A file's JSON with `edit` applied, as text.
fn edited(text: &str, edit: Edit) -> String {
    let mut v: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(_) => return text.to_string(),
    };
    let plant = &mut v["description"]["plant"];
    match edit {
        Edit::None => {}
        Edit::Length => {
            let l0 = plant["l"][0].as_f64().unwrap_or(1.0);
            plant["l"][0] = Value::from(l0 * 1.01);
        }
        Edit::Mass => {
            let n = plant["l"].as_array().map_or(1, Vec::len);
            plant["m"] = Value::from((0..n).map(|k| 1.0 + k as f64).collect::<Vec<f64>>());
            if n == 1 {
                // a pendulum's mass does not enter its design: move g instead
                let g = plant["g"].as_f64().unwrap_or(9.81);
                plant["g"] = Value::from(g * 1.001);
            }
        }
        Edit::System => {
            let flipped = if plant["system"] == "hanging" {
                "inverted"
            } else {
                "hanging"
            };
            plant["system"] = Value::from(flipped);
        }
        Edit::Limit => {
            v["description"]["choice"]["limits"]["v_max"] = Value::from(1e3);
        }
        Edit::UnknownLimit => {
            v["description"]["choice"]["limits"]["a_maxx"] = Value::from(1.0);
        }
        Edit::Label => v["label"] = Value::from("poly7 (edited)"),
        Edit::Coefficient => {
            if let Some(c) = v["basis_coefficients"]
                .as_array_mut()
                .and_then(|c| c.first_mut())
            {
                *c = Value::from(c.as_f64().unwrap_or(0.0) * 1.5 + 1.0);
            }
        }
        Edit::Truncated => return text[..text.len() / 2].to_string(),
        Edit::Version(n) => v["version"] = Value::from(n),
        Edit::NoCheck => {
            if let Some(o) = v.as_object_mut() {
                o.remove("check");
            }
        }
    }
    v.to_string()
}

/// A command that read a design file: an edited file is refused with exit 2 (naming the
/// file), an unedited one is read (whatever the command then finds).
fn check_loaded(
    consumer: &[String],
    m: &Measured,
    edit: Edit,
    file: &str,
) -> Result<(), TestCaseError> {
    check_run(consumer, m)?;
    let shown = consumer.join(" ");
    let about_file = m.stderr.contains(file);
    if edit == Edit::None {
        prop_assert!(
            !about_file,
            "an unedited file refused: sta {shown}\n{}",
            m.stderr
        );
    } else {
        prop_assert!(
            m.code == Some(2) && about_file,
            "an edited file ({edit:?}) not refused: sta {shown} (exit {:?})\n{}",
            m.code,
            m.stderr
        );
    }
    Ok(())
}

/// One case: the properties of the module documentation.
fn check(case: &Case) -> Result<(), TestCaseError> {
    match case {
        Case::Args(args) => check_run(args, &run(args, None)),
        Case::Load {
            design,
            edit,
            consumer,
        } => {
            let file = out_dir().join("saved.json").display().to_string();
            let mut save = design.clone();
            save.extend(flag("--save", file.clone()));
            let m = run(&save, None);
            check_run(&save, &m)?;
            if m.code != Some(0) {
                return Ok(());
            }
            let text =
                std::fs::read_to_string(&file).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let changed = edited(&text, *edit);
            // an edit that happens to change nothing (a limit already at that value) is none
            let edit = if changed
                == Value::to_string(&serde_json::from_str::<Value>(&text).unwrap_or_default())
            {
                Edit::None
            } else {
                *edit
            };
            let target = out_dir().join("edited.json").display().to_string();
            std::fs::write(&target, changed).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut args = consumer.clone();
            args.extend(flag("--load", target.clone()));
            check_loaded(&args, &run(&args, None), edit, &target)
        }
        Case::Pipe { design, consumer } => {
            let mut save = design.clone();
            save.extend(flag("--save", "-".into()));
            let m = run(&save, None);
            check_run(&save, &m)?;
            if m.code != Some(0) {
                return Ok(());
            }
            // the design file alone: one JSON document
            let doc: Result<Value, _> = serde_json::from_slice(&m.stdout);
            prop_assert!(
                doc.is_ok(),
                "--save - is not one JSON document: sta {}",
                save.join(" ")
            );
            let mut args = consumer.clone();
            args.extend(flag("--load", "-".into()));
            check_loaded(
                &args,
                &run(&args, Some(&m.stdout)),
                Edit::None,
                "standard input",
            )
        }
    }
}

/// Runs `cases` cases of the strategy `strategy` builds through [`check`] on a thread with room for the nested
/// strategies, which are deep in a debug build.
fn run_cases<S: Strategy<Value = Case> + 'static>(strategy: fn() -> S, cases: u32) {
    let worker = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let config = ProptestConfig {
                cases,
                failure_persistence: None,
                ..ProptestConfig::default()
            };
            let mut runner = proptest::test_runner::TestRunner::new(config);
            runner
                .run(&strategy(), |c| check(&c))
                .map_err(|e| e.to_string())
        })
        .expect("spawn");
    if let Err(e) = worker.join().expect("join") {
        panic!("{e}");
    }
}

// The cases are split in two tests, which the test harness runs side by side: every case is a
// process or two, and one runner would leave a core idle.

#[test]
fn every_input_is_answered_honestly() {
    run_cases(case, cases().div_ceil(2));
}

#[test]
fn every_command_line_is_answered_honestly() {
    run_cases(|| command().prop_map(Case::Args), cases() / 2);
}
