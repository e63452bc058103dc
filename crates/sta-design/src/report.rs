//! The JSON reports every front end prints: a design (`sta design --format json`), a
//! simulation (`sta simulate --format json`) and the `params` of a tracked move (`sta track`;
//! its figures are `sta_track`'s), built in one place so that the command line and
//! the Python package give the same keys (`README.md`, "JSON output").
//!
//! Numbers that are not finite become `null`. A chain's per-link figures are under `links`
//! (cart outward); the top-level `theta_final_rad`, `theta_dot_final_rad_s` are link 1's and
//! `max_abs_theta_deg` is the largest over every link.

use serde_json::{json, Map, Value};
use sta_core::{CartFigures, CartMotion, Plant};
use sta_sim::{FictitiousAngle, LinearOutcome, LinkOutcome, Outcome, SimSettings};

use crate::choice::DesignSpec;
use crate::designed::Designed;
use crate::error::DesignError;
use crate::plant::PlantSpec;

/// A number as JSON: itself when finite, `null` otherwise.
pub fn finite_or_null(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Θ as JSON (degrees): a number, or `null` when undefined or out of range.
pub fn angle_json(f: Option<FictitiousAngle>) -> Value {
    match f.and_then(|f| f.degrees()) {
        Some(d) => finite_or_null(d),
        None => Value::Null,
    }
}

/// The cart figures as the keys `cart_final_m`, `cart_final_velocity_m_s`,
/// `peak_velocity_m_s`, `peak_acceleration_m_s2`, `peak_jerk_m_s3`, `cart_min_m`, `cart_max_m`.
pub fn cart_json(f: &CartFigures) -> Value {
    json!({
        "cart_final_m": finite_or_null(f.final_position),
        "cart_final_velocity_m_s": finite_or_null(f.final_velocity),
        "peak_velocity_m_s": finite_or_null(f.peak_velocity),
        "peak_acceleration_m_s2": finite_or_null(f.peak_acceleration),
        "peak_jerk_m_s3": finite_or_null(f.peak_jerk),
        "cart_min_m": finite_or_null(f.min_position),
        "cart_max_m": finite_or_null(f.max_position),
    })
}

/// The cart figures of `motion`, or a numerical error (exit 4) when one cannot be computed in
/// double precision: a figure that overflows is an error, never a null in a report.
pub fn measured(motion: &dyn CartMotion) -> Result<CartFigures, DesignError> {
    let f = CartFigures::measure(motion, CartFigures::DEFAULT_POINTS);
    let all = [
        ("peak velocity", f.peak_velocity),
        ("peak acceleration", f.peak_acceleration),
        ("peak jerk", f.peak_jerk),
        ("lowest cart position", f.min_position),
        ("highest cart position", f.max_position),
        ("final cart position", f.final_position),
        ("final cart velocity", f.final_velocity),
    ];
    match all.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => Err(DesignError::Core(sta_core::CoreError::Numerical(format!(
            "the {name} of the cart cannot be computed in double precision ({v:e})"
        )))),
        None => Ok(f),
    }
}

/// A per-link list as JSON: a number for one link, a list for a chain.
pub fn per_link(v: &[f64]) -> Value {
    match v {
        [x] => json!(x),
        _ => json!(v),
    }
}

/// The `params` entries of a design description: `l` (m; a number for a single pendulum, a
/// list for a chain), `m` (kg, chains only), `g`, `system`, `d`, `tf`, `ansatz` (the name
/// used, the plant's default when none was given), `objective`, `limits`, `robust`.
pub fn design_params(spec: &DesignSpec) -> Value {
    let p = &spec.plant;
    let mut v = json!({
        "d": spec.d,
        "tf": spec.tf,
        "ansatz": spec.choice.ansatz_for(p),
        "objective": spec.choice.objective.map(|o| o.as_str()),
        "limits": spec.choice.limits,
        "robust": spec.choice.robust,
    });
    if let Some(o) = v.as_object_mut() {
        o.extend(p.parameters(""));
    }
    v
}

