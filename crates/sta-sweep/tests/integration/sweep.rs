//! Sweeps, optimal tf and maps against single simulations, the scaling law of
//! `docs/theory.md` §3 (Θ depends on d/l and ω tf only), a case with several local minima, and
//! the rejection of bad ranges.

use sta_core::{bases::Polynomial, LinearDesign, Move, Pendulum};
use sta_sim::{SimSettings, Simulator};
use sta_sweep::{
    map, optimal_tf, sweep_tf, Case, Designer, Grid, MapSettings, Silent, SweepError, TfSearch,
};

fn sim() -> Simulator {
    Simulator::new(SimSettings::default()).unwrap()
}

#[test]
fn map_cells_agree_with_single_simulate_runs() {
    let d = Grid::parse("d", "2:6:3").unwrap();
    let l = Grid::parse("l", "4:8:2").unwrap();
    let m = map(
        &Designer::paper(),
        &d,
        &l,
        &MapSettings::default(),
        &sim(),
        &Silent,
    )
    .unwrap();
    assert_eq!(m.cells.len(), 6);
    let mut checked = 0;
    for c in &m.cells {
        let (Some(tf), Some(theta)) = (c.tf_opt, c.theta) else {
            continue;
        };
        let p = Pendulum::new(c.l).unwrap();
        let proto = LinearDesign::new(p, Move::new(c.d, tf).unwrap(), Polynomial::paper())
            .solve()
            .unwrap();
        let single = sim()
            .simulate(&proto, &p)
            .unwrap()
            .fictitious_angle_deg()
            .unwrap();
        assert!(
            (single - theta).abs() <= 1e-9 * theta.max(1e-3),
            "cell d = {}, l = {}: map {theta}, simulate {single}",
            c.d,
            c.l
        );
        // and it is a minimum: nearby durations are no better
        for dt in [-1e-2, 1e-2] {
            let q = LinearDesign::new(p, Move::new(c.d, tf + dt).unwrap(), Polynomial::paper())
                .solve()
                .unwrap();
            let near = sim()
                .simulate(&q, &p)
                .unwrap()
                .fictitious_angle_deg()
                .unwrap();
            assert!(near >= theta, "tf {tf} + {dt}: {near} < {theta}");
        }
        checked += 1;
    }
    assert!(checked >= 4, "{m:?}");
    // d = 6 m on l = 4 m: a valid cell with a large Θ; the cell order is d outer, l inner
    assert_eq!((m.cell(2, 0).d, m.cell(2, 0).l), (6.0, 4.0));
}

#[test]
fn map_obeys_the_scaling_law_and_marks_cells_without_valid_tf() {
    // (d, l) → (2d, 2l) leaves Θ_min unchanged and ω tf_opt too
    let m = map(
        &Designer::paper(),
        &Grid::parse("d", "1.5:3:2").unwrap(),
        &Grid::parse("l", "3:6:2").unwrap(),
        &MapSettings::default(),
        &sim(),
        &Silent,
    )
    .unwrap();
    let (a, b) = (m.cell(0, 0), m.cell(1, 1));
    let (ta, tb) = (a.theta.unwrap(), b.theta.unwrap());
    assert!((ta - tb).abs() < 1e-6 * ta, "{ta} vs {tb}");
    let ua = a.tf_opt.unwrap() * (9.81f64 / a.l).sqrt();
    let ub = b.tf_opt.unwrap() * (9.81f64 / b.l).sqrt();
    assert!((ua - ub).abs() < 1e-3, "ω tf {ua} vs {ub}");
    // d = 6 m on l = 1 m: the pendulum falls at every duration; the cell is kept and marked
    let bad = map(
        &Designer::paper(),
        &Grid::parse("d", "6").unwrap(),
        &Grid::parse("l", "1").unwrap(),
        &MapSettings::default(),
        &sim(),
        &|done: usize, total: usize| assert!(done <= total),
    )
    .unwrap();
    let c = &bad.cells[0];
    assert!(
        c.tf_opt.is_none() && c.theta.is_none() && c.note.is_some(),
        "{c:?}"
    );
}

