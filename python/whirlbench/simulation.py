"""The exact event-driven integrator of the full model (paper eqs 1-5) at finite contact stiffness."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from . import _core


@dataclass
class SimulationResult:
    """The outcome of one run of the exact integrator (core/full_model.hpp); scaled units.

    outcome: "rolling_precession", "loss_of_contact", "grazing_orbit", "persistent_impacts" or
        "undecided" (whirlbench.OUTCOMES); reason: which rule decided it.
    tau_end: scaled time at the end (1/omegaB).
    start: "before_impact", "sliding_contact", "rolling" or "scene_initial".
    initial_state, final_state: dicts x, y (/(R - r)), vx, vy (/((R - r) omegaB)).
    final_phase: "flight", "slip" or "stick".
    contacts: structured array, one row per contact: tau_onset, tau_exit (1/omegaB), u_minus,
        v_minus (at onset), u_plus, v_plus (at exit; / (r |omega|)), peak_penetration (/(R - r)),
        peak_normal_force (/ (M omegaB^2 (R - r))), time_sticking, tau_first_stick (NaN: never
        stuck), stick_slip_transitions, ended (False: still going on; exit values NaN).
    trajectory: None unless trajectory_interval > 0; else a structured array tau, x, y, vx, vy,
        phase (int8 index into whirlbench.PHASES), normal_force, friction_force, slip.
    rhs_evaluations, steps: work of the contact phases; touches: grazing touches (no contact).
    """

    outcome: str
    reason: str
    tau_end: float
    start: str
    initial_state: dict
    final_state: dict
    final_phase: str
    contacts: np.ndarray
    trajectory: Optional[np.ndarray]
    rhs_evaluations: int
    steps: int
    touches: int = 0
    extra: dict = field(default_factory=dict)


def simulate(params, *, u0=None, v0=None, Omega0=None, rolling=False, rtol=1e-10, atol=1e-13,
             tau_max=2000.0, max_contacts=100000, rolling_hold=50.0, trajectory_interval=0.0):
    """Run the exact integrator of the full model (eqs 1-5) to its outcome.

    The disk centre obeys z'' + 2 xi z' + z = F_n n + F_t t (scaled: lengths by R - r, time
    tau = omegaB t), with the Kelvin-Voigt wall (eq 3), Coulomb friction sliding (eq 4) or truly
    sticking (eq 5); flights in closed form, contact phases by adaptive Runge-Kutta with located
    events. The same computation as ``whirlbench reference simulate``.

    params: a Scene (SI; its scaled groups mu, eta, xi, omega_bar, kappa are used, and its
        initial state when no start is given), a Parameters, or a dict of mu, eta, xi, omega_bar,
        kappa.
    Start (one of): u0, v0: at the wall moving outward with normal speed u0 > 0 and tangential
        velocity v0, both / (r |omega|) (the state just before a first impact); Omega0: sliding
        contact at the static penetration with orbital rate Omega_bar_0 (|Omega0| > 1, eq 16);
        rolling=True: rolling at Omega_bar = omega_bar; none: the Scene's initial state.
    rtol, atol: tolerances of the contact phases (scaled units); tau_max: time limit (1/omegaB);
        max_contacts: contact limit (both give "undecided"); rolling_hold: scaled time of
        sticking with a friction margin that declares rolling when no certificate does;
        trajectory_interval > 0: record the trajectory every so much scaled time.
    Returns a SimulationResult (outcome, reason, contacts as a structured array, trajectory).
    Bad input raises InvalidParameter (ValueError) naming the parameter, value and valid range.
    """
    d = _core._simulate(params, u0=u0, v0=v0, Omega0=Omega0, rolling=rolling, rtol=rtol,
                        atol=atol, tau_max=tau_max, max_contacts=max_contacts,
                        rolling_hold=rolling_hold, trajectory_interval=trajectory_interval)
    return SimulationResult(**d)


def simulate_batch(params, *, u0=None, v0=None, Omega0=None, rtol=1e-10, atol=1e-13,
                   tau_max=2000.0, max_contacts=100000, rolling_hold=50.0, threads=0):
    """Run simulate() from many starts at once, on all cores (threads=0) with the GIL released.

    params: as for simulate (one model for every start). Starts: u0 and v0 (array-like,
    broadcast together; before a first impact) or Omega0 (array-like; sliding contact).
    Each start gives exactly what simulate() gives for it (the runs are independent).
    Returns a dict of arrays of the broadcast shape: outcome (str, whirlbench.OUTCOMES),
    outcome_code (int8 index into OUTCOMES), tau_end (1/omegaB), contacts (number of contacts),
    rhs_evaluations; and threads, the number of threads used.
    A bad start raises InvalidParameter naming its index; nothing is run then.
    """
    d = _core._simulate_batch(params, u0=u0, v0=v0, Omega0=Omega0, rtol=rtol, atol=atol,
                              tau_max=tau_max, max_contacts=max_contacts,
                              rolling_hold=rolling_hold, threads=threads)
    d["outcome"] = np.asarray(_core.OUTCOMES)[np.asarray(d["outcome_code"])]
    return d