/// The plant's modes, slowest first: `[{"omega_rad_s": ω}, …]`.
pub fn modes_json(plant: &dyn Plant) -> Value {
    Value::Array(
        plant
            .flat()
            .modes
            .iter()
            .map(|m| json!({"omega_rad_s": m.omega()}))
            .collect(),
    )
}

fn extend(v: &mut Value, other: Value) {
    if let (Some(o), Value::Object(extra)) = (v.as_object_mut(), other) {
        o.extend(extra);
    }
}

/// The report of `sta design --format json`: [`Designed::json`] (coefficients, conditions,
/// the optimiser's or exact design's figures), the cart figures ([`cart_json`]) and `params`.
pub fn design_report(designed: &Designed, figures: &CartFigures, params: Value) -> Value {
    let mut v = designed.json();
    extend(&mut v, cart_json(figures));
    if let Some(o) = v.as_object_mut() {
        o.insert("label".into(), json!(designed.name()));
        o.insert(
            "links".into(),
            json!(designed.motion().plant().coordinates()),
        );
        o.insert("params".into(), params);
    }
    v
}

fn link_json(l: &LinkOutcome) -> Value {
    json!({
        "theta_final_rad": finite_or_null(l.theta_final),
        "theta_dot_final_rad_s": finite_or_null(l.theta_dot_final),
        "max_abs_theta_deg": finite_or_null(l.max_abs_theta.to_degrees()),
    })
}

/// The report of `sta simulate --format json`: Θ (`fictitious_angle_deg`, `null` when the plant
/// fell or Θ is out of range, then `excitation_out_of_range`), the final state of link 1
/// (`theta_final_rad`, `theta_dot_final_rad_s`), `max_abs_theta_deg` over every link, `fell`,
/// `fell_at_s`, `excitation_energy_j_per_kg` (energy left per unit of total mass), `links`
/// (per link: `theta_final_rad`, `theta_dot_final_rad_s`, `max_abs_theta_deg`), the same for
/// the `linear` model, `modes` of the simulated `plant`, `integrator` (evaluations, steps,
/// `formulation`), `theta_error_estimate_deg` (`null` unless estimated; the tolerances' share of
/// the error, a lower bound: `sta_sim::Outcome::theta_error_estimate_deg`), the cart figures, and the
/// design's `conditions` (and Newton's figures for an exact design) when `designed` is given;
/// `params` last.
pub fn simulation_report(
    outcome: &Outcome,
    linear: &LinearOutcome,
    figures: &CartFigures,
    plant: &dyn Plant,
    designed: Option<&Designed>,
    params: Value,
) -> Value {
    let mut v = json!({
        "fictitious_angle_deg": angle_json(outcome.fictitious),
        "excitation_out_of_range": outcome.out_of_range(),
        "theta_final_rad": finite_or_null(outcome.theta_final),
        "theta_dot_final_rad_s": finite_or_null(outcome.theta_dot_final),
        "max_abs_theta_deg": finite_or_null(outcome.max_abs_theta.to_degrees()),
        "fell": outcome.fell(),
        "fell_at_s": outcome.fell_at.map_or(Value::Null, finite_or_null),
        "excitation_energy_j_per_kg": finite_or_null(outcome.excitation_energy),
        "links": outcome.links.iter().map(link_json).collect::<Vec<_>>(),
        "linear": {
            "theta_final_rad": finite_or_null(linear.theta_final),
            "theta_dot_final_rad_s": finite_or_null(linear.theta_dot_final),
            "fictitious_angle_deg": angle_json(linear.fictitious),
            "excitation_energy_j_per_kg": finite_or_null(linear.excitation_energy),
            "links": linear.links.iter().map(link_json).collect::<Vec<_>>(),
        },
        "modes": modes_json(plant),
        "integrator": {
            "evaluations": outcome.stats.evaluations,
            "accepted_steps": outcome.stats.accepted_steps,
            "rejected_steps": outcome.stats.rejected_steps,
            "formulation": outcome.formulation,
            "error_control": outcome.error_control,
        },
    });
    extend(&mut v, cart_json(figures));
    let o = v.as_object_mut().expect("an object");
    o.insert(
        "theta_error_estimate_deg".into(),
        outcome
            .theta_error_estimate_deg
            .map_or(Value::Null, finite_or_null),
    );
    if let Some(designed) = designed {
        // how the design was found: its condition residuals, and Newton's figures for an
        // exact design
        let d = designed.json();
        for key in [
            "conditions",
            "newton_iterations",
            "continuation_steps",
            "condition_number",
        ] {
            if !d[key].is_null() {
                o.insert(key.into(), d[key].clone());
            }
        }
    }
    o.insert("params".into(), params);
    v
}

