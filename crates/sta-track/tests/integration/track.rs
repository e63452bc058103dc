//! Checks of sta-track against independent computations: closed forms and scipy for the CARE,
//! an independent TVLQR for the paper's move, and the behaviour the issue asks for.

use std::sync::Arc;

use nalgebra::DMatrix;
use sta_core::{bases, Chain, LinearDesign, Move, Orientation, Pendulum, Plant, Protocol};
use sta_track::{
    care::solve_care, linearise, simulate, MonteCarlo, OpenLoop, TrackError, Tracking, Trial,
    TvlqrSettings, Weights,
};

pub(crate) fn paper_design() -> Protocol {
    LinearDesign::new(
        Pendulum::new(10.0).unwrap(),
        Move::new(2.0, 6.0).unwrap(),
        bases::from_name("poly7").unwrap(),
    )
    .solve()
    .unwrap()
}

pub(crate) fn double_design() -> (Chain, Protocol) {
    let chain = Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap();
    let design = LinearDesign::new(
        chain.clone(),
        Move::new(0.05, 2.0).unwrap(),
        bases::from_name("poly:11").unwrap(),
    )
    .solve()
    .unwrap();
    (chain, design)
}

fn matrix(rows: &serde_json::Value) -> DMatrix<f64> {
    let rows = rows.as_array().unwrap();
    let r = rows.len();
    let c = rows[0].as_array().unwrap().len();
    let v: Vec<f64> = rows
        .iter()
        .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect();
    DMatrix::from_row_slice(r, c, &v)
}

#[test]
fn care_double_integrator_closed_form() {
    // S = [[√q1·√(q2 + 2√(q1 r)) , √(q1 r)], [√(q1 r), √(r (q2 + 2√(q1 r)))]]
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    for (q1, q2, r) in [(1.0, 1.0, 1.0), (4.0, 0.5, 0.1), (0.01, 3.0, 20.0)] {
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![q1, q2]));
        let c = solve_care(&a, &b, &q, &DMatrix::from_element(1, 1, r)).unwrap();
        let s12 = (q1 * r).sqrt();
        let s22 = (r * (q2 + 2.0 * s12)).sqrt();
        let s11 = s12 * s22 / r;
        for (got, want) in [(c.s[(0, 0)], s11), (c.s[(0, 1)], s12), (c.s[(1, 1)], s22)] {
            assert!((got - want).abs() < 1e-11 * want, "{got} vs {want}");
        }
        assert!(c.residual < 1e-14, "{}", c.residual);
        assert!(c.closed_loop_abscissa < 0.0);
    }
}

#[test]
fn care_matches_scipy() {
    let cases: serde_json::Value =
        serde_json::from_str(include_str!("../reference/care_scipy.json")).unwrap();
    for case in cases.as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (a, b, q, r) = (
            matrix(&case["a"]),
            matrix(&case["b"]),
            matrix(&case["q"]),
            matrix(&case["r"]),
        );
        let c = solve_care(&a, &b, &q, &r).unwrap();
        let s = matrix(&case["s"]);
        let k = matrix(&case["k"]);
        let err = (&c.s - &s).norm() / s.norm();
        assert!(err < 1e-10, "{name}: S differs by {err:e}");
        let err = (&c.gain - &k).norm() / k.norm();
        assert!(err < 1e-10, "{name}: K differs by {err:e}");
        assert!(c.residual < 1e-13, "{name}: residual {:e}", c.residual);
        assert!(case["relative_residual"].as_f64().unwrap() < 1e-13);
    }
}

