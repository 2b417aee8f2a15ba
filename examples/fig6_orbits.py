"""The paper's Fig 6, the effect of the mechanical parameters on the orbit in the bore, from the
exact integrator of the full model (eqs 1-5) at contact stiffness kappa = 1e4.

Unless varied in its panel: mu = 0.2, eta = 0.005, omegaB/omega = 1.15, xi = 0.1 (the paper's),
with r/(R - r) = 5 (not given by the paper), so omega_bar = 5 / 1.15; start at the wall with
u0 = 0.5, v0 = 0.5 (the paper gives no initial condition). One panel per parameter:
(a) friction mu, (b) impact damping eta, (c) bending frequency omegaB/omega, (d) flexural damping xi.
Usage: fig6_orbits.py [--out fig6.png] [--tau-max 40]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import whirlbench as wb  # noqa: E402

import figure_output  # noqa: E402

RADIUS_RATIO = 5.0
BASE = dict(mu=0.2, eta=0.005, omegaB_over_omega=1.15, xi=0.1)
PANELS = [("mu", "(a) friction mu", (0.05, 0.2, 0.6)),
          ("eta", "(b) impact damping eta", (0.005, 0.1, 0.4)),
          ("omegaB_over_omega", "(c) bending frequency omegaB/omega", (0.8, 1.15, 3.0)),
          ("xi", "(d) flexural damping xi", (0.02, 0.1, 0.4))]


def params(p):
    return wb.Parameters(mu=p["mu"], eta=p["eta"], xi=p["xi"], kappa=1e4,
                         omega_bar=RADIUS_RATIO / p["omegaB_over_omega"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="fig6_orbits.png")
    ap.add_argument("--tau-max", type=float, default=40.0)
    a = ap.parse_args()

    fig, axes = plt.subplots(1, 4, figsize=(16, 4.4))
    wall = np.linspace(0, 2 * np.pi, 400)
    for ax, (key, title, values) in zip(axes, PANELS):
        ax.plot(np.cos(wall), np.sin(wall), "k", lw=1)
        for val in values:
            p = dict(BASE, **{key: val})
            r = wb.simulate(params(p), u0=0.5, v0=0.5, tau_max=a.tau_max, rolling_hold=5.0,
                            trajectory_interval=0.01)
            t = r.trajectory
            ax.plot(t["x"], t["y"], lw=0.8, label=f"{key} = {val:g}: {r.outcome}")
        ax.set_aspect("equal")
        ax.set(xlim=(-1.15, 1.15), ylim=(-1.15, 1.45), title=title,
               xlabel="x / (R - r)", ylabel="y / (R - r)")
        ax.legend(fontsize=7, loc="upper center")
    figure_output.save(fig, a.out, "Fig 6: orbits in the bore (exact integrator, kappa = 1e4; "
                       "base mu = 0.2, eta = 0.005, omegaB/omega = 1.15, xi = 0.1)")


if __name__ == "__main__":
    main()
