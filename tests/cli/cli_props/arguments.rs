//! The argument vectors of the command-line property test: plausible values and extremes for
//! every option of every subcommand (design, simulate, sweep, optimal-tf, map, figures, export,
//! min-time, track, plot, animate), drawn by proptest.

use proptest::prelude::*;

pub(super) fn extreme() -> impl Strategy<Value = String> {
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
pub(super) fn num(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![4 => (lo..hi).prop_map(|v| format!("{v}")), 1 => extreme()]
}

/// A count: mostly small, sometimes zero, huge or not a number.
pub(super) fn count(lo: usize, hi: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (lo..hi).prop_map(|v| v.to_string()),
        1 => Just("0".to_string()),
        1 => Just("18446744073709551615".to_string()),
        1 => Just("100001".to_string()),
        1 => Just("-3".to_string()),
    ]
}

pub(super) fn ansatz() -> impl Strategy<Value = String> {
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
        1 => prop::sample::select(&["fourier:200", "fourier:50", "bernstein:60"][..]).prop_map(str::to_string),
    ]
}

/// Optional design options: limits, objective, robustness.
pub(super) fn options() -> impl Strategy<Value = Vec<String>> {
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
pub(super) fn lengths() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => num(0.1, 30.0),
        2 => (0.2f64..5.0, 0.2f64..5.0).prop_map(|(a, b)| format!("{a},{b}")),
        1 => (0.2f64..3.0, 0.2f64..3.0, 0.2f64..3.0).prop_map(|(a, b, c)| format!("{a},{b},{c}")),
        1 => (0.2f64..5.0, extreme()).prop_map(|(a, b)| format!("{a},{b}")),
        1 => Just("1,,2".to_string()),
        1 => Just(",".to_string()),
        1 => prop::sample::select(&["1,1e-9", "1,1e-6", "1e-9", "1e-9,1", "1,1,1,1", "0.5,1,1e-9"][..])
            .prop_map(str::to_string),
    ]
}

/// Optional link masses: none, a list (maybe of the wrong length), a malformed one.
pub(super) fn masses() -> impl Strategy<Value = Vec<String>> {
    prop_oneof![
        6 => Just(vec![]),
        2 => (0.1f64..5.0, 0.1f64..5.0).prop_map(|(a, b)| flag("--m", format!("{a},{b}"))),
        1 => (0.1f64..5.0).prop_map(|a| flag("--m", format!("{a}"))),
        1 => Just(flag("--m", "1,0".into())),
    ]
}

pub(super) fn flag(name: &str, v: String) -> Vec<String> {
    vec![name.to_string(), v]
}