/// The linearisation of the exact models at rest is the linear model scipy's case was built
/// from (independently, by hand).
#[test]
fn linearisation_at_rest_matches_the_reference_models() {
    let cases: serde_json::Value =
        serde_json::from_str(include_str!("../reference/care_scipy.json")).unwrap();
    let plants: [(&str, Box<dyn Plant>); 2] = [
        ("cart_pendulum_l10", Box::new(Pendulum::new(10.0).unwrap())),
        (
            "cart_double_pendulum",
            Box::new(Chain::new(vec![1.0, 1.0], vec![1.0, 1.0]).unwrap()),
        ),
    ];
    for (name, plant) in plants {
        let case = cases
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap();
        let n = plant.coordinates();
        let (a, b) = linearise(&*plant, &vec![0.0; n], &vec![0.0; n], 0.0);
        assert!((&a - matrix(&case["a"])).norm() < 1e-8, "{name}: A {a}");
        assert!((&b - matrix(&case["b"])).norm() < 1e-8, "{name}: B {b}");
    }
}

/// The paper's move with the true pole 5 % longer (10.5 m): the issue's figures.
#[test]
fn paper_move_with_a_longer_pole() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.5).unwrap();
    let c = tracking.compare(&truth, &Trial::default()).unwrap();
    let open = c.open_loop.fictitious_angle_deg.unwrap();
    assert!((open - 9.4).abs() < 0.05, "open loop {open}");
    let tracked = c.tracked.fictitious_angle_deg.unwrap();
    let settled = c.tracked.fictitious_angle_settled_deg.unwrap();
    assert!(tracked < open / 20.0, "tracked {tracked}");
    assert!(settled < 0.1, "settled {settled}");
    assert!(c.tracked.cart_final_error_m < 0.1);
    assert!(!c.tracked.fell && !c.lqr_only.fell);
    // left alone after tf, the open loop keeps growing
    assert!(c.open_loop.fictitious_angle_settled_deg.unwrap_or(180.0) > open);
    assert_eq!(c.tracked.saturated_fraction, 0.0);

    // the independent TVLQR's weights, Q = diag(1, 1, 100, 10), R = 1: 0.21° at tf, 0.044°
    // settled
    let settings =
        TvlqrSettings::default().weights(Weights::diagonal(vec![1.0, 1.0, 100.0, 10.0], 1.0));
    let tracking = Tracking::new(Arc::new(paper_design()), &settings).unwrap();
    let c = tracking.compare(&truth, &Trial::default()).unwrap();
    let at_tf = c.tracked.fictitious_angle_deg.unwrap();
    let settled = c.tracked.fictitious_angle_settled_deg.unwrap();
    assert!((at_tf - 0.21).abs() < 0.005, "{at_tf}");
    assert!((settled - 0.044).abs() < 0.001, "{settled}");
}

/// On the design plant itself the open loop is the design (Θ of the paper's Fig. 3, 0.381°)
/// and the tracker leaves less.
#[test]
fn on_the_design_plant() {
    let design = Arc::new(paper_design());
    let open = OpenLoop::new(design.clone());
    let run = simulate(
        &Pendulum::new(10.0).unwrap(),
        &open,
        6.0,
        2.0,
        &Trial::default(),
    )
    .unwrap();
    let report = sta_track::TrackReport::from_run(&Pendulum::new(10.0).unwrap(), &run, 2.0);
    let theta = report.fictitious_angle_deg.unwrap();
    assert!((theta - 0.381_099).abs() < 1e-4, "{theta}");
    assert!(report.cart_final_error_m < 1e-9);
}

#[test]
fn double_pendulum_recovers_from_an_initial_error() {
    let (chain, design) = double_design();
    let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default()).unwrap();
    // the issue's `--theta0-deg 1,0`
    let c = tracking
        .compare(&chain, &Trial::default().theta0_deg(vec![1.0, 0.0]))
        .unwrap();
    assert!(c.open_loop.fell && !c.tracked.fell);
    assert!(c.tracked.fictitious_angle_settled_deg.unwrap() < 0.1);
    let trial = Trial::default().theta0_deg(vec![1.5, 0.0]);
    let runs = tracking.runs(&chain, &trial).unwrap();
    let c = tracking.compare(&chain, &trial).unwrap();
    assert!(c.open_loop.fell, "open loop should fall: {:?}", c.open_loop);
    assert!(!c.tracked.fell);
    let settled = c.tracked.fictitious_angle_settled_deg.unwrap();
    assert!(settled < 0.1, "{settled}");
    // ends at rest: cart at d and still, links still
    let x = &runs.tracked.state_end;
    assert!(c.tracked.cart_final_error_m < 0.01, "{x:?}");
    assert!(
        x[1].abs() < 0.01 && x[4].abs() < 0.01 && x[5].abs() < 0.01,
        "{x:?}"
    );
    // sampled at 200 Hz as well
    let c = tracking
        .compare(&chain, &trial.clone().rate_hz(200.0))
        .unwrap();
    assert!(!c.tracked.fell && c.tracked.fictitious_angle_settled_deg.unwrap() < 0.2);
}

