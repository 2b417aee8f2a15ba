"""Purpose: the closed forms from Python equal the command line's JSON on the same inputs, bit for
bit; numpy broadcasting; bad elements raise InvalidParameter naming their index."""
import math

import numpy as np
import pytest

import whirlbench as wb
from conftest import nan_if_none, same_bits


def grid_inputs(lines, *keys):
    return [np.array([l["input"][k] for l in lines]) for k in keys]


def test_restitution_and_duration_match_cli(cli):
    lines = cli.lines("reference", "restitution", "--grid", "eta=0:0.99:23")
    (eta,) = grid_inputs(lines, "eta")
    X = wb.restitution(eta)
    tau = wb.contact_duration(eta)
    assert X.shape == eta.shape and X.dtype == np.float64
    for i, l in enumerate(lines):
        assert same_bits(X[i], l["restitution"]), (eta[i], X[i], l["restitution"])
        assert same_bits(tau[i], l["contact_duration"])


def test_impact_law_matches_cli(cli):
    lines = cli.lines("reference", "impact", "--grid", "mu=0,0.05,0.3,1.5", "--grid",
                      "eta=0,0.1,0.7,0.95", "--grid", "u=0:2:5", "--grid", "v=-2:3:11")
    mu, eta, u, v = grid_inputs(lines, "mu", "eta", "u", "v")
    up, vp, regime = wb.impact_law(mu, eta, u, v)
    assert regime.dtype == np.int8
    for i, l in enumerate(lines):
        assert same_bits(up[i], l["u_plus"]) and same_bits(vp[i], l["v_plus"]), l
        assert wb.REGIMES[regime[i]] == l["regime"], l
    # every regime occurs on this grid, so the codes are all checked
    assert set(regime.tolist()) == {wb.REVERSE_SLIP, wb.STICK, wb.FORWARD_SLIP}


@pytest.mark.parametrize("method", ["exact", "appendix-b"])
def test_flight_map_matches_cli(cli, method):
    lines = cli.lines("reference", "flight", "--method", method, "--grid", "xi=0,0.05,0.3",
                      "--grid", "omega-bar=0.5,2,6", "--grid", "u=0:1.5:4", "--grid", "v=-1:2:7")
    xi, wbar, u, v = grid_inputs(lines, "xi", "omega_bar", "u", "v")
    impact, tau, um, vm, dth = wb.flight_map(xi, wbar, u, v, method=method)
    assert impact.dtype == np.bool_
    for i, l in enumerate(lines):
        assert bool(impact[i]) == l["impact"], l
        for arr, key in ((tau, "tau"), (um, "u_minus"), (vm, "v_minus"), (dth, "dtheta")):
            assert same_bits(arr[i], nan_if_none(l[key])), (key, arr[i], l)
    assert impact.any() and not impact.all()  # both branches (impact, loss) are compared


def test_flight_map_printed_has_evaluable(cli):
    lines = cli.lines("reference", "flight", "--method", "appendix-b-printed", "--grid",
                      "xi=0.05,0.3", "--omega-bar", "2", "--grid", "u=0.1:1.5:4", "--grid",
                      "v=-1:1:5")
    xi, u, v = grid_inputs(lines, "xi", "u", "v")
    out = wb.flight_map(xi, 2.0, u, v, method="appendix-b-printed")
    assert len(out) == 6
    impact, tau, um, vm, dth, evaluable = out
    for i, l in enumerate(lines):
        assert bool(evaluable[i]) == l["evaluable"], l
        assert bool(impact[i]) == bool(l["impact"]), l
        assert same_bits(um[i], nan_if_none(l["u_minus"])), l


def test_precession_limit_and_threshold_match_cli(cli):
    lines = cli.lines("reference", "precession-limit", "--kappa", "1e4", "--grid",
                      "mu=0,0.05,0.2,1", "--grid", "xi=0,0.1,0.5")
    mu, xi = grid_inputs(lines, "mu", "xi")
    lim = wb.precession_limit(mu, xi)
    th = wb.rolling_threshold(mu, xi, 1e4)
    for i, l in enumerate(lines):
        want = math.inf if l["omega_bar_lim"] is None else l["omega_bar_lim"]
        assert same_bits(lim[i], want), l
        want = math.inf if l["omega_bar_threshold_kappa"] is None else l["omega_bar_threshold_kappa"]
        assert same_bits(th[i], want), l


