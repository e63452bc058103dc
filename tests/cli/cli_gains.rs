//! `sta track --export-gains`: the table's header and units, one row per control instant with
//! the last at tf, the references equal to the design's own samples (`sta export` at the same
//! rate), and the gains finite and constant after tf (the table's last row is the regulator).

use crate::common;

use common::{fails, ok_text as ok, tmp};

fn rows(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn the_gain_table_carries_the_reference_and_a_gain_per_state() {
    let path = tmp("gains.csv");
    let design = [
        "--l", "1,0.8", "--system", "hanging", "--d", "0.5", "--tf", "4",
    ];
    let mut args = vec![
        "track",
        "--rate",
        "100",
        "--export-gains",
        path.to_str().unwrap(),
    ];
    args.extend_from_slice(&design);
    ok(&args);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# u = a_ref - K (state - state_ref)"));
    let (header, table) = rows(&text);
    assert_eq!(
        header,
        [
            "t_s",
            "x_ref_m",
            "v_ref_m_s",
            "a_ref_m_s2",
            "theta1_ref_rad",
            "theta2_ref_rad",
            "omega1_ref_rad_s",
            "omega2_ref_rad_s",
            "k_x_1_s2",
            "k_v_1_s",
            "k_theta1_m_s2_rad",
            "k_theta2_m_s2_rad",
            "k_omega1_m_s_rad",
            "k_omega2_m_s_rad"
        ]
    );
    assert_eq!(table.len(), 401);
    assert_eq!(table[400][0], 4.0);
    let mut export = vec!["export", "--rate", "100"];
    export.extend_from_slice(&design);
    let (_, samples) = rows(&ok(&export));
    for (g, s) in table.iter().zip(&samples) {
        assert!((g[0] - s[0]).abs() < 1e-12);
        for q in 0..3 {
            assert!(
                (g[1 + q] - s[1 + q]).abs() <= 1e-9 * (1.0 + s[1 + q].abs()),
                "{g:?} {s:?}"
            );
        }
        assert!(g[8..].iter().all(|k| k.is_finite()));
    }
    // feedback on the links is not zero during the move
    assert!(table[200][10..].iter().any(|k| k.abs() > 1e-6));
    fails(
        &[
            "track",
            "--export-gains",
            "-",
            "--l",
            "1",
            "--d",
            "0.5",
            "--tf",
            "4",
        ],
        2,
        "needs a file",
    );
}
