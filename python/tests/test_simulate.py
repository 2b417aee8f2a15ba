"""Purpose: simulate() is the command line's `reference simulate`, bit for bit (outcome, events,
final state, trajectory); simulate_batch() gives each start what simulate() gives it, on all
cores."""
import csv

import numpy as np
import pytest

import whirlbench as wb
from conftest import nan_if_none, same_bits
from test_scene import scene_toml

P = dict(mu=0.2, eta=0.1, xi=0.1, omega_bar=2.0, kappa=1e4)
CLI_P = ["--mu", "0.2", "--eta", "0.1", "--xi", "0.1", "--omega-bar", "2", "--kappa", "1e4"]


def compare(res, out):
    assert res.outcome == out["outcome"] and res.reason == out["reason"]
    assert same_bits(res.tau_end, out["tau_end"])
    assert res.rhs_evaluations == out["rhs_evaluations"]
    assert res.final_phase == out["final_phase"]
    for k in ("x", "y", "vx", "vy"):
        assert same_bits(res.final_state[k], out["final_state"][k]), k
        assert same_bits(res.initial_state[k], out["initial_state"][k]), k
    assert len(res.contacts) == out["contacts"]
    events = out["contact_events"]
    assert len(events) == min(len(res.contacts), 1000)
    for row, ev in zip(res.contacts, events):
        for k in ("tau_onset", "tau_exit", "u_minus", "v_minus", "u_plus", "v_plus",
                  "peak_penetration", "peak_normal_force", "time_sticking"):
            assert same_bits(row[k], nan_if_none(ev[k])), (k, row[k], ev[k])
        assert row["stick_slip_transitions"] == ev["stick_slip_transitions"]
        assert bool(row["ended"]) == ev["ended"]


@pytest.mark.parametrize("start,cli_start", [
    (dict(u0=0.5, v0=0.5), ["--u0", "0.5", "--v0", "0.5"]),
    (dict(u0=0.3, v0=1.2), ["--u0", "0.3", "--v0", "1.2"]),
    (dict(Omega0=2.5), ["--Omega0", "2.5"]),
    (dict(rolling=True), ["--rolling"]),
])
def test_simulate_matches_cli(cli, start, cli_start):
    res = wb.simulate(P, **start, tau_max=60.0)
    out = cli.json("reference", "simulate", *CLI_P, *cli_start, "--tau-max", "60")
    compare(res, out)
    assert res.trajectory is None


def test_simulate_scene_initial_and_trajectory_match_cli(cli, tmp_path):
    vals = {k: getattr(wb.Scene(), k) for k in ["mass", "disk_radius", "bore_radius",
            "contact_stiffness", "contact_damping", "friction", "spin", "bending_frequency",
            "bending_damping"]}
    init = dict(rho=0.09, theta=0.3, rho_dot=0.5, theta_dot=20.0)  # reaches the wall, rolls
    f = tmp_path / "scene.toml"
    f.write_text(scene_toml(vals, init))
    scene = wb.Scene(**vals, initial=wb.InitialState(**init))
    traj_file = tmp_path / "traj.csv"
    out = cli.json("reference", "simulate", "--scene", f, "--tau-max", "30", "--trajectory",
                   traj_file, "--trajectory-interval", "0.01")
    res = wb.simulate(scene, tau_max=30.0, trajectory_interval=0.01)
    assert res.start == out["start"] == "scene_initial"
    assert len(res.contacts) > 0
    compare(res, out)
    with open(traj_file) as fh:
        rows = list(csv.DictReader(fh))
    t = res.trajectory
    assert len(rows) == len(t) > 100
    for row, s in zip(rows, t):
        for k in ("tau", "x", "y", "vx", "vy", "normal_force", "friction_force"):
            assert same_bits(s[k], float(row[k])), (k, s[k], row[k])
        assert wb.PHASES[s["phase"]] == row["phase"]


def test_simulate_accepts_scene_parameters_dict_alike():
    scene = wb.Scene.from_scaled(**P, radius_ratio=5.0)
    a = wb.simulate(scene, u0=0.5, v0=0.5, tau_max=20.0)
    b = wb.simulate(wb.Parameters(mu=scene.friction, eta=scene.contact_damping,
                                  xi=scene.bending_damping, omega_bar=scene.omega_bar,
                                  kappa=scene.kappa), u0=0.5, v0=0.5, tau_max=20.0)
    assert a.outcome == b.outcome and same_bits(a.tau_end, b.tau_end)
    assert len(a.contacts) == len(b.contacts) > 0
    for k in ("tau_onset", "u_plus", "v_plus"):
        assert np.array_equal(a.contacts[k], b.contacts[k])