pub(super) fn design() -> impl Strategy<Value = Vec<String>> {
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

/// `design` with the drive's grid: `--sample-rate`, plausible or extreme.
pub(super) fn design_on_grid() -> impl Strategy<Value = Vec<String>> {
    (
        design(),
        prop_oneof![3 => num(10.0, 2000.0), 1 => Just("1e9".to_string())],
    )
        .prop_map(|(mut v, r)| {
            v.extend(flag("--sample-rate", r));
            v
        })
}

pub(super) fn simulate() -> impl Strategy<Value = Vec<String>> {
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

pub(super) fn sweep() -> impl Strategy<Value = Vec<String>> {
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

pub(super) fn optimal_tf() -> impl Strategy<Value = Vec<String>> {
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

pub(super) fn grid() -> impl Strategy<Value = String> {
    (num(0.5, 5.0), num(5.0, 12.0), count(1, 3)).prop_map(|(a, b, n)| format!("{a}:{b}:{n}"))
}

pub(super) fn map() -> impl Strategy<Value = Vec<String>> {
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

pub(super) fn figures() -> impl Strategy<Value = Vec<String>> {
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
pub(super) fn out_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sta-props-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// An output file: mostly a writable one of the command's kinds, sometimes an unwritable
/// place or a name of no known kind.
pub(super) fn out_file(kinds: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::sample::select(kinds).prop_map(|k| out_dir().join(format!("out.{k}")).display().to_string()),
        1 => prop::sample::select(kinds).prop_map(|k| format!("/proc/sta-cannot-write/out.{k}")),
        1 => Just(out_dir().join("out.txt").display().to_string()),
    ]
}

/// A design's options after the subcommand's name: `design()` without its first word.
pub(super) fn design_options() -> impl Strategy<Value = Vec<String>> {
    design().prop_map(|v| v[1..].to_vec())
}

pub(super) fn export() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        prop_oneof![
            3 => Just(vec![]),
            2 => num(1.0, 200.0).prop_map(|r| flag("--rate", r)),
            2 => num(0.01, 1.0).prop_map(|r| flag("--dt", r)),
            1 => num(1.0, 2000.0).prop_map(|r| flag("--sample-rate", r)),
        ],
        prop_oneof![4 => Just(vec![]), 1 => out_file(&["csv", "json"]).prop_map(|f| flag("--out", f))],
    )
        .prop_map(|(o, r, f)| [vec!["export".to_string()], o, r, f].concat())
}

/// `export` at the largest rates and smallest steps, accepted (up to 10^7 samples) or not,
/// to standard output (counted, not kept).
pub(super) fn export_huge() -> impl Strategy<Value = Vec<String>> {
    (
        prop::sample::select(&["10", "1,1", "1,1,1,1", "1,1e-6"][..]),
        prop::sample::select(&["0.5", "6", "10", "12"][..]),
        // a debug build is ten times slower: its largest accepted grids are smaller
        prop::sample::select(if cfg!(debug_assertions) {
            &[
                "--rate=1e4",
                "--rate=1e5",
                "--rate=1e9",
                "--dt=1e-8",
                "--sample-rate=1e5",
            ][..]
        } else {
            &[
                "--rate=1e6",
                "--rate=1e7",
                "--rate=1.6e6",
                "--rate=1e9",
                "--dt=1e-7",
                "--dt=1e-6",
                "--sample-rate=1e6",
            ][..]
        }),
        prop::sample::select(&["csv", "json"][..]),
    )
        .prop_map(|(l, tf, r, f)| {
            [
                "export", "--l", l, "--d", "2", "--tf", tf, r, "--format", f, "--system", "hanging",
            ]
            .into_iter()
            .map(String::from)
            .collect()
        })
}

pub(super) fn min_time() -> impl Strategy<Value = Vec<String>> {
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
            1 => num(10.0, 1000.0).prop_map(|r| flag("--sample-rate", r)),
            1 => Just(flag("--save", "-".into())),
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

pub(super) fn track() -> impl Strategy<Value = Vec<String>> {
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
            1 => prop::sample::select(&["--rate=1e9", "--settle=1e6", "--rate=1e6"][..])
                .prop_map(|a| vec![a.to_string()]),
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

pub(super) fn plot() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        out_file(&["png", "svg"]),
        prop_oneof![3 => Just(vec![]), 1 => count(2, 400).prop_map(|n| flag("--points", n))],
    )
        .prop_map(|(o, f, p)| [vec!["plot".to_string()], o, flag("--out", f), p].concat())
}

pub(super) fn animate() -> impl Strategy<Value = Vec<String>> {
    (
        design_options(),
        // strips of frames (a GIF of every frame takes seconds in a debug build)
        out_file(&["svg", "png"]),
        prop_oneof![
            2 => (2usize..6).prop_map(|n| flag("--frames", n.to_string())),
            1 => count(2, 6).prop_map(|n| flag("--frames", n)),
        ],
        prop_oneof![
            3 => Just(vec![]),
            1 => num(1.0, 30.0).prop_map(|f| flag("--fps", f)),
            1 => num(0.0, 2.0).prop_map(|h| flag("--hold", h)),
            1 => prop::sample::select(&["1e6", "250", "1e300"][..]).prop_map(|h| flag("--hold", h.to_string())),
            1 => Just(vec!["--frames", "3000", "--cols", "1", "--width", "4000", "--height", "4000"].into_iter().map(String::from).collect()),
        ],
    )
        .prop_map(|(o, f, n, e)| {
            let mut v = [vec!["animate".to_string()], o, flag("--out", f), n, e].concat();
            if let Some(i) = v.iter().position(|a| a == "--format") {
                v.drain(i..=i + 1);
            }
            v
        })
}

pub(super) fn command() -> impl Strategy<Value = Vec<String>> {
    let format = prop_oneof![
        3 => Just(vec!["--format".to_string(), "json".to_string()]),
        1 => Just(vec![]),
        1 => Just(vec!["--format".to_string(), "csv".to_string()]),
    ];
    (
        prop_oneof![
            4 => design(),
            1 => design_on_grid(),
            4 => simulate(),
            2 => sweep(),
            2 => optimal_tf(),
            1 => map(),
            1 => figures(),
            1 => export(),
            1 => export_huge(),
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
                _ if v.iter().any(|a| a == "--format") => {}
                _ => v.extend(f),
            }
            v
        })
}
