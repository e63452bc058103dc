"""sta.identify: a synthetic noisy swing recovered within its interval; bad input refused."""


def test_identify_recovers_a_swing_within_its_interval():
    # a free swing of the exact model, integrated here (midpoint rule), with Gaussian noise
    import numpy as np

    import sta

    g, l = sta.STANDARD_GRAVITY, 2.0
    rate, sub = 100.0, 100
    h = 1.0 / rate / sub
    th, om = np.radians(30.0), 0.0
    t, y = [], []
    for i in range(2001):
        t.append(i / rate)
        y.append(th)
        for _ in range(sub):
            k = (om, -g / l * np.sin(th))
            m = (om + 0.5 * h * k[1], -g / l * np.sin(th + 0.5 * h * k[0]))
            th, om = th + h * m[0], om + h * m[1]
    rng = np.random.default_rng(3)
    noisy = np.array(y) + rng.normal(0.0, 1e-3, len(y))
    r = sta.identify(t, theta=[noisy.tolist()])
    est = r["length_m"][0]
    assert abs(est["value"] - l) <= 3.29 * est["std"]
    assert est["hi"] - est["lo"] < 0.01 * l
    assert r["plant_file"]["format"] == "sta-plant"
    assert r["plant_file"]["plant"]["system"] == "hanging"
    try:
        sta.identify(t[:5], theta=[y[:5]])
    except ValueError as e:
        assert "20" in str(e)
    else:
        raise AssertionError("a short trace must be refused")