def test_simulate_bad_input():
    with pytest.raises(ValueError, match="give a start"):
        wb.simulate(P)
    with pytest.raises(ValueError, match="one start"):
        wb.simulate(P, u0=0.5, v0=0.5, Omega0=2.0)
    with pytest.raises(wb.InvalidParameter, match="Omega_bar_0"):
        wb.simulate(P, Omega0=0.5)
    with pytest.raises(wb.InvalidParameter, match="'kappa' = -1"):
        wb.simulate(dict(P, kappa=-1.0), u0=0.5, v0=0.5)
    with pytest.raises(wb.InvalidParameter, match="rtol"):
        wb.simulate(P, u0=0.5, v0=0.5, rtol=-1.0)


def test_batch_equals_single_runs():
    u0 = np.array([0.2, 0.5, 0.9])
    v0 = np.array([[-0.5], [0.5], [1.5]])
    b = wb.simulate_batch(P, u0=u0, v0=v0, tau_max=40.0)
    assert b["outcome"].shape == (3, 3)
    for i in range(3):
        for j in range(3):
            r = wb.simulate(P, u0=float(u0[j]), v0=float(v0[i, 0]), tau_max=40.0)
            assert b["outcome"][i, j] == r.outcome
            assert same_bits(b["tau_end"][i, j], r.tau_end)
            assert b["contacts"][i, j] == len(r.contacts)
    one = wb.simulate_batch(P, u0=u0, v0=v0, tau_max=40.0, threads=1)
    assert np.array_equal(one["tau_end"], b["tau_end"])
    o = wb.simulate_batch(P, Omega0=[1.5, 2.5, -3.0], tau_max=40.0)
    for k, O in enumerate([1.5, 2.5, -3.0]):
        assert same_bits(o["tau_end"][k], wb.simulate(P, Omega0=O, tau_max=40.0).tau_end)


def test_batch_bad_start_names_index():
    with pytest.raises(wb.InvalidParameter, match=r"at index \(2,\): parameter 'u0' = -1"):
        wb.simulate_batch(P, u0=[0.5, 0.2, -1.0], v0=0.0)
    with pytest.raises(ValueError, match="not both"):
        wb.simulate_batch(P, u0=[0.5], v0=[0.1], Omega0=[2.0])


def test_help_is_useful():
    doc = wb.simulate.__doc__
    for needle in ("eqs 1-5", "eq 3", "u0", "Omega0", "r |omega|", "InvalidParameter", "contacts"):
        assert needle in doc, needle
    for f in (wb.restitution, wb.impact_law, wb.flight_map, wb.precession_limit, wb.Omega_bar):
        assert "eq" in f.__doc__ and "InvalidParameter" in f.__doc__, f.__name__


@pytest.mark.parametrize("args", [dict(mu=0.2, eta=0.005, xi=0.1, omega_bar=4.348, u0=0.5, v0=0.5),
                                  dict(mu=0.3, eta=0.1, xi=0.0, omega_bar=2.0, u0=0.8, v0=-0.3),
                                  dict(mu=0.05, eta=0.2, xi=0.3, omega_bar=0.8, u0=0.4, v0=0.2)])
def test_impact_sequence_matches_cli(cli, args):
    r = wb.impact_sequence(**args, keep_first=30)
    opts = [x for k, v in args.items() for x in (f"--{k.replace('_', '-')}", repr(v))]
    out = cli.json("reference", "sequence", *opts, "--keep-first", "30")
    assert r["outcome"] == out["outcome"] and r["impacts"] == out["impacts"]
    assert r["contact_reached"] == out["contact_reached"] and same_bits(r["tau"], out["tau"])
    assert len(r["first"]) == len(out["first"]) > 0
    for row, ev in zip(r["first"], out["first"]):
        for k in ("u_minus", "v_minus", "u_plus", "v_plus", "tau", "theta"):
            assert same_bits(row[k], ev[k]), (k, row[k], ev[k])
        assert wb.REGIMES[row["regime"]] == ev["regime"]
    assert same_bits(nan_if_none(r["Omega_bar_0"]), nan_if_none(out.get("Omega_bar_0")))
