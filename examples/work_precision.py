"""A work-precision plot of the engines from a bench run's results (the convergence experiment):
the error against the reference (errors.primary, |relative|) against the cost (wall seconds per
simulated second), one line per engine and contact mapping, one panel per measure.

Usage: work_precision.py RESULTS [--out work_precision.png]
RESULTS: a results.json or its folder, e.g. from
    whirlbench run convergence --quick --out out     (or whirlbench.run_experiment)
"""
import argparse
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import whirlbench as wb  # noqa: E402

import figure_output  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out", default="work_precision.png")
    a = ap.parse_args()
    res = wb.results.load(a.results)
    recs = [r for r in res.select(experiment="convergence")
            if r.get("error") is not None and r.get("timing.wall_s_per_simulated_s")]
    if not recs:
        raise SystemExit(f"{a.results}: no convergence cases with an error and a timing")
    measure = lambda r: r.get("params.measure") or r["label"].split()[0]  # noqa: E731
    measures = sorted({measure(r) for r in recs})
    fig, axes = plt.subplots(1, len(measures), figsize=(6 * len(measures), 4.5), squeeze=False)
    for ax, m in zip(axes[0], measures):
        lines = defaultdict(list)
        for r in recs:
            if measure(r) == m:
                key = f"{r['engine']}{':' + r['variant'] if r['variant'] else ''} " \
                      f"({r.get('settings.mapping', '')})"
                lines[key].append((r["timing.wall_s_per_simulated_s"], abs(r["error"]),
                                   r["settings.time_step"]))
        for key, pts in sorted(lines.items()):
            pts.sort(key=lambda p: -p[2])  # largest step first
            ax.loglog([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], "o-", label=key)
        ax.set(xlabel="cost: wall s per simulated s", ylabel="|error| vs reference (relative)",
               title=f"convergence: {m}")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    figure_output.save(fig, a.out,
                       f"Work-precision of the engines ({res.run.get('command', '')[:90]})",
                       fontsize=9)


if __name__ == "__main__":
    main()