#[test]
fn noise_is_reproducible_bit_for_bit() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.5).unwrap();
    let trial = Trial::default().rate_hz(100.0).noise_deg(0.1).seed(42);
    let a = tracking.compare(&truth, &trial).unwrap();
    let b = tracking.compare(&truth, &trial).unwrap();
    assert_eq!(a, b);
    let c = tracking.compare(&truth, &trial.clone().seed(43)).unwrap();
    assert_ne!(a.tracked, c.tracked);
    // the open loop does not measure: noise cannot touch it
    assert_eq!(a.open_loop, c.open_loop);
    assert!(a.tracked.fictitious_angle_settled_deg.unwrap() < 1.0);
}

#[test]
fn saturation_is_reported_never_a_panic() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.5).unwrap();
    for trial in [
        Trial::default().rate_hz(100.0).a_max(1.0),
        Trial::default().a_max(1.0),
    ] {
        let c = tracking.compare(&truth, &trial).unwrap();
        // the LQR-only baseline asks for 2 m/s² at the start
        assert!(c.lqr_only.saturated_fraction > 0.0, "{:?}", c.lqr_only);
        assert!(c.lqr_only.peak_acceleration_m_s2 > 1.0);
        assert!(c.open_loop.saturated_fraction > 0.0);
    }
    // a limit no controller can live with: falls are reported, nothing panics
    let c = tracking
        .compare(
            &truth,
            &Trial::default()
                .rate_hz(100.0)
                .a_max(0.05)
                .theta0_deg(vec![3.0]),
        )
        .unwrap();
    assert!(c.tracked.fell && c.tracked.fell_at_s.is_some());
    assert!(c.tracked.fictitious_angle_settled_deg.is_none());
    assert!(c.tracked.saturated_fraction > 0.5);
    let json = serde_json::to_string(&c).unwrap();
    assert!(!json.contains("NaN"));
}

#[test]
fn push_delay_and_hanging_chains() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.5).unwrap();
    let trial = Trial::default()
        .rate_hz(100.0)
        .delay_ms(20.0)
        .push(3.0, 0.02);
    let c = tracking.compare(&truth, &trial).unwrap();
    assert!(!c.tracked.fell, "{:?}", c.tracked);
    assert!(c.tracked.fictitious_angle_settled_deg.unwrap() < 0.5);
    // the push shows: a continuous controller with and without it
    let calm = tracking.compare(&truth, &Trial::default()).unwrap();
    let pushed = tracking
        .compare(&truth, &Trial::default().push(3.0, 0.02))
        .unwrap();
    assert!(pushed.tracked.max_abs_theta_deg > calm.tracked.max_abs_theta_deg);
    assert!(!pushed.tracked.fell && pushed.tracked.fictitious_angle_settled_deg.unwrap() < 0.5);
    assert_ne!(pushed.open_loop, calm.open_loop);
    // a hanging crane (l = (5, 2) m), 5 % longer than designed for: the tracker damps it
    let crane = Chain::new(vec![5.0, 2.0], vec![1.0, 1.0])
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let design = LinearDesign::new(
        crane.clone(),
        Move::new(8.0, 6.0).unwrap(),
        bases::from_name("poly:11").unwrap(),
    )
    .solve()
    .unwrap();
    let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default()).unwrap();
    let truth = crane.with_length_factor(1.05).unwrap();
    let c = tracking.compare(&truth, &Trial::default()).unwrap();
    let open = c.open_loop.fictitious_angle_settled_deg.unwrap();
    let tracked = c.tracked.fictitious_angle_settled_deg.unwrap();
    assert!(tracked < open / 2.0, "open {open}, tracked {tracked}");
}