def test_Omega_bar_matches_cli(cli):
    lines = cli.lines("reference", "precession-rate", "--mu", "0.2", "--xi", "0.1", "--grid",
                      "omega-bar=0.8,1.3,2,3", "--grid", "Omega0=-2,1.2,1.5,2.5,4",
                      "--grid", "tau=0:12:7")
    wbar, O0, tau = grid_inputs(lines, "omega_bar", "Omega0", "tau")
    Om = wb.Omega_bar(0.2, 0.1, wbar, O0, tau)
    for i, l in enumerate(lines):
        assert same_bits(Om[i], nan_if_none(l["Omega_bar"])), l
    assert np.isnan(Om).any() and np.isfinite(Om).any()
    ev = wb.precession_evolution(0.2, 0.1, 2.0, 1.2)
    cl = cli.json("reference", "precession-rate", "--mu", "0.2", "--xi", "0.1", "--omega-bar", "2",
                  "--Omega0", "1.2", "--tau", "0")
    assert ev["case"] == cl["case"] and ev["end"] == cl["end"]
    assert same_bits(ev["tau_end"], cl["tau_end"])
    assert [p["law"] for p in ev["phases"]] == [p["law"] for p in cl["phases"]]


def test_broadcasting_as_numpy():
    mu = np.array([[0.1], [0.3], [0.6]])        # (3, 1)
    v = np.linspace(-1.0, 3.0, 4)               # (4,)
    up, vp, reg = wb.impact_law(mu, 0.2, 0.8, v)
    assert up.shape == vp.shape == reg.shape == np.broadcast_shapes(mu.shape, v.shape)
    for i in range(3):
        for j in range(4):
            s = wb.impact_law(float(mu[i, 0]), 0.2, 0.8, float(v[j]))
            assert (up[i, j], vp[i, j], reg[i, j]) == s
    # a non-contiguous view and integer input are converted, not misread
    eta = np.linspace(0, 0.9, 10)[::3]
    assert np.array_equal(wb.restitution(eta), np.array([wb.restitution(e) for e in eta]))
    assert wb.restitution(0) == 1.0
    assert isinstance(wb.restitution(0.1), np.float64)
    assert wb.restitution(np.zeros((0, 3))).shape == (0, 3)
    with pytest.raises(ValueError, match="broadcast"):
        wb.impact_law(np.zeros(3), 0.1, np.zeros(4), 0.0)


def test_bad_element_names_index_value_range():
    eta = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 1.5]])
    with pytest.raises(wb.InvalidParameter) as e:
        wb.restitution(eta)
    assert isinstance(e.value, ValueError)
    assert e.value.index == "(1, 2)"
    assert e.value.parameter == "eta" and e.value.value == "1.5"
    assert str(e.value) == "at index (1, 2): parameter 'eta' = 1.5 is invalid: valid range [0, 1)"
    with pytest.raises(wb.InvalidParameter, match=r"at index \(3,\): parameter 'u_minus' = nan"):
        wb.impact_law(0.2, 0.1, [0.1, 0.2, 0.3, np.nan], 0.0)
    with pytest.raises(wb.InvalidParameter, match=r"index \(1,\).*'tau' = -1"):
        wb.Omega_bar(0.2, 0.1, 2.0, 1.5, [0.0, -1.0])
    with pytest.raises(wb.InvalidParameter, match="omega_bar"):
        wb.flight_map(0.1, [1.0, 0.0], 0.5, 0.5)
    with pytest.raises(wb.InvalidParameter, match="method"):
        wb.flight_map(0.1, 1.0, 0.5, 0.5, method="rk4")


def test_large_calls_split_over_threads_give_the_same_values():
    # 2^15 points per thread or more are split over the cores: the result must not depend on it
    rng = np.random.default_rng(3)
    n = 200_000
    mu, u, v = rng.uniform(0, 1, n), rng.uniform(0, 2, n), rng.uniform(-2, 4, n)
    eta = np.where(rng.uniform(size=n) < 0.5, 0.1, 0.3)  # eta changes often and repeats often
    up, vp, reg = wb.impact_law(mu, eta, u, v)
    for i in rng.integers(0, n, 300):
        assert (up[i], vp[i], reg[i]) == wb.impact_law(mu[i], eta[i], u[i], v[i]), i
    X = wb.restitution(eta)
    assert np.array_equal(X, np.where(eta == 0.1, wb.restitution(0.1), wb.restitution(0.3)))
    bad = u.copy()
    bad[[150_000, 70_000, 190_000]] = -1.0
    with pytest.raises(wb.InvalidParameter, match=r"at index \(70000,\)"):
        wb.impact_law(mu, eta, bad, v)  # the lowest bad index, whichever thread meets it