#[test]
fn optimal_tf_finds_the_global_of_several_local_minima() {
    // A design whose model length is wrong by 5 % sin(tf/1 s): the mismatch (amplified by
    // e^{ω tf}) nearly vanishes near tf = kπ s, so Θ(tf) has a local minimum near 2π and 3π,
    // of different depths; the scan's coarse grid (0.25 s) must not settle for the wrong one.
    let design = sta_sweep::named("wobbly", |p: &sta_sweep::PlantSpec, mv: Move| {
        let model = Pendulum::new(p.stored("l")[0] * (1.0 + 0.05 * mv.tf().sin()))?;
        LinearDesign::new(model, mv, Polynomial::paper())
            .solve()
            .map(|x| Box::new(x) as Box<dyn sta_core::CartMotion>)
    });
    let p = Pendulum::new(10.0).unwrap();
    let case = Case::new(p, 2.0).unwrap();
    let search = TfSearch::new(4.0, 11.0, 29, 1e-6).unwrap();
    let best = optimal_tf(&design, &case, &search, &sim()).unwrap();
    assert!(best.local_minima.len() >= 2, "{:?}", best.local_minima);
    let global = best.theta.unwrap();
    let tf = best.tf_opt.unwrap();
    assert_eq!(best.local_minima[0].tf, tf);
    let near = |x: f64| best.local_minima.iter().any(|m| (m.tf - x).abs() < 0.5);
    let pi = std::f64::consts::PI;
    assert!(near(2.0 * pi) && near(3.0 * pi), "{best:?}");
    for m in &best.local_minima[1..] {
        assert!(m.theta.unwrap() > global, "{m:?}");
    }
    // brute force on a fine grid never beats it
    let fine = Grid::new("tf", 4.0, 11.0, 1401).unwrap().values();
    let pts = sweep_tf(&design, &case, &fine, &sim()).unwrap();
    let brute = pts
        .iter()
        .filter_map(|p| p.fictitious_angle_deg)
        .fold(f64::INFINITY, f64::min);
    assert!(
        global <= brute + 1e-12,
        "search {global} vs brute force {brute}"
    );
    // and the minimum is located to the tolerance: ±1e-5 s is no better
    for dt in [-1e-5, 1e-5] {
        let q = sta_sweep::evaluate(&design, &case, tf + dt, &sim());
        assert!(q.fictitious_angle_deg.unwrap() >= global - 1e-12);
    }
}

#[test]
fn sweeps_report_falls_without_nan() {
    let case = Case::new(Pendulum::new(2.0).unwrap(), 3.0).unwrap();
    let tfs = Grid::new("tf", 0.3, 8.0, 12).unwrap().values();
    let pts = sweep_tf(&Designer::paper(), &case, &tfs, &sim()).unwrap();
    assert!(pts[0].fell() && pts[0].fictitious_angle_deg.is_none());
    assert!(pts.iter().any(|p| p.fictitious_angle_deg.is_some()));
    for p in &pts {
        assert!(p.fictitious_angle_deg.is_none_or(|v| v.is_finite()));
        assert!(!p.energy_ratio.is_nan());
    }
}

#[test]
fn bad_ranges_are_rejected_with_clear_errors() {
    let e = |r: Result<Grid, SweepError>| r.unwrap_err().to_string();
    assert!(e(Grid::parse("d", "5:1:3")).contains("A <= B"));
    assert!(e(Grid::parse("l", "1:5:0")).contains("at least 1"));
    assert!(e(Grid::parse("l", "1:nan:3")).contains("finite"));
    assert!(e(Grid::new("tf", f64::INFINITY, 1.0, 3)).contains("finite"));
    assert!(TfSearch::new(0.0, 1.0, 5, 1e-6).is_err());
    assert!(TfSearch::new(1.0, 2.0, 1, 1e-6).is_err());
    assert!(TfSearch::new(1.0, 2.0, 5, f64::NAN).is_err());
    assert!(Case::new(Pendulum::new(1.0).unwrap(), f64::NAN).is_err());
    let case = Case::new(Pendulum::new(1.0).unwrap(), 1.0).unwrap();
    assert!(sweep_tf(&Designer::paper(), &case, &[], &sim()).is_err());
    assert!(sweep_tf(&Designer::paper(), &case, &[1.0, -2.0], &sim()).is_err());
    // a non-positive length in a map is an error, not a panic
    let r = map(
        &Designer::paper(),
        &Grid::parse("d", "1").unwrap(),
        &Grid::parse("l", "-2:2:3").unwrap(),
        &MapSettings::default(),
        &sim(),
        &Silent,
    );
    assert!(r.unwrap_err().to_string().contains("invalid l"));
    let s = MapSettings {
        omega_tf_min: 30.0,
        ..Default::default()
    };
    let r = map(
        &Designer::paper(),
        &Grid::parse("d", "1").unwrap(),
        &Grid::parse("l", "2").unwrap(),
        &s,
        &sim(),
        &Silent,
    );
    assert!(r.is_err());
}

