//! A residual bound over a range checked on the exact model (`docs/theory.md` §7.8,
//! (T7.12)–(T7.13)): the design meets it at the samples and between them — checked here by
//! simulating the exact model independently at ratios a quarter of the way between samples —
//! while the same design without the bound breaks it; an inverted pendulum's range is met or
//! refused in one line.

use sta_design::{design, DesignChoice, DesignSpec, Designed, InsensitivitySpec, PlantSpec};
use sta_optim::Limits;
use sta_sim::{SimSettings, Simulator};

/// Θ (degrees) of the exact model of `plant` under the design's motion, by the simulator at
/// tighter tolerances than the design's check.
fn exact_theta(designed: &Designed, plant: &PlantSpec) -> f64 {
    let sim = Simulator::new(SimSettings::default().rtol(1e-11).atol(1e-13)).unwrap();
    let out = sim
        .simulate(designed.motion(), &*plant.build().unwrap())
        .unwrap();
    assert!(!out.fell());
    out.fictitious_angle_deg().unwrap()
}

fn range_of(designed: &Designed) -> sta_optim::RangeReport {
    let r = designed.optimiser().expect("an optimised design");
    r.range.clone().expect("a range report")
}

/// The single-pendulum crane: 8 m of rope, 4 m in 10 s under 0.6 m/s², Θ ≤ 0.1° for ±10 %.
#[test]
fn a_crane_holds_its_bound_on_the_exact_model_between_the_samples() {
    let plant = PlantSpec::pendulum(8.0).hanging();
    let spec = InsensitivitySpec::parse("l=-10%:+10%", 0.1, None).unwrap();
    let choice = DesignChoice::named("bernstein:24").limits(Limits::none().with_a_max(0.6));
    let plain =
        design(&DesignSpec::new(plant.clone(), 4.0, 10.0).with_choice(choice.clone())).unwrap();
    let held = design(
        &DesignSpec::new(plant.clone(), 4.0, 10.0).with_choice(choice.insensitive(spec.clone())),
    )
    .unwrap();
    let range = range_of(&held);
    assert_eq!(range.exact_met(), Some(true), "{range:?}");
    let ratios: Vec<f64> = range.samples.iter().map(|s| s.ratio).collect();
    let mut between = Vec::new();
    for w in ratios.windows(2) {
        between.push(0.75 * w[0] + 0.25 * w[1]);
        between.push(0.25 * w[0] + 0.75 * w[1]);
    }
    let mut plain_worst: f64 = 0.0;
    for &r in ratios.iter().chain(&between) {
        let truth = spec.perturbed(&plant, r).unwrap();
        let theta = exact_theta(&held, &truth);
        // the samples and midpoints are the design's own check; the quarter points are not,
        // and stay within 2 % of the bound (the samples are π/16 of phase apart)
        let slack = if ratios.contains(&r) {
            1.0 + 1e-6
        } else {
            1.02
        };
        assert!(theta <= 0.1 * slack, "ratio {r}: Θ {theta}°");
        plain_worst = plain_worst.max(exact_theta(&plain, &truth));
    }
    // the bound binds: the same basis without it leaves more than it allows
    assert!(plain_worst > 0.2, "plain design: {plain_worst}°");
}

/// A double-pendulum crane with a range on the payload's mass: met on the exact model.
#[test]
fn a_payload_mass_range_on_a_double_crane() {
    let plant = PlantSpec::chain(vec![4.0, 1.5], vec![50.0, 500.0]).hanging();
    let spec = InsensitivitySpec::parse("m2=-20%:+20%", 0.2, Some(9)).unwrap();
    let d = design(
        &DesignSpec::new(plant.clone(), 3.0, 12.0)
            .with_choice(DesignChoice::named("bernstein:32").insensitive(spec.clone())),
    )
    .unwrap();
    let range = range_of(&d);
    assert_eq!(range.samples.len(), 9);
    assert_eq!(range.exact_met(), Some(true), "{range:?}");
    for s in &range.samples {
        let theta = exact_theta(&d, &spec.perturbed(&plant, s.ratio).unwrap());
        assert!(theta <= 0.2 * (1.0 + 1e-6), "ratio {}: {theta}°", s.ratio);
    }
}

/// The inverted pendulum's growing mode: a range is either met on the exact model or refused
/// with one sentence (a certificate, exit 2), never a design that quietly breaks it.
#[test]
fn an_inverted_range_is_met_or_refused() {
    let plant = PlantSpec::pendulum(1.0);
    let spec = InsensitivitySpec::parse("l=-2%:+2%", 0.5, None).unwrap();
    let r = design(
        &DesignSpec::new(plant, 0.05, 2.0)
            .with_choice(DesignChoice::named("bernstein:20").insensitive(spec)),
    );
    match r {
        Ok(d) => {
            let range = range_of(&d);
            let warned = d.optimiser().is_some_and(|rep| !rep.warnings.is_empty());
            assert!(range.exact_met() == Some(true) || warned, "{range:?}");
        }
        Err(e) => {
            assert!(e.is_input_error(), "{e}");
            assert!(e.to_string().contains("residual bound"), "{e}");
        }
    }
}
