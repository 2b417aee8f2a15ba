"""Speed of the Python bindings (a timing script, not a test): the impact law over 1e6 points, the
exact flight map over 1e5 points, each against a pure-Python/numpy loop over the same points, and
a batch simulate of 400 starts at kappa = 1e4 on one thread and on every core.

Usage: PYTHONPATH=build/release/python /usr/bin/python3 python/benchmarks/bench_python.py [--quick]
Times are medians of repeated runs (wall clock); the machine's load average is printed beside
them, since a busy machine slows everything (compare the ratios, which come from the same run).
"""
import argparse
import math
import os
import statistics
import threading
import time

import numpy as np

import whirlbench as wb


def median_time(fn, repeat, cpu=False):
    ts, cs = [], []
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
        cs.append(time.process_time() - c0)
    return (statistics.median(ts), statistics.median(cs)) if cpu else statistics.median(ts)


def thread_cpu_split(fn):
    """Runs fn in a thread and samples every thread's user CPU time (s) from /proc while it runs:
    how the work was shared between the worker threads, whatever the machine's load."""
    tick = os.sysconf("SC_CLK_TCK")

    def sample(into):
        for tid in os.listdir("/proc/self/task"):
            try:
                with open(f"/proc/self/task/{tid}/stat") as f:
                    into[tid] = int(f.read().rsplit(")", 1)[1].split()[11]) / tick
            except OSError:
                pass

    before, seen = {}, {}
    sample(before)
    t = threading.Thread(target=fn)
    t.start()
    while t.is_alive():
        sample(seen)
        time.sleep(0.02)
    t.join()
    used = [v - before.get(k, 0.0) for k, v in seen.items()]
    return sorted((u for u in used if u > 0.05), reverse=True)


def impact_law_numpy(mu, eta, u, v):
    """Eqs 7-10 written with numpy (the branch-free eq 7), for the speed comparison only."""
    phi = np.arctan2(2 * eta * np.sqrt(1 - eta * eta), 2 * eta * eta - 1)
    X = np.exp(-eta * phi / np.sqrt(1 - eta * eta))
    q = mu * (1 + X) * u
    vp = np.where(v < 1 - q, v + q, np.where(v > 1 + q, v - q, 1.0))
    return X * u, vp


def impact_law_python(mu, eta, u, v):
    out = []
    for ui, vi in zip(u, v):
        phi = math.atan2(2 * eta * math.sqrt(1 - eta * eta), 2 * eta * eta - 1)
        X = math.exp(-eta * phi / math.sqrt(1 - eta * eta))
        q = mu * (1 + X) * ui
        out.append((X * ui, vi + q if vi < 1 - q else (vi - q if vi > 1 + q else 1.0)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats and starts")
    a = ap.parse_args()
    rep = 3 if a.quick else 7
    rng = np.random.default_rng(1)
    print(f"load average (1, 5, 15 min): {os.getloadavg()}; cores: {os.cpu_count()}")

    n = 1_000_000
    u = rng.uniform(0.0, 2.0, n)
    v = rng.uniform(-2.0, 4.0, n)
    t_wb, c_wb = median_time(lambda: wb.impact_law(0.2, 0.1, u, v), rep, cpu=True)
    t_np = median_time(lambda: impact_law_numpy(0.2, 0.1, u, v), rep)
    m = 20_000
    t_py = median_time(lambda: impact_law_python(0.2, 0.1, u[:m], v[:m]), rep) * n / m
    print(f"impact_law, {n:.0e} points: whirlbench {t_wb * 1e3:.1f} ms "
          f"({t_wb / n * 1e9:.0f} ns/point, CPU {c_wb * 1e3:.1f} ms); numpy formula {t_np * 1e3:.1f} ms "
          f"(ratio {t_np / t_wb:.2f}); python loop {t_py * 1e3:.0f} ms (ratio {t_py / t_wb:.0f})")

    n = 100_000
    xi, wbar = 0.1, 2.0
    u = rng.uniform(0.01, 1.0, n)
    v = rng.uniform(-1.0, 1.5, n)
    t_wb, c_wb = median_time(lambda: wb.flight_map(xi, wbar, u, v), rep, cpu=True)
    m = 5_000
    t_py = median_time(lambda: [wb.flight_map(xi, wbar, float(a_), float(b_))
                                for a_, b_ in zip(u[:m], v[:m])], rep) * n / m
    print(f"flight_map (exact), {n:.0e} points: whirlbench {t_wb * 1e3:.0f} ms "
          f"({t_wb / n * 1e6:.2f} us/point, CPU {c_wb * 1e3:.0f} ms); python loop of scalar calls {t_py * 1e3:.0f} ms "
          f"(ratio {t_py / t_wb:.1f})")

    starts = 100 if a.quick else 400
    # Fig 6's base case (eta = 0.005: ~50 contacts before rolling, a few ms each)
    P = dict(mu=0.2, eta=0.005, xi=0.1, omega_bar=5.0 / 1.15, kappa=1e4)
    u0 = rng.uniform(0.2, 1.0, starts)
    v0 = rng.uniform(-0.5, 1.5, starts)
    res = {}
    for threads in (1, 0):
        c0, t0 = time.process_time(), time.perf_counter()
        b = wb.simulate_batch(P, u0=u0, v0=v0, threads=threads)
        res[threads] = (time.perf_counter() - t0, time.process_time() - c0, b)
    (w1, c1, b1), (w2, c2, b2) = res[1], res[0]
    assert np.array_equal(b1["tau_end"], b2["tau_end"])  # same results on any thread count
    outcomes = {o: int((b2["outcome"] == o).sum()) for o in wb.OUTCOMES if (b2["outcome"] == o).any()}
    print(f"simulate_batch, {starts} starts, kappa 1e4: 1 thread {w1:.2f} s wall ({c1:.2f} s CPU); "
          f"{b2['threads']} threads {w2:.2f} s wall ({c2:.2f} s CPU); wall ratio {w2 / w1:.2f}; "
          f"outcomes {outcomes}")
    split = thread_cpu_split(lambda: wb.simulate_batch(P, u0=u0, v0=v0, threads=0))
    print(f"simulate_batch on every core: CPU seconds per busy thread {[round(x, 2) for x in split]}")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
