//! Chains on the command line: `--l` lists and `--m` masses, per-link figures of `simulate`
//! against the independent scipy computation kept in `tests/reference/chain_reference.json`,
//! the design JSON of a chain, and the one-line rejections of malformed lists.

use crate::common;

use serde_json::Value;

use common::{json, sta};

fn reference(name: &str) -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/chain_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/reference/chain_reference.json");
    let v: Value = serde_json::from_str(&text).unwrap();
    v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .cloned()
        .unwrap_or_else(|| panic!("no reference case {name}"))
}

fn close(a: f64, b: f64, rtol: f64, what: &str) {
    assert!(
        (a - b).abs() <= rtol * b.abs().max(1e-300),
        "{what}: {a} against the reference {b}"
    );
}

fn check_against_reference(args: &[&str], name: &str) {
    let mut all = args.to_vec();
    all.extend(["--rtol", "1e-12", "--atol", "1e-14", "--format", "json"]);
    let v = json(&all);
    let r = reference(name);
    close(
        v["fictitious_angle_deg"].as_f64().unwrap(),
        r["fictitious_angle_deg"].as_f64().unwrap(),
        1e-9,
        "Θ",
    );
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 2);
    for (i, k) in links.iter().enumerate() {
        close(
            k["theta_final_rad"].as_f64().unwrap(),
            r["theta_final_rad"][i].as_f64().unwrap(),
            1e-8,
            "θ_i(tf)",
        );
        close(
            k["max_abs_theta_deg"].as_f64().unwrap(),
            r["max_abs_theta_deg"][i].as_f64().unwrap(),
            1e-6,
            "max |θ_i|",
        );
    }
    // the top level is link 1's, the largest angle over the links
    assert_eq!(v["theta_final_rad"], links[0]["theta_final_rad"]);
    let largest = links
        .iter()
        .map(|k| k["max_abs_theta_deg"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(v["max_abs_theta_deg"].as_f64().unwrap(), largest);
    close(
        v["excitation_energy_j_per_kg"].as_f64().unwrap(),
        r["excitation_energy_j_per_kg"].as_f64().unwrap(),
        1e-9,
        "ΔE/M",
    );
    assert_eq!(v["modes"].as_array().unwrap().len(), 2);
    assert!(v["modes"][0]["omega_rad_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_trace_of_a_chain_has_every_link() {
    let args = [
        "simulate",
        "--l",
        "1,0.8,0.6",
        "--d",
        "2",
        "--tf",
        "5",
        "--system",
        "hanging",
    ];
    let v = json(&[&args[..], &["--format", "json"]].concat());
    let out = sta(&[&args[..], &["--trace", "-", "--trace-points", "11"]].concat());
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "t,x0,v,a,theta,theta_dot,theta_linear,theta_2,theta_dot_2,theta_linear_2,\
         theta_3,theta_dot_3,theta_linear_3"
    );
    assert_eq!(lines.len(), 12);
    let last: Vec<f64> = lines[11].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last.len(), 13);
    assert_eq!(last[0], 5.0);
    for (k, col) in [(0, 4), (1, 7), (2, 10)] {
        let want = v["links"][k]["theta_final_rad"].as_f64().unwrap();
        assert!(
            (last[col] - want).abs() <= 1e-12 * want.abs().max(1e-9),
            "link {}",
            k + 1
        );
        // the linear model ends at rest on every link
        assert!(
            last[col + 2].abs() < 1e-10,
            "link {}: {}",
            k + 1,
            last[col + 2]
        );
    }
}

#[test]
fn hanging_double_pendulum_matches_the_independent_computation() {
    check_against_reference(
        &[
            "simulate", "--l", "1,1", "--m", "1,1", "--d", "2", "--tf", "3", "--system", "hanging",
        ],
        "double_hanging_l1_1_d2_tf3",
    );
}

#[test]
fn inverted_double_pendulum_matches_the_independent_computation() {
    check_against_reference(
        &["simulate", "--l", "1,1", "--d", "0.05", "--tf", "2"],
        "double_inverted_l1_1_d0.05_tf2",
    );
}

#[test]
fn the_table_shows_per_link_rows() {
    let out = sta(&["simulate", "--l", "1,1", "--d", "0.05", "--tf", "2"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for row in [
        "link 1: theta1(tf)",
        "link 2: max |theta2|",
        "excitation energy",
    ] {
        assert!(text.contains(row), "{text}");
    }
    assert!(text.contains("inverted double pendulum"), "{text}");
}

#[test]
fn a_chain_design_gives_cart_and_z_coefficients() {
    let v = json(&[
        "design", "--l", "1,0.8", "--d", "1", "--tf", "2", "--system", "hanging", "--format",
        "json",
    ]);
    assert_eq!(v["coefficients_of"], "z");
    assert_eq!(v["params"]["ansatz"], "poly:11");
    // x0 is z integrated twice: degree 13
    assert_eq!(v["cart_coefficients"].as_array().unwrap().len(), 14);
    // normalised (d = tf = 1) the unique design's z is 72072 τ⁵ − … (`docs/theory.md`
    // (T7.9)), times d/(a_0 tf²)
    let z = v["coefficients"].as_array().unwrap();
    let ratio = z[6].as_f64().unwrap() / z[5].as_f64().unwrap();
    assert!((ratio + 504504.0 / 72072.0).abs() < 1e-9, "{ratio}");
}

#[test]
fn malformed_lists_are_one_line_and_exit_2() {
    for args in [
        vec!["--l", "1,,2"],
        vec!["--l", ""],
        vec!["--l", "1,0.8", "--m", "1"],
        vec!["--l", "1,-0.8"],
        vec!["--l", "1,0.8", "--m", "1,0"],
        vec!["--l", "1,0.8", "--plant-l", "1,0"],
        vec!["--l", "1,0.8", "--plant-m", "1,2,3"],
        vec!["--l", "1,x"],
    ] {
        let mut all = vec!["simulate", "--d", "1", "--tf", "3"];
        all.extend(args.iter());
        let out = sta(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{all:?}: {err}");
    }
}

#[test]
fn high_accuracy_on_a_plant_of_other_links_is_one_line_and_exit_2() {
    let base = ["simulate", "--d", "1", "--tf", "3", "--system", "hanging"];
    for (l, plant_l) in [("1,1", "1"), ("1", "1,0.8"), ("1,1", "1,1,1")] {
        let mut args = base.to_vec();
        args.extend(["--l", l, "--plant-l", plant_l]);
        // the direct form simulates the true plant under the designed cart motion
        assert_eq!(sta(&args).status.code(), Some(0), "{args:?}");
        args.push("--high-accuracy");
        let out = sta(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("direct form"), "{err}");
    }
}

#[test]
fn a_basis_without_room_is_one_line_naming_one_with_room() {
    for (args, counts, roomy) in [
        (
            vec!["--l", "1,1", "--ansatz", "poly7", "--d", "1", "--tf", "3"],
            "8 coefficients but 12 independent conditions",
            "bernstein:18",
        ),
        // its kernels were once taken as met: robust_sinh_3 missed by 1.3e7
        (
            vec![
                "--l",
                "1,0.8,0.6",
                "--robust",
                "--ansatz",
                "poly:15",
                "--d",
                "0.5",
                "--tf",
                "3",
            ],
            "16 coefficients but 22 independent conditions",
            "bernstein:28",
        ),
    ] {
        let mut all = vec!["design"];
        all.extend(args.iter());
        let out = sta(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{all:?}: {err}");
        assert!(err.contains(counts) && err.contains(roomy), "{err}");
        // the basis it names has room
        let roomy_args: Vec<&str> = all
            .iter()
            .map(|a| if a.starts_with("poly") { roomy } else { a })
            .collect();
        assert_eq!(sta(&roomy_args).status.code(), Some(0), "{roomy_args:?}");
    }
}

#[test]
fn a_chain_map_runs_over_a_common_length_scale() {
    let args = [
        "map",
        "--l",
        "1,1",
        "--l-scale",
        "1:2:2",
        "--d",
        "1",
        "--system",
        "hanging",
    ];
    let v = json(&[&args[..], &["--format", "json"]].concat());
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2);
    assert!(cells.iter().all(|c| c["fictitious_angle_deg"].is_number()));
    // the table shows the same figures (a crane's least Θ is about 1e-7°: not "0.0000")
    let out = sta(&args);
    let table = String::from_utf8_lossy(&out.stdout);
    let row = table
        .lines()
        .find(|l| l.trim_start().starts_with("1 "))
        .unwrap_or_else(|| panic!("{table}"));
    let shown: Vec<f64> = row
        .split_whitespace()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    for (s, c) in shown.iter().zip(cells) {
        let t = c["fictitious_angle_deg"].as_f64().unwrap();
        assert!(t > 0.0 && (s - t).abs() <= 5e-3 * t, "{s} vs {t}: {table}");
    }
    let out = sta(&["map", "--l", "1,1", "--d", "1"]);
    assert_eq!(out.status.code(), Some(2));
}
