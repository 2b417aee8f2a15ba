"""The paper's Fig 7, the evolution of the rate of precession Omega_bar(tau) in continuous contact
(eqs 22-24, corrected: time enters as mu beta tau), for each case of Section 4.

mu = 0.2, xi = 0.1, so omega_bar_lim = 1.618 (eq 20). Cases: (a) Omega_bar_0 = omega_bar
(rolling if omega_bar >= omega_bar_lim, else slip to loss); (b) Omega_bar_0 > omega_bar;
(c) omega_bar_lim < Omega_bar_0 < omega_bar, rising to rolling; (d) 1 < Omega_bar_0 <
omega_bar_lim, falling to loss of contact. Open circles: loss of contact; filled: rolling.
Usage: fig7_precession_rate.py [--out fig7.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import whirlbench as wb  # noqa: E402

import figure_output  # noqa: E402

MU, XI = 0.2, 0.1
CASES = [("(a) Omega_bar_0 = omega_bar", [(3.0, 3.0), (1.4, 1.4)]),
         ("(b) Omega_bar_0 > omega_bar", [(3.0, 4.5), (3.0, 6.0), (1.3, 3.0)]),
         ("(c) omega_bar_lim < Omega_bar_0 < omega_bar", [(3.0, 2.0), (3.0, 2.5), (4.0, 1.8)]),
         ("(d) 1 < Omega_bar_0 < omega_bar_lim", [(3.0, 1.5), (3.0, 1.2), (1.4, 1.3)])]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="fig7_precession_rate.png")
    a = ap.parse_args()
    lim = wb.precession_limit(MU, XI)
    tau = np.linspace(0.0, 25.0, 2001)
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.2), sharey=True)
    for ax, (title, runs) in zip(axes, CASES):
        for wbar, O0 in runs:
            Om = wb.Omega_bar(MU, XI, wbar, O0, tau)
            ev = wb.precession_evolution(MU, XI, wbar, O0)
            line, = ax.plot(tau, Om, label=f"omega_bar = {wbar:g}, Omega_bar_0 = {O0:g}: {ev['case']}")
            if np.isfinite(ev["tau_end"]) and ev["tau_end"] <= tau[-1]:
                end = wb.Omega_bar(MU, XI, wbar, O0, ev["tau_end"])
                filled = ev["end"] == "rolling"
                ax.plot(ev["tau_end"], end, "o", ms=7, color=line.get_color(),
                        mfc=line.get_color() if filled else "white")
        ax.axhline(lim, color="k", ls="--", lw=0.8)
        ax.axhline(1.0, color="0.5", ls=":", lw=0.8)
        ax.set(title=title, xlabel="tau = omegaB t")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("Omega_bar = theta' / omegaB")
    axes[0].annotate(f"omega_bar_lim = {lim:.3f} (eq 20)", (tau[-1], lim), ha="right",
                     va="bottom", fontsize=8)
    figure_output.save(fig, a.out, f"Fig 7: rate of precession (eqs 22-24 corrected), "
                       f"mu = {MU:g}, xi = {XI:g}; o loss of contact, ● rolling")


if __name__ == "__main__":
    main()
