"""Plant kinds from Python: the flexure kind (registered in Rust by one line) through design,
simulate, sweep and track; the chain's rigid-link, damping and cart parameters; bad values are
ValueErrors."""

import math

import pytest

import sta


def flexure():
    return sta.plant("flexure", omega=125.0, zeta=0.02)


def test_the_registered_kinds_name_their_parameters():
    kinds = {name: params for name, _, params in sta.plant_kinds()}
    assert "chain" in kinds and "flexure" in kinds
    assert ("omega", "rad/s") == kinds["flexure"][0][:2]


def test_a_flexure_design_ends_at_rest_on_its_own_model():
    p = flexure()
    assert p.kind == "flexure" and p.params["omega"] == [125.0] and p.links == 0
    design = sta.design(plant=p, d=0.1, tf=0.05)
    assert design.d == 0.1 and design.duration == 0.05 and design.label == "poly7"
    r = sta.simulate(plant=p, d=0.1, tf=0.05)
    # a linear mode is its own exact model: the linear design leaves it at rest
    assert abs(r["theta_final_rad"]) < 1e-9
    assert r["params"]["kind"] == "flexure"
    s = sta.sweep(plant=p, d=0.1, tf_min=0.04, tf_max=0.06, points=3)
    assert len(s["points"]) == 3
    t = sta.track(plant=p, d=0.1, tf=0.05)
    assert isinstance(t, dict)


def test_bad_kinds_and_parameters_are_value_errors():
    with pytest.raises(ValueError, match="unknown plant kind"):
        sta.plant("nope")
    with pytest.raises(ValueError, match="wobble"):
        sta.plant("flexure", omega=1.0, wobble=2.0)
    with pytest.raises(ValueError, match="omega"):
        sta.plant("flexure", omega=-1.0)
    with pytest.raises(ValueError):
        sta.Chain([1.0], com=[0.5, 0.2])


def test_rods_and_chains_with_bodies_carry_their_parameters():
    # needs the rigid links of the core's Chain (with_bodies)
    r = sta.Rod(1.0, m=3.0)
    assert r.com == [0.5] and math.isclose(r.inertia[0], 0.25)
    c = sta.Chain([1.0, 0.5], [1.0, 2.0], com=[0.4, 0.25], inertia=[0.1, 0.02])
    assert c.com == [0.4, 0.25] and c.cart_mass is None
    assert "com=[0.4, 0.25]" in repr(c)
