//! The reports' keys and values, against the figures they render.

use super::*;
use crate::{design, DesignSpec, PlantSpec};
use sta_sim::{SimSettings, Simulator};

/// Runs `spec` and returns the simulation report as JSON.
fn report(spec: &DesignSpec) -> Value {
    let d = design(spec).unwrap();
    let plant = spec.plant.build().unwrap();
    let sim = Simulator::new(SimSettings::default()).unwrap();
    let (o, l) = (
        sim.simulate(d.motion(), &*plant).unwrap(),
        sim.simulate_linear(d.motion(), &*plant).unwrap(),
    );
    let f = measured(d.motion()).unwrap();
    let r = simulation_report(&o, &l, &f, &*plant, Some(&d), design_params(spec));
    serde_json::to_value(r).unwrap()
}

fn number(v: f64) -> Value {
    finite_or_null(v)
}

#[test]
fn fig3_report_has_the_cli_keys() {
    let v = report(&DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0));
    let theta = v["fictitious_angle_deg"].as_f64().unwrap();
    // Fig. 3 of the paper (`docs/theory.md` §6): Θ after the poly7 move
    assert!((theta - 0.3810991898).abs() < 1e-6, "{theta}");
    for key in [
        "theta_final_rad",
        "theta_dot_final_rad_s",
        "max_abs_theta_deg",
        "fell",
        "fell_at_s",
        "links",
        "modes",
        "excitation_energy_j_per_kg",
        "linear",
        "integrator",
        "conditions",
        "condition_number",
        "peak_acceleration_m_s2",
        "cart_final_m",
        "theta_error_estimate_deg",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    // a linear design has no Newton figures, a plant without a cart mass no force
    for key in ["newton_iterations", "peak_force_n", "length_sensitivity"] {
        assert!(v.get(key).is_none(), "{key}");
    }
    assert_eq!(v["params"]["l"], number(10.0));
    assert_eq!(v["params"]["ansatz"], "poly7");
    assert!(v["params"].get("m").is_none());
    assert_eq!(v["links"].as_array().unwrap().len(), 1);
    // ω = √(g/l) of the single pendulum
    let omega = v["modes"][0]["omega_rad_s"].as_f64().unwrap();
    assert!((omega - (9.81f64 / 10.0).sqrt()).abs() < 1e-12, "{omega}");
}

#[test]
fn exact_design_reports_newton_and_theta_coefficients() {
    let spec = DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0)
        .with_choice(crate::DesignChoice::named("exact"));
    let v = report(&spec);
    assert!(v["newton_iterations"].as_u64().unwrap() >= 1);
    assert!(v.get("condition_number").is_none());
    let d = design(&spec).unwrap();
    let f = d.figures();
    assert_eq!((f.coefficients_of, f.coefficients_unit()), ("theta", "rad"));
    let r = serde_json::to_value(design_report(
        &d,
        &measured(d.motion()).unwrap(),
        None,
        design_params(&spec),
    ))
    .unwrap();
    assert_eq!(r["coefficients_unit"], "rad");
    assert_eq!(r["condition_number"], Value::Null);
    assert_eq!(r["cart_coefficients"], Value::Null);
    assert!(r.get("exact_check").is_none());
}

#[test]
fn chain_report_has_every_link() {
    let crane = PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging();
    let spec = DesignSpec::new(crane, 2.0, 3.0);
    let v = report(&spec);
    assert_eq!(v["links"].as_array().unwrap().len(), 2);
    assert_eq!(v["linear"]["links"].as_array().unwrap().len(), 2);
    assert_eq!(v["modes"].as_array().unwrap().len(), 2);
    assert_eq!(v["params"]["l"], serde_json::to_value([1.0, 1.0]).unwrap());
    assert_eq!(v["params"]["m"], serde_json::to_value([1.0, 1.0]).unwrap());
    let d = design(&spec).unwrap();
    let f = CartFigures::measure(d.motion(), CartFigures::DEFAULT_POINTS);
    let r = serde_json::to_value(design_report(&d, &f, None, design_params(&spec))).unwrap();
    assert_eq!(r["links"], 2);
    assert_eq!(r["label"], d.name());
    assert!((r["cart_final_m"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(r["coefficients_of"], d.figures().coefficients_of);
}

#[test]
fn simulation_params_and_length_sensitivity() {
    let crane = PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 2.0]).hanging();
    let settings = SimSettings::default();
    let p = serde_json::to_value(simulation_params(
        &settings,
        &crane.scaled(1.05).unwrap(),
        true,
        false,
    ))
    .unwrap();
    assert_eq!(p["plant_l"], serde_json::to_value([1.05, 1.05]).unwrap());
    assert_eq!(p["plant_m"], serde_json::to_value([1.0, 2.0]).unwrap());
    assert_eq!(p["plant_g"], number(crane.g));
    assert_eq!(p["method"], settings.method.as_str());
    assert_eq!(p["rtol"], number(settings.rtol));
    assert_eq!(p["atol"], number(settings.atol));
    assert_eq!(p["high_accuracy"], true);
    assert_eq!(p["deviation_formulation"], false);
    let one = serde_json::to_value(simulation_params(
        &settings,
        &PlantSpec::pendulum(10.0),
        false,
        true,
    ))
    .unwrap();
    assert_eq!(one["plant_l"], number(10.0));
    assert!(one.get("plant_m").is_none());

    let spec = DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0);
    let d = design(&spec).unwrap();
    let plant = spec.plant.build().unwrap();
    let sim = Simulator::new(SimSettings::default()).unwrap();
    let (o, l) = (
        sim.simulate(d.motion(), &*plant).unwrap(),
        sim.simulate_linear(d.motion(), &*plant).unwrap(),
    );
    let f = measured(d.motion()).unwrap();
    let params = with_params(
        design_params(&spec),
        simulation_params(&settings, &spec.plant, false, false),
    );
    let long = PlantSpec::pendulum(10.5);
    let on_long = sim.simulate(d.motion(), &*long.build().unwrap()).unwrap();
    let r = simulation_report(&o, &l, &f, &*plant, Some(&d), params).with_length_sensitivity(&[(
        0.05,
        10.5,
        on_long.clone(),
    )]);
    let v = serde_json::to_value(&r).unwrap();
    // the design's and the run's entries side by side in one `params`
    assert_eq!(v["params"]["l"], number(10.0));
    assert_eq!(v["params"]["plant_l"], number(10.0));
    assert_eq!(v["params"]["method"], settings.method.as_str());
    let s = &v["length_sensitivity"][0];
    assert_eq!(
        (&s["length_error"], &s["plant_l"], &s["fell"]),
        (&number(0.05), &number(10.5), &Value::Bool(false))
    );
    match angle_deg(on_long.fictitious) {
        Some(t) => assert_eq!(s["fictitious_angle_deg"], number(t)),
        None => assert!(s["fictitious_angle_deg"].is_null()),
    }
}

