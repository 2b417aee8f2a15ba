"""whirlbench: the exact reference of the disk-in-bore whirl model and the engine bench, from numpy.

The functions are bindings over the C++ libraries (no second implementation). Conventions (SI in
a Scene; scaled lengths by R - r, time tau = omegaB t, velocities u, v by r |omega|) are those of
core/conventions.hpp; equation numbers are the paper's ("The Effect of Dynamical Parameters on
Precession in Rotary Drilling", J. Energy Resour. Technol. 2001), with its corrections.

Closed forms (numpy broadcasting, a bad element raises InvalidParameter, a ValueError):
    restitution, contact_duration, impact_law, flight_map, precession_limit, rolling_threshold,
    Omega_bar, precession_evolution
The impact map: impact_sequence; the exact integrator: simulate, simulate_batch
Engines: engines, run_engine, run_impact, state_arriving_at_wall; experiments: run_experiment
Results of a bench run: whirlbench.results.load
"""
from __future__ import annotations

from . import _core
from ._core import (
    InitialState,
    InvalidParameter,
    Parameters,
    Scene,
    Omega_bar,
    contact_duration,
    flight_map,
    impact_law,
    impact_sequence,
    precession_evolution,
    precession_limit,
    restitution,
    rolling_threshold,
    OUTCOMES,
    PHASES,
)
from .simulation import SimulationResult, simulate, simulate_batch
from .bench import engines, executable, run_engine, run_impact, run_experiment, state_arriving_at_wall
from . import results

REVERSE_SLIP, STICK, FORWARD_SLIP = 0, 1, 2
REGIMES = ("reverse_slip", "stick", "forward_slip")

__all__ = [
    "InitialState", "InvalidParameter", "Parameters", "Scene", "Omega_bar", "contact_duration",
    "flight_map", "impact_law", "impact_sequence", "precession_evolution", "precession_limit", "restitution",
    "rolling_threshold", "OUTCOMES", "PHASES", "REGIMES", "REVERSE_SLIP", "STICK", "FORWARD_SLIP",
    "SimulationResult", "simulate", "simulate_batch", "engines", "run_engine", "run_impact",
    "run_experiment", "state_arriving_at_wall", "executable", "results",
]
