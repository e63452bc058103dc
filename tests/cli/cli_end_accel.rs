//! `--end-accel zero|free` (`docs/theory.md` §12.3): the optimal design's end accelerations,
//! the same choice as `--ansatz optimal` and `--ansatz optimal:free`, in design, simulate and
//! min-time, and refused where it means nothing.

use crate::common::{fails, json, ok};

const DOUBLE: &[&str] = &[
    "--l", "2,1", "--m", "1,1", "--system", "hanging", "--d", "1", "--tf", "4",
];

fn with(command: &str, extra: &[&str]) -> Vec<&'static str> {
    std::iter::once(command)
        .chain(DOUBLE.iter().copied())
        .chain(extra.iter().copied())
        .map(|s| &*Box::leak(s.to_string().into_boxed_str()))
        .collect()
}

#[test]
fn end_accel_free_is_optimal_free_and_zero_is_optimal() {
    for command in ["design", "simulate"] {
        let json_out = ["--format", "json"];
        let free = ok(&with(
            command,
            &[
                &["--ansatz", "optimal", "--end-accel", "free"][..],
                &json_out,
            ]
            .concat(),
        ));
        let spelled = ok(&with(
            command,
            &[&["--ansatz", "optimal:free"][..], &json_out].concat(),
        ));
        assert_eq!(free, spelled, "{command}");
        let zero = ok(&with(
            command,
            &[
                &["--ansatz", "optimal", "--end-accel", "zero"][..],
                &json_out,
            ]
            .concat(),
        ));
        let default = ok(&with(
            command,
            &[&["--ansatz", "optimal"][..], &json_out].concat(),
        ));
        assert_eq!(zero, default, "{command}");
        assert_ne!(free, zero, "{command}");
    }
}

#[test]
fn free_end_accelerations_cost_no_more_and_leave_the_cart_accelerating() {
    let report = |end: &str| {
        json(&with(
            "design",
            &[
                "--ansatz",
                "optimal",
                "--end-accel",
                end,
                "--format",
                "json",
            ],
        ))
    };
    let (free, zero) = (report("free"), report("zero"));
    let j = |r: &serde_json::Value| r["optimal"]["objective"].as_f64().unwrap();
    assert_eq!(free["optimal"]["free_end_acceleration"], true);
    assert_eq!(zero["optimal"]["free_end_acceleration"], false);
    // the zero-end problem is the free one with two more constraints
    assert!(
        j(&free) <= j(&zero) * (1.0 + 1e-9),
        "{} vs {}",
        j(&free),
        j(&zero)
    );
}

#[test]
fn end_accel_is_refused_where_it_means_nothing() {
    fails(
        &with("design", &["--end-accel", "free"]),
        2,
        "--end-accel free needs --ansatz optimal",
    );
    fails(
        &with(
            "simulate",
            &["--ansatz", "bernstein:12", "--end-accel", "free"],
        ),
        2,
        "--end-accel free needs --ansatz optimal",
    );
    fails(
        &with(
            "design",
            &["--ansatz", "optimal:free", "--end-accel", "zero"],
        ),
        2,
        "contradicts",
    );
    fails(
        &[
            "min-time",
            "--l",
            "10",
            "--d",
            "2",
            "--a-max",
            "1",
            "--end-accel",
            "free",
        ],
        2,
        "--end-accel free needs --ansatz optimal",
    );
    fails(
        &with("design", &["--end-accel", "sometimes"]),
        2,
        "sometimes",
    );
}

#[test]
fn the_least_time_with_zero_end_accelerations_reports_its_peak_at_the_bound() {
    // the input rests on |a| = 1 m/s² and leaves it as 1 − s³ over the last interval: the
    // 4001 samples' parabola through the plateau's end used to report 1.001 m/s²
    let report = |ansatz: &str| {
        json(&[
            "min-time", "--l", "10", "--d", "2", "--a-max", "1", "--ansatz", ansatz, "--format",
            "json",
        ])
    };
    let (zero, free) = (report("optimal"), report("optimal:free"));
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap();
    for r in [&zero, &free] {
        let peak = f(r, "peak_acceleration_m_s2");
        assert!(peak <= 1.0 + 1e-9 && peak > 0.999, "{peak}");
    }
    // zero end accelerations cost time on a grid (the input's ramps take an interval each);
    // both above the cart's own bang-bang bound 2 √(d/a)
    assert!(f(&zero, "tf_s") > f(&free, "tf_s"));
    assert!(f(&free, "tf_s") > 2.0 * 2f64.sqrt());
}