#[test]
fn figures_that_are_not_finite_are_null() {
    assert_eq!(finite_or_null(f64::NAN), Value::Null);
    assert_eq!(finite_or_null(f64::INFINITY), Value::Null);
    assert_eq!(per_link(&[1.5]), number(1.5));
    let r = CartReport {
        cart_final_m: f64::NAN,
        cart_final_velocity_m_s: 0.0,
        peak_velocity_m_s: 1.0,
        peak_acceleration_m_s2: 2.0,
        peak_jerk_m_s3: 3.0,
        cart_min_m: 0.0,
        cart_max_m: 1.0,
    };
    let v = serde_json::to_value(r).unwrap();
    assert_eq!(v["cart_final_m"], Value::Null);
    assert_eq!(v["peak_jerk_m_s3"], number(3.0));
}

#[test]
fn force_figures_appear_when_the_outcome_has_them() {
    let spec = DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0);
    let d = design(&spec).unwrap();
    let plant = spec.plant.build().unwrap();
    let sim = Simulator::new(SimSettings::default()).unwrap();
    let (mut o, mut l) = (
        sim.simulate(d.motion(), &*plant).unwrap(),
        sim.simulate_linear(d.motion(), &*plant).unwrap(),
    );
    let f = measured(d.motion()).unwrap();
    // a cart of 1 kg following the move exactly, with nothing hanging on it: F = x0''
    let n = 20_001;
    let dt = 6.0 / (n - 1) as f64;
    let forces: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let c = d.motion().cart(i as f64 * dt);
            (c.acceleration, c.velocity)
        })
        .collect();
    let peak = forces.iter().fold(0.0f64, |m, (a, _)| m.max(a.abs()));
    let energy: f64 = forces.iter().map(|(a, _)| a * a * dt).sum();
    let work: f64 = forces.iter().map(|(a, v)| (a * v).max(0.0) * dt).sum();
    let force = sta_sim::ForceFigures {
        peak_force_n: peak,
        force_rms_n: (energy / 6.0).sqrt(),
        positive_work_j: work,
        force_energy_n2_s: energy,
    };
    o.force = Some(force);
    l.force = Some(force);
    let v = serde_json::to_value(simulation_report(
        &o,
        &l,
        &f,
        &*plant,
        Some(&d),
        design_params(&spec),
    ))
    .unwrap();
    for (key, want) in [
        ("peak_force_n", force.peak_force_n),
        ("force_rms_n", force.force_rms_n),
        ("positive_work_j", force.positive_work_j),
        ("force_energy_n2_s", force.force_energy_n2_s),
    ] {
        assert_eq!(v[key], number(want), "{key}");
        assert_eq!(v["linear"][key], number(want), "linear {key}");
    }
    // the peak force of a 1 kg cart is the peak acceleration the cart figures give
    let a = v["peak_acceleration_m_s2"].as_f64().unwrap();
    assert!((peak - a).abs() <= 1e-3 * a, "{peak} {a}");
    // the positive work on a rigid 1 kg cart is the sum of its kinetic energy's rises, at
    // least the peak ½ v_max² (the move backs up first, so more)
    let vmax = v["peak_velocity_m_s"].as_f64().unwrap();
    assert!(work >= 0.5 * vmax * vmax * (1.0 - 1e-3), "{work} {vmax}");
}