#[test]
fn chains_sweep_and_map_over_a_common_length_scale() {
    // a crane's hook and load, hanging, in its unique design poly:11: Θ obeys the scaling
    // law (d, l_i, tf) → (k d, k l_i, √k tf), so a map over (d, k) has equal cells on the
    // diagonal d ∝ k
    let crane = sta_sweep::PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]).hanging();
    let design = Designer::default_design();
    let a = sweep_tf(
        &design,
        &Case::new(crane.clone(), 2.0).unwrap(),
        &[3.0],
        &sim(),
    )
    .unwrap();
    let b = sweep_tf(
        &design,
        &Case::new(crane.scaled(4.0).unwrap(), 8.0).unwrap(),
        &[6.0],
        &sim(),
    )
    .unwrap();
    let (ta, tb) = (
        a[0].fictitious_angle_deg.unwrap(),
        b[0].fictitious_angle_deg.unwrap(),
    );
    assert!((ta - tb).abs() < 1e-6 * ta, "{ta} vs {tb}");
    let m = sta_sweep::map_scaled(
        &design,
        &crane,
        &Grid::parse("d", "1:2:2").unwrap(),
        &Grid::parse("l-scale", "1:2:2").unwrap(),
        &MapSettings::default(),
        &sim(),
        &Silent,
    )
    .unwrap();
    let (c, e) = (m.cell(0, 0), m.cell(1, 1));
    let (tc, te) = (c.theta.unwrap(), e.theta.unwrap());
    // a minimum near Θ = 0 is as exact as the simulator's tolerance
    assert!((tc - te).abs() < 1e-4 * tc + 1e-9, "{tc} vs {te}");
    assert_eq!(m.settings.orientation, sta_core::Orientation::Hanging);
    // a mismatched plan: lists of different lengths are rejected
    assert!(Case::new(sta_sweep::PlantSpec::chain(vec![1.0, 1.0], vec![1.0]), 1.0).is_err());
}

#[test]
fn chains_sweep_with_their_exact_design() {
    // `sta sweep --ansatz exact` on chains: every duration designed by shooting
    // (docs/theory.md §8) and validated by the simulator, which picks the deviation form for
    // an exact design; the unique linear design of the same moves for comparison
    let sim = Simulator::new(SimSettings::default().rtol(1e-13).atol(1e-18)).unwrap();
    let exact = Designer::named("exact").unwrap();
    assert_eq!(sta_sweep::Design::name(&exact), "exact");
    let linear = Designer::default_design();
    let crane = sta_sweep::PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]).hanging();
    let inverted = sta_sweep::PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 1.0]);
    let triple = sta_sweep::PlantSpec::chain(vec![1.0; 3], vec![1.0; 3]).hanging();
    for (plant, d, tfs) in [
        (crane, 2.0, vec![2.5, 3.0, 4.0]),
        (inverted, 0.2, vec![2.0, 2.5]),
        (triple, 1.0, vec![3.0]),
    ] {
        let case = Case::new(plant, d).unwrap();
        let pts = sweep_tf(&exact, &case, &tfs, &sim).unwrap();
        let lin = sweep_tf(&linear, &case, &tfs, &sim).unwrap();
        assert_eq!(pts.len(), tfs.len());
        for (p, l) in pts.iter().zip(&lin) {
            assert_eq!(p.status, sta_sweep::Status::Ok, "{p:?}");
            let theta = p.fictitious_angle_deg.unwrap();
            assert!(theta < 1e-6, "tf {}: Θ {theta}°", p.tf);
            // the exact design ends at rest where the linear one leaves the nonlinearity's
            // excitation (or falls)
            assert!(l.energy_ratio > 1e6 * p.energy_ratio, "{l:?} {p:?}");
        }
    }
}
