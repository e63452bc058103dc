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
