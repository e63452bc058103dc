//! `sta design` of the double swing-up from every start (`docs/theory.md` (T12.40)): two links
//! of 0.3 kg on 0.5 m on a kinematic cart, both hanging to both upright at rest 1 m away in
//! 3 s, least ∫u² dt. The report lists every start; the lowest is kept, and it is the optimum
//! CasADi + IPOPT finds, whose ∫u² the test recomputes from the design's own input.

use crate::common;

/// CasADi + IPOPT on the same problem (`benches/casadi_optimal.py
/// swingchain:0.5,0.5:0.3,0.3:kin:1:3:-:200`), m²/s³.
const CASADI: f64 = 58.5967;

/// `∫u² dt` of the C¹ cubic input `(u_j, h du/dτ_j)` per knot over `tf`, by Gauss–Legendre
/// with five nodes per interval (exact for the cubic's square, of degree 6).
fn acceleration_energy(c: &[f64], tf: f64) -> f64 {
    let intervals = c.len() / 2 - 1;
    let dt = tf / intervals as f64;
    let nodes = [
        (0.0, 128.0 / 225.0),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    (0..intervals)
        .map(|j| {
            let p = &c[2 * j..2 * j + 4];
            nodes
                .iter()
                .map(|&(x, w)| {
                    let s: f64 = 0.5 * (x + 1.0);
                    let h00 = 2.0 * s.powi(3) - 3.0 * s * s + 1.0;
                    let h10 = s.powi(3) - 2.0 * s * s + s;
                    let h01 = -2.0 * s.powi(3) + 3.0 * s * s;
                    let h11 = s.powi(3) - s * s;
                    let u = p[0] * h00 + p[1] * h10 + p[2] * h01 + p[3] * h11;
                    0.5 * w * u * u * dt
                })
                .sum::<f64>()
        })
        .sum()
}

#[test]
fn the_double_swing_up_keeps_the_lowest_start() {
    let v = common::json(&[
        "design",
        "--system",
        "inverted",
        "--l",
        "0.5,0.5",
        "--m",
        "0.3,0.3",
        "--d",
        "1",
        "--tf",
        "3",
        "--start-theta-deg",
        "180,180",
        "--ansatz",
        "optimal",
        "--end-accel",
        "free",
        "--format",
        "json",
    ]);
    let o = &v["optimal"];
    let starts = o["starts"].as_array().unwrap();
    let names: Vec<&str> = starts
        .iter()
        .map(|s| s["start"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["direct", "shorter-move"], "{starts:?}");
    let lowest = starts
        .iter()
        .filter_map(|s| s["objective"].as_f64())
        .fold(f64::INFINITY, f64::min);
    let j = o["objective"].as_f64().unwrap();
    // the lowest start refined: the finer grid moves it by less than the refinement's 1e-4
    assert!((j - lowest).abs() < 1e-4 * j, "{j} vs {starts:?}");
    assert!((j - CASADI).abs() < 1e-3 * CASADI, "{j}");
    let c: Vec<f64> = v["basis_coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let energy = acceleration_energy(&c, 3.0);
    assert!((energy - j).abs() < 1e-9 * j, "{energy} vs {j}");
    // the exact model's end state: upright at rest
    assert!(v["exact_check"]["fictitious_angle_deg"].as_f64().unwrap() < 1e-9);
    assert!((v["cart_final_m"].as_f64().unwrap() - 1.0).abs() < 1e-9);
}