#[test]
fn bad_settings_are_typed_errors() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.0).unwrap();
    for trial in [
        Trial::default().noise_deg(0.1),
        Trial::default().delay_ms(5.0),
        Trial::default().rate_hz(-1.0),
        Trial::default().a_max(0.0),
        Trial::default().theta0_deg(vec![1.0, 1.0]),
        Trial::default().settle(f64::NAN),
    ] {
        let r = tracking.compare(&truth, &trial);
        assert!(
            matches!(
                r,
                Err(TrackError::InvalidInput { .. }) | Err(TrackError::Dimension(_))
            ),
            "{trial:?}: {r:?}"
        );
    }
    let r = Tracking::new(
        Arc::new(paper_design()),
        &TvlqrSettings::default().weights(Weights::default().r(-1.0)),
    );
    assert!(matches!(r, Err(TrackError::InvalidInput { .. })));
    // a true plant with another number of links than the design's
    let r = tracking.compare(
        &Chain::new(vec![5.0, 5.0], vec![1.0, 1.0]).unwrap(),
        &Trial::default(),
    );
    assert!(matches!(r, Err(TrackError::Dimension(_))), "{r:?}");
    // the controllers never index a short state
    let tvlqr = tracking.tracker();
    let _ = sta_track::Controller::control(tvlqr, 1.0, &[0.0]);
    let _ = sta_track::Controller::control(tracking.regulator(), 1.0, &[]);
    // a zero cart weight leaves the cart's position undetectable: no stabilising solution
    let r = Tracking::new(
        Arc::new(paper_design()),
        &TvlqrSettings::default().weights(Weights::default().q_cart(0.0)),
    );
    assert!(r.is_err());
}

#[test]
fn monte_carlo_is_the_same_on_any_thread_count() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let base = Pendulum::new(10.0).unwrap();
    let mc = MonteCarlo::default()
        .runs(24)
        .seed(7)
        .l_error_std(0.05)
        .theta0_std_deg(0.5);
    let trial = Trial::default().rate_hz(50.0).noise_deg(0.05);
    let run_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let count = std::sync::atomic::AtomicUsize::new(0);
            let r = mc
                .run_with_progress(&tracking, &base, &trial, &|_, total| {
                    assert_eq!(total, 24);
                    count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                })
                .unwrap();
            assert_eq!(count.into_inner(), 24);
            r
        })
    };
    let one = run_on(1);
    let three = run_on(3);
    assert_eq!(one, three);
    assert_eq!(
        serde_json::to_string(&one).unwrap(),
        serde_json::to_string(&three).unwrap()
    );
    assert_eq!(one.runs, 24);
    assert!(one.success_rate.tracked > 0.9, "{:?}", one.success_rate);
    assert!(one.success_rate.open_loop < 0.5, "{:?}", one.success_rate);
    let q = one.quantiles.tracked.fictitious_angle_settled_deg;
    assert!(q.p50.unwrap() <= q.p95.unwrap() && q.p95.unwrap() <= q.max.unwrap());
    // a different seed draws different errors
    let other = mc.seed(8).run(&tracking, &base, &trial).unwrap();
    assert_ne!(one.quantiles, other.quantiles);
}

