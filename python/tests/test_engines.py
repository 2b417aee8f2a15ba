"""Purpose: the engine plugins from Python are those the command line finds; one case runs on an
engine through the interface and the observer; an experiment run from Python gives the results
the bench writes, and the single-impact binding reproduces its measurement exactly."""
import numpy as np
import pytest

import whirlbench as wb


def cli_engine_names(cli):
    out = cli.run("engines").stdout
    return sorted(line.split()[0] for line in out.splitlines()
                  if line and not line[0].isspace() and " version " in line)


def test_engines_are_the_cli_engines(cli):
    names = sorted(p["name"] for p in wb.engines())
    assert names == cli_engine_names(cli)
    assert "reference" in names
    ref = next(p for p in wb.engines() if p["name"] == "reference")
    assert ref["info"]["variants"][0]["exact_between_steps"] is True


def test_run_engine_observes_contacts_and_outcome():
    scene = wb.Scene.from_scaled(mu=0.2, eta=0.1, xi=0.1, omega_bar=2.0, kappa=1e4)
    scene.initial = wb.state_arriving_at_wall(scene, 0.5, 0.5, 0.05)
    r = wb.run_engine("reference", scene, duration=2.0, hold=0.5)
    assert r["health"]["issue"] == "none"
    c = r["contacts"]
    assert len(c) >= 1 and c.dtype.names[:2] == ("onset_time", "exit_time")
    # the first contact begins when the flight was built to reach the wall (0.05 s), to within
    # one step h = T/50 (the observer locates the onset inside the step)
    assert abs(c["onset_time"][0] - 0.05) <= r["time_step"]
    assert abs(c["u_minus"][0] - 0.5) < 1e-6  # onset speed from the exact free flight
    assert r["outcome"] in wb.OUTCOMES
    # the exact integrator from the same state decides the same outcome
    sim = wb.simulate(scene, tau_max=2.0 * scene.bending_frequency, rolling_hold=0.5 * 10.0)
    assert r["outcome"] == sim.outcome


def test_run_engine_bad_input():
    scene = wb.Scene()
    with pytest.raises(ValueError, match="engine"):
        wb.run_engine("no-such-engine", scene)
    with pytest.raises(ValueError, match="mapping"):
        wb.run_engine("reference", scene, mapping="nonsense")


def test_experiment_results_and_single_impact_agree(tmp_path):
    res = wb.run_experiment(["restitution"], engines=["reference"], quick=True, jobs=1,
                            sets=["restitution.eta=0.1", "restitution.phases=1",
                                  "restitution.h_over_T=0.02"], out=tmp_path / "run")
    assert res.exit_status in (0, 1)
    rec = res.select(experiment="restitution", engine="reference")
    assert len(rec) >= 1
    case = next(c for c in res.cases if c["id"] == rec[0]["id"])
    s = case["case"]["scene"]
    scene = wb.Scene(**{k: s[k] for k in s if k != "initial"})
    st = case["case"]["settings"]
    imp = wb.run_impact("reference", scene, case["case"]["params"]["u0"], 0.0, phase=0.5,
                        time_step=st["time_step"], mapping=st["mapping"], bore=st["bore"],
                        facets=st["facets"], solver_iterations=st["solver_iterations"],
                        variant=st["variant"], reference_rtol=st["reference_rtol"])
    # one phase, (0 + 1/2)/1: the experiment's X_mean is this very impact's u+/u-
    assert imp["observed"]
    assert imp["restitution"] == rec[0]["measured.X_mean"]