/// Merges `extra`'s entries into the object `params` (simulator settings, the simulated
/// plant's parameters, …).
pub fn with_params(mut params: Value, extra: Map<String, Value>) -> Value {
    if let Some(o) = params.as_object_mut() {
        o.extend(extra);
    }
    params
}

/// The `params` entries of a simulation, for [`with_params`]: the simulated plant (`plant_l`,
/// a number for a single pendulum and a list for a chain; `plant_m`, chains only; `plant_g`),
/// the integrator's `method`, `rtol` and `atol`, `high_accuracy` (asked for), and
/// `deviation_formulation` (whether the deviation from the designed angle was integrated).
pub fn simulation_params(
    settings: &SimSettings,
    plant: &PlantSpec,
    high_accuracy: bool,
    deviation: bool,
) -> Map<String, Value> {
    let mut m = Map::new();
    m.extend(plant.parameters("plant_"));
    m.insert("method".into(), json!(settings.method.as_str()));
    m.insert("rtol".into(), json!(settings.rtol));
    m.insert("atol".into(), json!(settings.atol));
    m.insert("high_accuracy".into(), json!(high_accuracy));
    m.insert("deviation_formulation".into(), json!(deviation));
    m
}

/// The `params` of a tracked move (`sta track --format json`): the design's
/// ([`design_params`]) and the true plant's `plant_l` and `plant_m` (lists, one entry per link,
/// for a single pendulum too) and `plant_g`.
pub fn track_params(spec: &DesignSpec, truth: &PlantSpec) -> Value {
    let mut extra = Map::new();
    extra.insert("plant_l".into(), json!(truth.stored("l")));
    extra.insert(
        "plant_m".into(),
        json!(truth.values("m").unwrap_or_default()),
    );
    extra.insert("plant_g".into(), json!(truth.g));
    with_params(design_params(spec), extra)
}