#[test]
fn report_serialises_with_the_issue_names() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let c = tracking
        .compare(&Pendulum::new(10.5).unwrap(), &Trial::default())
        .unwrap();
    let v = serde_json::to_value(&c).unwrap();
    for key in ["open_loop", "tracked", "lqr_only"] {
        let r = v[key].as_object().unwrap();
        let mut names: Vec<&str> = r.keys().map(|k| k.as_str()).collect();
        names.sort();
        assert_eq!(
            names,
            [
                "cart_final_error_m",
                "cart_max_m",
                "cart_min_m",
                "fell",
                "fell_at_s",
                "fictitious_angle_deg",
                "fictitious_angle_settled_deg",
                "max_abs_theta_deg",
                "peak_acceleration_m_s2",
                "peak_applied_acceleration_m_s2",
                "peak_speed_m_s",
                "saturated_fraction"
            ]
        );
    }
}

/// The stored gains do not depend on how densely `S` is stored: the default against 20 times
/// more nodes, along the paper's move and the double pendulum's.
#[test]
fn gains_are_stored_densely_enough() {
    let (_, dbl) = double_design();
    let designs: [Arc<dyn sta_core::CartMotion>; 2] = [Arc::new(paper_design()), Arc::new(dbl)];
    for design in designs {
        let coarse = sta_track::Tvlqr::new(design.clone(), &TvlqrSettings::default()).unwrap();
        let fine =
            sta_track::Tvlqr::new(design.clone(), &TvlqrSettings::default().nodes(400)).unwrap();
        let m = coarse.state_size();
        let tf = design.duration();
        let (mut a, mut b) = (vec![0.0; m], vec![0.0; m]);
        let mut worst = 0.0f64;
        for i in 0..=200 {
            let t = tf * i as f64 / 200.0;
            coarse.gain(t, &mut a);
            fine.gain(t, &mut b);
            let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (x, y) in a.iter().zip(&b) {
                worst = worst.max((x - y).abs() / scale);
            }
        }
        assert!(
            worst < 1e-4,
            "{}: gains differ by {worst:e}",
            design.label()
        );
    }
}

/// Without drive limits nothing is clipped and the applied input is the command.
#[test]
fn a_drive_without_limits_applies_the_command() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let c = tracking
        .compare(&Pendulum::new(10.5).unwrap(), &Trial::default())
        .unwrap();
    assert_eq!(c.tracked.saturated_fraction, 0.0);
    assert!(
        (c.tracked.peak_applied_acceleration_m_s2 - c.tracked.peak_acceleration_m_s2).abs()
            < 1e-9 * c.tracked.peak_acceleration_m_s2
    );
}

/// A lab cart-pole (inverted, l = 0.3 m, d = 0.2 m, track ±0.4 m) under a 5 m/s² drive with
/// 10 % length errors: a run whose cart leaves the track fails, the worst excursion behind the
/// start is the least `cart_min_m` of all runs, and a study is the same run twice.
#[test]
fn monte_carlo_counts_the_track_and_ranks_by_magnitude() {
    let design = LinearDesign::new(
        Pendulum::new(0.3).unwrap(),
        Move::new(0.2, 1.2).unwrap(),
        bases::from_name("poly7").unwrap(),
    )
    .solve()
    .unwrap();
    let tracking = Tracking::new(Arc::new(design), &TvlqrSettings::default()).unwrap();
    let base = Pendulum::new(0.3).unwrap();
    let mc = MonteCarlo::default()
        .runs(24)
        .seed(3)
        .l_error_std(0.1)
        .track(Some(-0.04), Some(0.24));
    let trial = Trial::default().a_max(5.0).rate_hz(200.0);
    let runs = mc
        .comparisons(&tracking, &base, &trial, &|_, _| {})
        .unwrap();
    let report = mc.summarise(&runs);
    assert_eq!(report, mc.run(&tracking, &base, &trial).unwrap());
    let off = |r: &sta_track::TrackReport| r.cart_min_m < -0.04 || r.cart_max_m > 0.24;
    let mut off_track = 0;
    for c in &runs {
        for r in [&c.open_loop, &c.tracked, &c.lqr_only] {
            if off(r) {
                assert!(!mc.succeeded(r), "{r:?}");
                off_track += 1;
            }
            assert!(r.peak_applied_acceleration_m_s2 <= 5.0 * (1.0 + 1e-12));
        }
    }
    assert!(off_track > 0, "the case should put some runs off the track");
    let count = |f: &dyn Fn(&sta_track::Comparison) -> bool| {
        runs.iter().filter(|c| f(c)).count() as f64 / runs.len() as f64
    };
    assert_eq!(report.off_track_rate.tracked, count(&|c| off(&c.tracked)));
    assert_eq!(report.off_track_rate.lqr_only, count(&|c| off(&c.lqr_only)));
    assert!(report.success_rate.tracked <= 1.0 - report.off_track_rate.tracked);
    // the worst excursion: the least position any run reached, and the largest
    let least = runs
        .iter()
        .map(|c| c.lqr_only.cart_min_m)
        .fold(f64::INFINITY, f64::min);
    let most = runs
        .iter()
        .map(|c| c.lqr_only.cart_max_m)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(report.quantiles.lqr_only.cart_min_m.max, Some(least));
    assert_eq!(report.quantiles.lqr_only.cart_max_m.max, Some(most));
    let q = report.quantiles.lqr_only.cart_min_m;
    assert!(q.max.unwrap() <= q.p95.unwrap() && q.p95.unwrap() <= q.p50.unwrap());
}

