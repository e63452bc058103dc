//! `sta export --format c` and `--format st`: the generated C99 header compiled with the
//! system `cc` (`-std=c99 -Wall -Wextra -Werror -pedantic`) and run at many instants, its x, v
//! and a compared with the library's own samples (`sta export --format csv`, written with every
//! digit) to 1e-12 relative to each quantity's largest magnitude (the float variant to float's
//! precision), for a linear design (its own polynomial), an exact inversion and a shooting
//! design (fitted pieces); the Structured Text checked by its structure and by evaluating its
//! constant tables with a Horner loop written here.

use crate::common;

use std::path::Path;
use std::process::Command;

use common::{fails, ok_text as ok, tmp};

/// The library's samples: (t, x, v, a) rows of the CSV export.
fn samples(design: &[&str], rate: &str) -> Vec<[f64; 4]> {
    let mut args = vec!["export", "--rate", rate];
    args.extend_from_slice(design);
    ok(&args)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|c| c.parse().expect("number")).collect();
            [c[0], c[1], c[2], c[3]]
        })
        .collect()
}

/// Compiles `header` with a driver that reads instants on stdin and prints (x, v, a) of the
/// double and the float variants, and runs it at `instants` (plus some outside the move).
fn run_c(header: &Path, name: &str, instants: &[f64]) -> Vec<[f64; 6]> {
    if Command::new("cc").arg("--version").output().is_err() {
        panic!(
            "the C compiler `cc` is needed to check `sta export --format c` (install gcc or clang)"
        );
    }
    let dir = header.parent().unwrap();
    let driver = dir.join(format!("{name}_driver.c"));
    std::fs::write(
        &driver,
        format!(
            "#include <stdio.h>\n#include \"{h}\"\nint main(void) {{\n    double t, o[3];\n    \
             float of[3];\n    while (scanf(\"%lf\", &t) == 1) {{\n        {name}_eval(t, o);\n        \
             {name}_eval_f((float)t, of);\n        \
             printf(\"%.17g %.17g %.17g %.9g %.9g %.9g\\n\", o[0], o[1], o[2], of[0], of[1], of[2]);\n    \
             }}\n    printf(\"%.17g %d\\n\", {name}_DURATION, {name}_PIECES);\n    return 0;\n}}\n",
            h = header.file_name().unwrap().to_str().unwrap()
        ),
    )
    .unwrap();
    let exe = dir.join(format!("{name}_driver"));
    let out = Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
            "-o",
        ])
        .arg(&exe)
        .arg(&driver)
        .output()
        .expect("cc runs");
    assert!(
        out.status.success(),
        "the header does not compile cleanly:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the instants from a file: through a pipe, the driver's output would fill its own pipe
    // before all the input is written
    let input: String = instants.iter().map(|t| format!("{t:e}\n")).collect();
    let input_path = dir.join(format!("{name}_instants.txt"));
    std::fs::write(&input_path, input).unwrap();
    let child = Command::new(&exe)
        .stdin(std::fs::File::open(&input_path).unwrap())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    text.lines()
        .take(instants.len())
        .map(|l| {
            let c: Vec<f64> = l.split(' ').map(|c| c.parse().unwrap()).collect();
            [c[0], c[1], c[2], c[3], c[4], c[5]]
        })
        .collect()
}

/// The header of `design` compiled and compared with the library's samples; returns the
/// header's text.
fn check_c(design: &[&str], name: &str, rate: &str) -> String {
    let header = tmp(&format!("{name}.h"));
    let mut args = vec!["export", "--format", "c", "--name", name, "--out"];
    let path = header.to_str().unwrap().to_owned();
    args.push(&path);
    args.extend_from_slice(design);
    ok(&args);
    let want = samples(design, rate);
    let tf = want.last().unwrap()[0];
    let mut instants: Vec<f64> = want.iter().map(|r| r[0]).collect();
    instants.extend([-1.0, -1e-9, tf + 1e-9, tf + 5.0]);
    let got = run_c(&header, name, &instants);
    assert_eq!(got.len(), instants.len());
    let mut scale = [0.0f64; 3];
    for r in &want {
        for q in 0..3 {
            scale[q] = scale[q].max(r[q + 1].abs());
        }
    }
    for (r, g) in want.iter().zip(&got) {
        for q in 0..3 {
            let e = (g[q] - r[q + 1]).abs() / scale[q];
            assert!(
                e <= 1e-12,
                "{name}: t = {} s, quantity {q}: {} against {} (rel {e:e})",
                r[0],
                g[q],
                r[q + 1]
            );
            // float: its own precision (t itself rounded to float moves x by v·|t|·6e-8, and
            // a degree-9 polynomial's monomials cancel: its rounding is Σ|c_k|·6e-8, some
            // thousand times float's epsilon)
            let ef = (g[q + 3] - r[q + 1]).abs() / scale[q];
            assert!(
                ef <= 1e-4,
                "{name} float: t = {} s, quantity {q}: rel {ef:e}",
                r[0]
            );
        }
    }
    // outside the move: the start state before, the end state (rest at d) after
    let n = want.len();
    let (start, end) = (want[0], want[n - 1]);
    for g in &got[n..n + 2] {
        assert_eq!(&g[..3], &[start[1], 0.0, 0.0]);
    }
    for g in &got[n + 2..] {
        assert!((g[0] - end[1]).abs() <= 1e-12 * scale[0], "{g:?}");
        assert_eq!(&g[1..3], &[0.0, 0.0]);
    }
    std::fs::read_to_string(&header).unwrap()
}