/// Adds `length_sensitivity` to a [`simulation_report`]: for each entry (the relative error of
/// every length, the first link's length of that plant in m, the exact model's outcome on it)
/// an object with `length_error`, `plant_l`, `fictitious_angle_deg` (`null` when undefined or
/// out of range) and `fell`. Nothing is added for no entries.
pub fn add_length_sensitivity(report: &mut Value, entries: &[(f64, f64, Outcome)]) {
    if let (Some(o), false) = (report.as_object_mut(), entries.is_empty()) {
        let list = entries
            .iter()
            .map(|(e, l, out)| {
                json!({
                    "length_error": e,
                    "plant_l": l,
                    "fictitious_angle_deg": angle_json(out.fictitious),
                    "fell": out.fell(),
                })
            })
            .collect();
        o.insert("length_sensitivity".into(), Value::Array(list));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{design, DesignSpec, PlantSpec};
    use sta_sim::{SimSettings, Simulator};

    /// Runs `spec` and returns the simulation report.
    fn report(spec: &DesignSpec) -> Value {
        let d = design(spec).unwrap();
        let plant = spec.plant.build().unwrap();
        let sim = Simulator::new(SimSettings::default()).unwrap();
        let (o, l) = (
            sim.simulate(d.motion(), &*plant).unwrap(),
            sim.simulate_linear(d.motion(), &*plant).unwrap(),
        );
        let f = measured(d.motion()).unwrap();
        simulation_report(&o, &l, &f, &*plant, Some(&d), design_params(spec))
    }

    #[test]
    fn fig3_report_has_the_cli_keys() {
        let v = report(&DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0));
        let theta = v["fictitious_angle_deg"].as_f64().unwrap();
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
            "peak_acceleration_m_s2",
            "cart_final_m",
        ] {
            assert!(v.get(key).is_some(), "{key}");
        }
        assert_eq!(v["params"]["l"], json!(10.0));
        assert_eq!(v["params"]["ansatz"], json!("poly7"));
        assert!(v["params"].get("m").is_none());
        assert_eq!(v["links"].as_array().unwrap().len(), 1);
    }

    #[test]
    fn chain_report_has_every_link() {
        let crane = PlantSpec::chain(vec![1.0, 1.0], vec![]).hanging();
        let spec = DesignSpec::new(crane, 2.0, 3.0);
        let v = report(&spec);
        assert_eq!(v["links"].as_array().unwrap().len(), 2);
        assert_eq!(v["modes"].as_array().unwrap().len(), 2);
        assert_eq!(v["params"]["l"], json!([1.0, 1.0]));
        assert_eq!(v["params"]["m"], json!([1.0, 1.0]));
        let d = design(&spec).unwrap();
        let f = CartFigures::measure(d.motion(), CartFigures::DEFAULT_POINTS);
        let r = design_report(&d, &f, design_params(&spec));
        assert_eq!(r["links"], json!(2));
        assert!((r["cart_final_m"].as_f64().unwrap() - 2.0).abs() < 1e-12);
        assert!(d.motion().duration() == 3.0);
    }

    #[test]
    fn simulation_params_and_length_sensitivity() {
        let crane = PlantSpec::chain(vec![1.0, 1.0], vec![1.0, 2.0]).hanging();
        let settings = SimSettings::default();
        let p = simulation_params(&settings, &crane.scaled(1.05).unwrap(), true, false);
        assert_eq!(p["plant_l"], json!([1.05, 1.05]));
        assert_eq!(p["plant_m"], json!([1.0, 2.0]));
        assert_eq!(p["plant_g"], json!(crane.g));
        assert_eq!(p["method"], json!(settings.method.as_str()));
        assert_eq!(p["rtol"], json!(settings.rtol));
        assert_eq!(p["atol"], json!(settings.atol));
        assert_eq!(p["high_accuracy"], json!(true));
        assert_eq!(p["deviation_formulation"], json!(false));
        let one = simulation_params(&settings, &PlantSpec::pendulum(10.0), false, true);
        assert_eq!(one["plant_l"], json!(10.0));
        assert!(one.get("plant_m").is_none());

        let spec = DesignSpec::new(PlantSpec::pendulum(10.0), 2.0, 6.0);
        let mut v = report(&spec);
        add_length_sensitivity(&mut v, &[]);
        assert!(v.get("length_sensitivity").is_none());
        let d = design(&spec).unwrap();
        let sim = Simulator::new(SimSettings::default()).unwrap();
        let long = PlantSpec::pendulum(10.5);
        let o = sim.simulate(d.motion(), &*long.build().unwrap()).unwrap();
        add_length_sensitivity(&mut v, &[(0.05, 10.5, o.clone())]);
        let s = &v["length_sensitivity"][0];
        assert_eq!(
            (&s["length_error"], &s["plant_l"], &s["fell"]),
            (&json!(0.05), &json!(10.5), &json!(false))
        );
        assert_eq!(s["fictitious_angle_deg"], angle_json(o.fictitious));
    }
}
