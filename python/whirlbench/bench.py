"""The physics-engine plugins (engines/registry.hpp) and the bench's experiments from Python.

One run of an engine goes through the C++ interface and the engine-neutral observer in this
process (run_engine, run_impact). Experiments run through the ``whirlbench`` executable (its
runner spawns worker copies of itself), whose results.json is then loaded (run_experiment).
"""
from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

from . import _core
from . import results as _results


def _require_engines():
    if not _core.HAVE_ENGINES:
        raise RuntimeError("whirlbench was built without the engine interface")


def engines(*, all_plugins=False, rescan=False):
    """The engine plugins found (search path: WHIRLBENCH_ENGINE_PATH, the build tree, the install
    tree; see engines/registry.hpp).

    Returns a list of dicts: name, path, loaded, error (why it failed to load), info (version,
    precision, limitations, thread_safe, and variants: a list of dicts, the first the default, each
    with name, description, contact_law, coulomb_friction, exact_between_steps, engine_defaults,
    in_default_suite; None when not loaded). all_plugins=False lists the loaded engines only.
    """
    _require_engines()
    found = _core._plugins(rescan)
    return found if all_plugins else [p for p in found if p["loaded"]]


_SETTINGS_DOC = """
    Engine settings: time_step h (s; 0 means T/50 with T = pi sqrt(M/K)), mapping ("matched" or
    "textbook": how K and c reach the constraint solver), bore ("exact" analytic collider or
    "faceted"), facets (faceted bore), solver_iterations, variant (the engine's own, "" default),
    reference_rtol (the reference engine's tolerance)."""


def run_engine(engine, scene, *, duration=1.0, hold=0.0, flight_limit=0.0, stop_on_outcome=True,
               **settings):
    """Run one case on an engine: reset from the scene (SI, with its initial state), step with h
    and observe (engines/run.hpp, engines/observer.hpp) until the outcome is decided or
    `duration` s have passed.

    engine: a plugin name (see engines()); scene: a Scene. hold: s of continuous rolling contact
    that declares rolling_precession (0: never); flight_limit: s in flight after the last contact
    before loss_of_contact.
    Returns a dict: outcome, reason, health (issue, reason, time in s), contacts (structured
    array: onset_time, exit_time in s; u_minus, v_minus, u_plus, v_plus / (r |omega|);
    peak_penetration m; peak_normal_force N; time_sticking s; ended; onset_observed; samples),
    time_step, time_end (s), steps, sample_hash, in_contact, rolling, time_rolling (s), Omega_bar
    (theta_dot/omegaB over the last window of contact, or None), info, settings_used.
    """
    _require_engines()
    return _core._run_engine(engine, scene, duration=duration, hold=hold,
                             flight_limit=flight_limit, stop_on_outcome=stop_on_outcome,
                             **settings)


run_engine.__doc__ += _SETTINGS_DOC


def run_impact(engine, scene, u0, v0, *, phase=0.5, steps_before=3, **settings):
    """One impact on an engine (engines/scenarios.hpp run_impact): the exact free flight reaches
    the wall at (steps_before + phase) h with outward normal speed u0 r|omega| and tangential
    velocity v0 r|omega|; the engine's contacts within the impact are merged.

    Returns a dict: observed, contact (structured array of one row, as in run_engine), contacts
    (engine contacts merged), restitution (u+/u-), arrival_time (s), run (as run_engine's).
    """
    _require_engines()
    return _core._run_impact(engine, scene, u0=u0, v0=v0, phase=phase,
                             steps_before=steps_before, **settings)


run_impact.__doc__ += _SETTINGS_DOC


def state_arriving_at_wall(scene, u0, v0, arrival_time):
    """The InitialState (SI) whose exact free flight reaches the wall arrival_time s later with
    outward normal speed u0 r|omega| and tangential velocity v0 r|omega| (engines/scenarios.hpp)."""
    _require_engines()
    return _core.state_arriving_at_wall(scene, u0, v0, arrival_time)


def executable():
    """The ``whirlbench`` executable used for experiments: $WHIRLBENCH_EXECUTABLE, else the one
    this package was built with (build tree) or installed with."""
    env = os.environ.get("WHIRLBENCH_EXECUTABLE")
    if env:
        return env
    from . import _paths
    return _paths.EXECUTABLE


def run_experiment(experiments=(), *, engines=(), out=None, quick=False, jobs=0, sets=(),
                   cases=(), config=None, report=False, check=True):
    """Run bench experiments with ``whirlbench run`` and load its results.json.

    experiments: names (see ``whirlbench list``; empty: all); engines: "name", "name:variant",
    "name:*" or "all" (empty: every engine found); out: output folder (default: a temporary one,
    removed afterwards unless given); quick: the --quick grids; jobs: worker processes (0: cores);
    sets: "table.key=value" overrides; cases: case ids (--case); config: a TOML scenario file;
    report: also write report.html.
    Returns whirlbench.results.Results. check=True raises RuntimeError when the executable exits
    with 2 (bad input) or 3 (unhealthy run) or fails otherwise; 1 (a case failed its tolerance)
    is a finding and returns normally (Results.exit_status says which).
    """
    def run(folder):
        cmd = [executable(), "run", *experiments, "--out", str(folder), "--jobs", str(int(jobs))]
        if engines:
            cmd += ["--engines", ",".join(engines)]
        if quick:
            cmd.append("--quick")
        for s in sets:
            cmd += ["--set", s]
        for c in cases:
            cmd += ["--case", c]
        if config:
            cmd += ["--config", str(config)]
        if not report:
            cmd.append("--no-report")
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if check and proc.returncode not in (0, 1):
            raise RuntimeError(f"{' '.join(cmd)} exited with {proc.returncode}: "
                               f"{proc.stderr.strip()}")
        res = _results.load(Path(folder) / "results.json")
        res.exit_status = proc.returncode
        return res

    if out is not None:
        return run(out)
    with tempfile.TemporaryDirectory(prefix="whirlbench-") as tmp:
        return run(tmp)
