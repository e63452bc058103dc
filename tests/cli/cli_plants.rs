//! Plant kinds on the command line: the flexure kind (`crates/sta-design/src/plants/flexure.rs`,
//! registered by one line) through every command, its exported deflection against an
//! independent integration of its equation; the §10 options of the chain reaching the plant
//! and its reports; bad values refused in one line; design files carrying a kind's parameters
//! and refusing an edit of any of them.

use crate::common;

use serde_json::Value;

use common::{fails, fails_with, json, ok, ok_text, tmp};

const FLEXURE: [&str; 6] = [
    "--plant",
    "flexure",
    "--set",
    "omega=125",
    "--set",
    "zeta=0.02",
];

/// `sta CMD --plant flexure … REST`.
fn flex<'a>(cmd: &'a str, rest: &[&'a str]) -> Vec<&'a str> {
    with(&with(&[cmd], &FLEXURE), rest)
}

fn with<'a>(base: &[&'a str], rest: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(rest).copied().collect()
}

/// `e'' + 2ζω e' + ω² e = −x0''` integrated by the classical Runge–Kutta method with steps of
/// two samples (the odd sample is the midpoint), from rest: `(e, e')` at every even sample.
fn integrate_flexure(omega: f64, zeta: f64, dt: f64, accel: &[f64]) -> Vec<(f64, f64)> {
    let f = |e: f64, v: f64, a: f64| (v, -a - 2.0 * zeta * omega * v - omega * omega * e);
    let (mut e, mut v) = (0.0, 0.0);
    let mut out = vec![(e, v)];
    let h = 2.0 * dt;
    for k in (0..accel.len() - 2).step_by(2) {
        let (a0, am, a1) = (accel[k], accel[k + 1], accel[k + 2]);
        let k1 = f(e, v, a0);
        let k2 = f(e + 0.5 * h * k1.0, v + 0.5 * h * k1.1, am);
        let k3 = f(e + 0.5 * h * k2.0, v + 0.5 * h * k2.1, am);
        let k4 = f(e + h * k3.0, v + h * k3.1, a1);
        e += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        out.push((e, v));
    }
    out
}

