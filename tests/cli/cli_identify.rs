//! `sta identify` through the binary: a noisy free swing synthesised here (midpoint rule, 20°,
//! damped) is fitted, the true length and damping inside the reported intervals' reach, the
//! plant file read back by `sta design --plant-file`; bad traces refused with one line.

use crate::common;

use common::{fails, json, ok_text as ok, tmp};

/// The command line's default gravity (`sta_core::STANDARD_GRAVITY`), m/s².
const G: f64 = 9.81;

/// A damped swing of length `l` sampled at 50 Hz with a deterministic pseudo-noise of about
/// `noise` rad (a fixed sum of incommensurate sines: no generator needed here).
fn trace(l: f64, beta: f64, m: f64) -> String {
    let (w2, c) = (G / l, beta / (m * l * l));
    let f = |th: f64, om: f64| (om, -w2 * th.sin() - c * om);
    let (mut th, mut om) = (20f64.to_radians(), 0.0);
    let h = 1.0 / 50.0 / 200.0;
    let mut s = String::from("# a measured swing\nt_s,theta_deg\n");
    for i in 0..=1000 {
        let t = i as f64 / 50.0;
        let noise = 0.05 * ((37.1 * t).sin() + (91.7 * t + 1.0).sin()) / 2.0;
        s.push_str(&format!("{t},{}\n", th.to_degrees() + noise));
        for _ in 0..200 {
            let k = f(th, om);
            let mid = f(th + 0.5 * h * k.0, om + 0.5 * h * k.1);
            th += h * mid.0;
            om += h * mid.1;
        }
    }
    s
}

#[test]
fn a_swing_gives_length_and_damping_and_a_plant_file_every_command_takes() {
    let (l, m, zeta) = (3.0f64, 2.0, 0.01);
    let beta = 2.0 * zeta * (G / l).sqrt() * m * l * l;
    let path = tmp("swing.csv");
    std::fs::write(&path, trace(l, beta, m)).unwrap();
    let plant = tmp("plant.json");
    let v = json(&[
        "identify",
        "--trace",
        path.to_str().unwrap(),
        "--m",
        "2",
        "--save-plant",
        plant.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let est = |key: &str| v[key][0].clone();
    let (lv, ls) = (
        est("length_m")["value"].as_f64().unwrap(),
        est("length_m")["std"].as_f64().unwrap(),
    );
    assert!(
        (lv - l).abs() < 4.0 * ls + 1e-6 && ls < 1e-3 * l,
        "l = {lv} ± {ls}"
    );
    let b = est("damping_n_m_s_rad");
    let (bv, bs) = (b["value"].as_f64().unwrap(), b["std"].as_f64().unwrap());
    assert!(
        (bv - beta).abs() < 4.0 * bs + 1e-3 * beta && bs < 0.1 * beta,
        "beta = {bv} ± {bs} (truth {beta})"
    );
    // the plant file: a hanging link of the fitted length, read by a design
    let d = json(&[
        "design",
        "--plant-file",
        plant.to_str().unwrap(),
        "--d",
        "1",
        "--tf",
        "8",
        "--format",
        "json",
    ]);
    let text = d.to_string();
    assert!(text.contains("hanging"), "{text}");
    let table = ok(&["identify", "--trace", path.to_str().unwrap()]);
    assert!(
        table.contains("95 %") && table.contains("length"),
        "{table}"
    );
}

#[test]
fn bad_traces_and_conflicting_plants_are_refused_with_one_line() {
    let path = tmp("bad.csv");
    std::fs::write(&path, "time,angle\n0,1\n").unwrap();
    fails(&["identify", "--trace", path.to_str().unwrap()], 2, "t_s");
    std::fs::write(&path, "t_s,theta_deg\n0,1\n0.1,1\n").unwrap();
    fails(&["identify", "--trace", path.to_str().unwrap()], 2, "rows");
    let plant = tmp("not_a_plant.json");
    std::fs::write(
        &plant,
        "{\"format\": \"other\", \"version\": 1, \"plant\": {\"l\": [1]}}",
    )
    .unwrap();
    fails(
        &[
            "design",
            "--plant-file",
            plant.to_str().unwrap(),
            "--d",
            "1",
            "--tf",
            "5",
        ],
        2,
        "sta-plant",
    );
}