/// The piece count the header states.
fn pieces(header: &str) -> usize {
    let line = header
        .lines()
        .find(|l| l.contains("_PIECES "))
        .expect("a PIECES line");
    line.rsplit(' ').next().unwrap().parse().unwrap()
}

#[test]
fn a_linear_design_is_its_own_polynomial_and_the_compiled_header_matches_the_library() {
    let h = check_c(&["--l", "10", "--d", "2", "--tf", "6"], "poly", "997");
    assert_eq!(pieces(&h), 1);
    assert!(h.contains("tau = t/tf"));
    let h = check_c(
        &[
            "--l",
            "8",
            "--d",
            "20",
            "--tf",
            "19.6",
            "--ansatz",
            "bernstein:24",
        ],
        "bern",
        "101",
    );
    assert!(pieces(&h) >= 1);
}

#[test]
fn an_exact_and_a_shooting_design_are_fitted_by_pieces_that_match_the_library() {
    let h = check_c(
        &["--ansatz", "exact", "--l", "1", "--d", "0.5", "--tf", "2"],
        "exact_move",
        "1013",
    );
    assert!(pieces(&h) > 1, "an exact design is not one polynomial");
    assert!(h.contains("quintic Hermite"));
    let h = check_c(
        &["--ansatz", "exact", "--l", "1,1", "--d", "0.2", "--tf", "3"],
        "chain_move",
        "499",
    );
    assert!(pieces(&h) > 1);
}

/// The numbers of a Structured Text array `NAME : ARRAY[..] OF LREAL := [ ... ];`.
fn st_array(st: &str, name: &str) -> Vec<f64> {
    let start = st.find(&format!("    {name} : ARRAY[")).expect(name);
    let body = &st[start..];
    let open = body.find(":= [").unwrap() + 4;
    let close = body.find("];").unwrap();
    body[open..close]
        .split(',')
        .map(|c| c.trim().parse::<f64>().expect("an LREAL literal"))
        .collect()
}

#[test]
fn structured_text_is_a_function_block_whose_tables_evaluate_to_the_library() {
    let design = ["--ansatz", "exact", "--l", "1", "--d", "0.5", "--tf", "2"];
    let mut args = vec!["export", "--format", "st", "--name", "Move1"];
    args.extend_from_slice(&design);
    let st = ok(&args);
    // structure: one block, its declarations closed, every statement block closed
    for (open, close) in [
        ("FUNCTION_BLOCK Move1", "END_FUNCTION_BLOCK"),
        ("VAR_INPUT", "END_VAR"),
    ] {
        assert!(st.contains(open) && st.contains(close), "{open}");
    }
    let count = |w: &str| st.matches(w).count();
    assert_eq!(count("END_VAR"), 4);
    assert_eq!(count("FOR j :="), count("END_FOR;"));
    assert_eq!(count("WHILE "), count("END_WHILE;"));
    assert_eq!(count(" THEN"), count("END_IF;") + count("ELSIF"));
    assert!(!st.contains("==") && !st.contains('{') && !st.contains("//"));
    for line in st.lines().map(str::trim) {
        if line.starts_with("x :=") || line.starts_with("lo :=") || line.starts_with("u :=") {
            assert!(line.ends_with(';'), "{line}");
        }
    }
    // the tables, evaluated by the block's rule
    let knots = st_array(&st, "KNOTS");
    let n = knots.len() - 1;
    let cx = st_array(&st, "CX");
    let cv = st_array(&st, "CV");
    let ca = st_array(&st, "CA");
    let (wx, wv, wa) = (cx.len() / n, cv.len() / n, ca.len() / n);
    let horner = |c: &[f64], u: f64| c.iter().rev().fold(0.0, |r, &ck| r * u + ck);
    let want = samples(&design, "777");
    let mut scale = [0.0f64; 3];
    for r in &want {
        for q in 0..3 {
            scale[q] = scale[q].max(r[q + 1].abs());
        }
    }
    for r in &want {
        let t = r[0];
        let k = knots.partition_point(|&x| x <= t).clamp(1, n) - 1;
        let u = (t - knots[k]) / (knots[k + 1] - knots[k]);
        let got = [
            horner(&cx[k * wx..(k + 1) * wx], u),
            horner(&cv[k * wv..(k + 1) * wv], u),
            horner(&ca[k * wa..(k + 1) * wa], u),
        ];
        for q in 0..3 {
            let e = (got[q] - r[q + 1]).abs() / scale[q];
            assert!(e <= 1e-12, "t = {t} s, quantity {q}: rel {e:e}");
        }
    }
}

#[test]
fn a_name_that_is_not_an_identifier_is_refused_and_sampling_flags_do_not_mix_with_code() {
    for bad in ["2fast", "my-move", "double", "a__b"] {
        fails(
            &[
                "export", "--format", "c", "--name", bad, "--l", "10", "--d", "2", "--tf", "6",
            ],
            2,
            "not a usable identifier",
        );
    }
    fails(
        &[
            "export", "--format", "st", "--rate", "100", "--l", "10", "--d", "2", "--tf", "6",
        ],
        2,
        "--rate",
    );
}