#[test]
fn the_flexure_kind_is_exported_as_its_own_equation_integrated_independently_gives_it() {
    // 2001 samples over 0.05 s: 1000 RK4 steps of 50 µs, ω h = 0.00625
    let v = json(&flex(
        "export",
        &[
            "--d", "0.1", "--tf", "0.05", "--rate", "40000", "--format", "json",
        ],
    ));
    let data = &v["data"];
    let col = |k: &str| -> Vec<f64> {
        data[k]
            .as_array()
            .unwrap_or_else(|| panic!("column {k}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (t, a, e) = (col("t_s"), col("a_m_s2"), col("theta_rad"));
    assert_eq!(t.len(), 2001);
    let ours = integrate_flexure(125.0, 0.02, t[1] - t[0], &a);
    let scale = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-3, "the move deflects the mode: {scale}");
    for (k, (ei, _)) in ours.iter().enumerate() {
        let designed = e[2 * k];
        assert!(
            (ei - designed).abs() <= 1e-6 * scale,
            "t = {}: integrated {ei}, designed {designed}",
            t[2 * k]
        );
    }
    // the move leaves the mode at rest: e and e' vanish at tf on the independent integration
    let (e_end, v_end) = *ours.last().unwrap();
    assert!(e_end.abs() < 1e-6 * scale && v_end.abs() < 1e-6 * scale * 125.0);
    assert_eq!(v["description"]["plant"]["kind"], "flexure");
}

#[test]
fn the_flexure_kind_runs_through_every_command_and_says_in_one_line_what_cannot_apply() {
    let mv = ["--d", "0.1", "--tf", "0.05"];
    let design = json(&with(
        &flex("design", &[]),
        &with(&mv, &["--format", "json"]),
    ));
    assert_eq!(design["params"]["kind"], "flexure");
    assert_eq!(design["params"]["omega"], 125.0);
    let sim = json(&with(
        &flex("simulate", &[]),
        &with(&mv, &["--format", "json"]),
    ));
    // a linear plant is its own exact model: the linear design ends at rest on it
    let th = sim["theta_final_rad"].as_f64().unwrap();
    assert!(th.abs() < 1e-9, "θ(tf) = {th}");
    let sweep = json(&flex(
        "sweep",
        &[
            "--d", "0.1", "--tf-min", "0.04", "--tf-max", "0.06", "--points", "3", "--format",
            "json",
        ],
    ));
    assert_eq!(sweep["points"].as_array().unwrap().len(), 3);
    let mt = json(&flex(
        "min-time",
        &["--d", "0.1", "--a-max", "200", "--format", "json"],
    ));
    assert!(mt.is_object());
    let track = json(&with(
        &flex("track", &[]),
        &with(&mv, &["--format", "json"]),
    ));
    assert!(track.is_object());
    let png = tmp("flexure.png");
    ok(&with(
        &flex("plot", &[]),
        &with(&mv, &["--out", png.to_str().unwrap()]),
    ));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let gif = tmp("flexure.gif");
    fails(
        &with(
            &flex("animate", &[]),
            &with(&mv, &["--out", gif.to_str().unwrap()]),
        ),
        2,
        "no links to draw",
    );
    fails(
        &flex(
            "optimal-tf",
            &["--d", "0.1", "--tf-min", "0.04", "--tf-max", "0.06"],
        ),
        2,
        "does not have",
    );
    fails(
        &flex(
            "map",
            &["--d", "0.1:0.2:2", "--l", "1", "--l-scale", "1:2:2"],
        ),
        2,
        "invalid parameter 'l'",
    );
    // a table names the plant by its parameters
    let table = ok_text(&with(&flex("simulate", &[]), &mv));
    assert!(table.contains("omega = 125 rad/s"), "{table}");
}

#[test]
fn an_exact_design_of_a_plant_that_is_no_point_pendulum_is_shot_on_that_plant() {
    // the Newton design inverts one point pendulum's equation: a kind without one (the
    // flexure's built plant offers no point pendulum) is designed by shooting on its own model
    let v = json(&flex(
        "simulate",
        &[
            "--ansatz", "exact", "--d", "0.1", "--tf", "0.05", "--format", "json",
        ],
    ));
    assert_eq!(v["params"]["ansatz"], "exact");
    let th = v["theta_final_rad"].as_f64().unwrap();
    assert!(th.abs() < 1e-9, "θ(tf) = {th}");
    let table = ok_text(&flex(
        "design",
        &["--ansatz", "exact", "--d", "0.1", "--tf", "0.05"],
    ));
    assert!(table.starts_with("design exact-shooting:"), "{table}");
}

#[test]
fn bad_plant_options_exit_2_with_one_line() {
    let mv = ["--d", "0.2", "--tf", "2"];
    fails(
        &with(&["design", "--plant", "nope"], &mv),
        2,
        "unknown plant kind 'nope'",
    );
    fails(
        &with(&["design", "--l", "1", "--set", "foo"], &mv),
        2,
        "NAME=V1,V2",
    );
    fails(
        &with(&["design", "--l", "1", "--set", "com=x"], &mv),
        2,
        "'x' is not a number",
    );
    fails(
        &with(&["design", "--l", "1", "--com", "0.5,0.2"], &mv),
        2,
        "values of com",
    );
    fails(
        &with(&["design", "--l", "1,1", "--inertia", "0.1"], &mv),
        2,
        "values of inertia",
    );
    fails(
        &with(&["design", "--l", "1", "--com", "1", "--set", "com=1"], &mv),
        2,
        "given twice",
    );
    fails(
        &with(
            &[
                "design", "--plant", "flexure", "--set", "omega=1", "--set", "wobble=1",
            ],
            &mv,
        ),
        2,
        "invalid parameter 'wobble'",
    );
    fails(
        &with(&["design", "--plant", "flexure", "--set", "omega=-1"], &mv),
        2,
        "invalid omega",
    );
    fails(&with(&["design"], &mv), 2, "missing --l");
    for bad in [
        ["--com", "-1"],
        ["--inertia", "-1"],
        ["--damping", "-0.1"],
        ["--cart-mass", "-1"],
        ["--cart-friction", "nan"],
    ] {
        fails_with(&with(&with(&["design", "--l", "1"], &bad), &mv), 2);
        fails_with(
            &with(
                &with(&["simulate", "--l", "1"], &mv),
                &[&format!("--plant-{}", &bad[0][2..]), bad[1]],
            ),
            2,
        );
    }
}

#[test]
fn a_design_file_carries_a_kinds_parameters_and_refuses_an_edit_of_any() {
    let path = tmp("flexure-design.json");
    let p = path.to_str().unwrap();
    ok(&flex(
        "design",
        &["--d", "0.1", "--tf", "0.05", "--save", p],
    ));
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(saved["version"], 4);
    assert_eq!(
        saved["description"]["plant"]["zeta"],
        Value::from(vec![0.02])
    );
    assert_eq!(saved["description"]["plant"]["kind"], "flexure");
    let digests = &saved["check"]["digests"];
    assert!(digests["plant.kind"].is_string() && digests["plant.omega"].is_string());
    let again = json(&["simulate", "--load", p, "--format", "json"]);
    assert_eq!(again["params"]["kind"], "flexure");
    for (key, value) in [
        ("zeta", Value::from(vec![0.03])),
        ("omega", Value::from(vec![126.0])),
    ] {
        let mut edited = saved.clone();
        edited["description"]["plant"][key] = value;
        let e = tmp(&format!("edited-{key}.json"));
        std::fs::write(&e, edited.to_string()).unwrap();
        fails(
            &["simulate", "--load", e.to_str().unwrap()],
            2,
            &format!("plant.{key}"),
        );
    }
    // a parameter added to the file is an edit too
    let mut added = saved.clone();
    added["description"]["plant"]["l"] = Value::from(vec![1.0]);
    let e = tmp("edited-added.json");
    std::fs::write(&e, added.to_string()).unwrap();
    fails_with(&["simulate", "--load", e.to_str().unwrap()], 2);
    // a version 3 file (a chain's l and m) has no kind
    let mut old = saved.clone();
    old["version"] = Value::from(3);
    let e = tmp("old-kind.json");
    std::fs::write(&e, old.to_string()).unwrap();
    fails(
        &["simulate", "--load", e.to_str().unwrap()],
        2,
        "no plant kind",
    );
}

// The §10 parameters reach the plant: these need the rigid links, damping and cart of the
// core's `Chain` (`with_bodies`, `with_damping`, `with_cart`).

#[test]
fn rods_reach_the_plant_and_its_reports() {
    let v = json(&[
        "design", "--l", "1", "--rod", "--m", "3", "--d", "0.2", "--tf", "2.5", "--format", "json",
    ]);
    let p = &v["params"];
    assert_eq!(p["l"], 1.0);
    assert_eq!(p["m"], Value::from(vec![3.0]));
    assert_eq!(p["com"], Value::from(vec![0.5]));
    assert_eq!(p["inertia"], Value::from(vec![3.0 / 12.0]));
    let v = json(&[
        "design",
        "--l",
        "1,0.5",
        "--com",
        "0.4,0.25",
        "--inertia",
        "0.1,0.02",
        "--damping",
        "0.01,0.02",
        "--cart-mass",
        "2",
        "--cart-friction",
        "0.5",
        "--d",
        "0.2",
        "--tf",
        "3",
        "--format",
        "json",
    ]);
    let p = &v["params"];
    assert_eq!(p["com"], Value::from(vec![0.4, 0.25]));
    assert_eq!(p["damping"], Value::from(vec![0.01, 0.02]));
    assert_eq!(p["cart_mass"], 2.0);
    assert_eq!(p["cart_friction"], 0.5);
    // the true plant of --plant-rod differs from the point pendulum it was designed for (hanging:
    // inverted, the rod's shorter equivalent pendulum makes it fall)
    let s = json(&[
        "simulate",
        "--l",
        "1",
        "--d",
        "0.2",
        "--tf",
        "2.5",
        "--system",
        "hanging",
        "--plant-rod",
        "--format",
        "json",
    ]);
    assert_eq!(s["params"]["plant_com"], Value::from(vec![0.5]));
}

#[test]
fn a_design_file_round_trips_rigid_links_and_refuses_an_edited_centre_of_mass() {
    let path = tmp("rod-design.json");
    let p = path.to_str().unwrap();
    ok(&[
        "design", "--l", "1,0.8", "--rod", "--m", "1,2", "--d", "0.2", "--tf", "3", "--system",
        "hanging", "--save", p,
    ]);
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        saved["description"]["plant"]["com"],
        Value::from(vec![0.5, 0.4])
    );
    ok(&["simulate", "--load", p]);
    let mut edited = saved.clone();
    edited["description"]["plant"]["com"] = Value::from(vec![0.5, 0.41]);
    let e = tmp("rod-edited.json");
    std::fs::write(&e, edited.to_string()).unwrap();
    fails(&["simulate", "--load", e.to_str().unwrap()], 2, "plant.com");
}