/// Bounded work and plausible errors: beyond the documented bounds, a typed error.
#[test]
fn bounds_on_the_work_and_on_the_errors() {
    let tracking = Tracking::new(Arc::new(paper_design()), &TvlqrSettings::default()).unwrap();
    let truth = Pendulum::new(10.0).unwrap();
    // 1e9 Hz over 8 s; a settle of 1e6 s, far beyond 100 periods (635 s)
    for trial in [
        Trial::default().rate_hz(1e9),
        Trial::default().settle(1e6),
        Trial::default().settle(700.0),
    ] {
        let r = tracking.compare(&truth, &trial);
        assert!(
            matches!(r, Err(TrackError::InvalidInput { .. })),
            "{trial:?}: {r:?}"
        );
    }
    // just inside and just beyond 1e6 samples of a 6.5 s run
    assert!(Trial::default()
        .rate_hz(1.5e5)
        .settle(0.5)
        .check(&truth, 6.0)
        .is_ok());
    assert!(Trial::default()
        .rate_hz(1.6e5)
        .settle(0.5)
        .check(&truth, 6.0)
        .is_err());
    // a study: the total of its samples is bounded too; spreads of 50 % are refused
    let trial = Trial::default().rate_hz(1e5);
    let r = MonteCarlo::default()
        .runs(200)
        .run(&tracking, &truth, &trial);
    assert!(
        matches!(r, Err(TrackError::InvalidInput { name: "runs", .. })),
        "{r:?}"
    );
    for std in [0.5, 5.0] {
        let r = MonteCarlo::default().runs(2).l_error_std(std).run(
            &tracking,
            &truth,
            &Trial::default(),
        );
        assert!(
            matches!(
                r,
                Err(TrackError::InvalidInput {
                    name: "l_error_std",
                    ..
                })
            ),
            "{r:?}"
        );
    }
}

/// The default settle is two periods of the design plant's slowest mode: 8.97 s for a 5 m
/// crane, where 2 s is under half a period.
#[test]
fn the_default_settle_is_two_periods() {
    let crane = Pendulum::new(5.0)
        .unwrap()
        .with_orientation(Orientation::Hanging);
    let expected = 2.0 * std::f64::consts::TAU / (sta_core::STANDARD_GRAVITY / 5.0).sqrt();
    assert!((sta_track::default_settle(&crane) - expected).abs() < 1e-12);
    assert!((expected - 8.97).abs() < 0.01);
    let o = sta_track::TrackOptions::default();
    assert_eq!(o.trial(&crane).settle_value(), expected);
    let given = sta_track::TrackOptions {
        settle: Some(1.0),
        ..o
    };
    assert_eq!(given.trial(&crane).settle_value(), 1.0);
}
