//! The `--trace` CSV of a move between two states (`docs/theory.md` (T12.9)): per sample, each
//! model's signed distance from the end state, the same names as `sta simulate --format csv`.
//! Checked against the move's own kinematics (the cart starts at x0 and ends at d exactly) and
//! the linear design's defining property (the linear model ends at rest to 1e-12).

use crate::common;

use common::{json, ok_text};

const MOVE: &[&str] = &[
    "simulate",
    "--l",
    "5",
    "--d",
    "10",
    "--tf",
    "8",
    "--system",
    "hanging",
    "--start-x",
    "-1",
    "--start-theta-deg",
    "5",
    "--start-omega-deg-s",
    "-3",
    "--rtol",
    "1e-12",
    "--atol",
    "1e-15",
];

fn column(header: &[&str], name: &str) -> usize {
    header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn trace_rows_measure_the_distance_to_the_end_state() {
    let mut a = MOVE.to_vec();
    a.extend(["--trace", "-", "--trace-points", "201"]);
    let text = ok_text(&a);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    let col = |name| column(&header, name);
    // the cart: from x0 = -1 m to d = 10 m at rest, in closed form
    assert_eq!(first[col("end_state_error_cart_position_m")], -11.0);
    assert!(last[col("end_state_error_cart_position_m")].abs() < 1e-9);
    assert!(last[col("end_state_error_cart_velocity_m_s")].abs() < 1e-9);
    // the links start at the start state, the end state being rest
    assert_eq!(first[col("end_state_error_theta_rad")], 5f64.to_radians());
    assert_eq!(
        first[col("linear_end_state_error_theta_dot_rad_s")],
        (-3f64).to_radians()
    );
    for name in [
        "linear_end_state_error_theta_rad",
        "linear_end_state_error_theta_dot_rad_s",
    ] {
        assert!(
            last[col(name)].abs() < 1e-12,
            "{name} = {}",
            last[col(name)]
        );
    }
    // the last row is the summary's end-state error, signed
    let mut j = MOVE.to_vec();
    j.extend(["--format", "json"]);
    let v = json(&j);
    let e = &v["end_state_error"];
    for (name, key) in [
        ("end_state_error_theta_rad", "theta_rad"),
        ("end_state_error_theta_dot_rad_s", "theta_dot_rad_s"),
    ] {
        let summary = e[key][0].as_f64().unwrap();
        assert!(
            (last[col(name)].abs() - summary).abs() < 1e-12,
            "{name}: {} against {summary}",
            last[col(name)]
        );
    }
}

#[test]
fn a_rest_to_rest_trace_keeps_its_columns() {
    let text = ok_text(&[
        "simulate",
        "--l",
        "5",
        "--d",
        "10",
        "--tf",
        "8",
        "--system",
        "hanging",
        "--trace",
        "-",
        "--trace-points",
        "3",
    ]);
    assert_eq!(
        text.lines().next().unwrap(),
        "t,x0,v,a,theta,theta_dot,theta_linear"
    );
}
