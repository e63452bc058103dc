//! The optimal design through the one design function: it is at least as good as the exact
//! shooting design of the same move (whose input is a coarse spline in the same space), it ends
//! at rest on the simulator, and its errors carry the exit-code rule.

use sta_core::{Boundary, EndState};
use sta_design::report::MethodFigures;
use sta_design::{design, DesignChoice, DesignSpec, PlantSpec};
use sta_optim::Limits;
use sta_sim::{SimSettings, Simulator};

fn crane() -> PlantSpec {
    PlantSpec::chain(vec![2.0, 1.0], vec![1.0, 1.0]).hanging()
}

#[test]
fn the_optimum_beats_the_shooting_design_and_ends_at_rest() {
    let spec = DesignSpec::new(crane(), 1.0, 4.0);
    let shooting = design(&spec.clone().with_choice(DesignChoice::named("exact"))).unwrap();
    let optimal = design(&spec.clone().with_choice(DesignChoice::named("optimal"))).unwrap();
    let (fs, fo) = (shooting.figures(), optimal.figures());
    let (js, jo) = (fs.objective_value.unwrap(), fo.objective_value.unwrap());
    assert!(jo <= js, "optimal {jo} against shooting {js}");
    let MethodFigures::Optimal { optimal: report } = &fo.method else {
        panic!("not the optimal report")
    };
    assert!(report.refinements.len() >= 2 && report.max_defect < 1e-10);
    let plant = spec.plant.build().unwrap();
    let sim = Simulator::new(SimSettings::default().rtol(1e-12).atol(1e-14)).unwrap();
    let out = sim.simulate(optimal.motion(), &*plant).unwrap();
    for l in &out.links {
        assert!(l.theta_final.abs() < 1e-9 && l.theta_dot_final.abs() < 1e-9);
    }
}

#[test]
fn a_boundary_other_than_rest_is_designed_and_impossible_limits_exit_2() {
    let spec = DesignSpec::new(PlantSpec::pendulum(5.0).hanging(), 10.0, 8.0)
        .with_choice(DesignChoice::named("optimal:free"))
        .with_boundary(Boundary {
            start: EndState {
                theta: vec![5f64.to_radians()],
                omega: vec![-3f64.to_radians()],
                ..EndState::rest(0.0)
            },
            end: EndState::rest(10.0),
        });
    assert!(design(&spec).is_ok());
    let err = design(
        &DesignSpec::new(crane(), 1.0, 4.0)
            .with_choice(DesignChoice::named("optimal").limits(Limits::none().with_a_max(0.2))),
    )
    .unwrap_err();
    assert_eq!(err.exit_code(), 2, "{err}");
    let robust = design(
        &DesignSpec::new(crane(), 1.0, 4.0).with_choice(DesignChoice::named("optimal").robust()),
    );
    assert_eq!(robust.unwrap_err().exit_code(), 2);
}
