"""The paper's Fig 4, the law of impact (eqs 7-10, corrected), from whirlbench's closed forms.

(a) normal velocity after impact u+ = X(eta) u- (eq 7) for several impact dampings eta;
(b) tangential velocity after impact v+ against v- (eqs 8-10): reverse slip, the sticking
plateau v+ = 1 of half-width q = mu (1 + X) u-, forward slip; for several u-.
Usage: fig4_impact_law.py [--out fig4.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import whirlbench as wb  # noqa: E402

import figure_output  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="fig4_impact_law.png")
    ap.add_argument("--mu", type=float, default=0.2)
    ap.add_argument("--eta", type=float, default=0.1)
    a = ap.parse_args()

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    u = np.linspace(0.0, 2.0, 201)
    for eta in (0.0, 0.05, 0.1, 0.3, 0.7):
        up, _, _ = wb.impact_law(a.mu, eta, u, 0.0)
        ax1.plot(u, up, label=f"eta = {eta:g} (X = {wb.restitution(eta):.3f})")
    ax1.set(xlabel="u-  (normal speed before, / r|omega|)",
            ylabel="u+  (after)", title="(a) normal velocity, eq 7")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)

    v = np.linspace(-2.0, 4.0, 601)
    colors = {wb.REVERSE_SLIP: "tab:blue", wb.STICK: "tab:green", wb.FORWARD_SLIP: "tab:red"}
    for k, um in enumerate((0.5, 1.0, 2.0, 4.0)):
        _, vp, reg = wb.impact_law(a.mu, a.eta, um, v)
        ax2.plot(v, vp, color="0.3", lw=0.8)
        for code, c in colors.items():
            m = np.where(reg == code, vp, np.nan)
            ax2.plot(v, m, color=c, lw=2, label=wb.REGIMES[code] if k == 0 else None)
        ax2.annotate(f"u- = {um:g}", (v[-1], vp[-1]), fontsize=8, ha="right", va="bottom")
    ax2.plot(v, v, "k:", lw=0.8, label="v+ = v-")
    ax2.set(xlabel="v-  (tangential velocity before, / r|omega|)", ylabel="v+  (after)",
            title=f"(b) tangential velocity, eqs 8-10 (mu = {a.mu:g}, eta = {a.eta:g})")
    ax2.legend(fontsize=8, loc="upper left")
    ax2.grid(alpha=0.3)
    figure_output.save(fig, a.out, "Fig 4: law of impact (whirlbench closed forms)", dpi=110)


if __name__ == "__main__":
    main()
