"""Throughput of the batched monodromy engine against a per-point SciPy loop (same process).

    python benchmarks/bench_monodromy.py [--points N] [--baseline-points K]

Prints monodromies per second for both and their ratio. The workload is Koshlyakov's
simplified system (4.5) over a grid of ship speeds and circulation periods at 80 deg, at
rtol = 1e-10 (SciPy: DOP853, rtol = 1e-10, atol = 1e-13).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from bench_chart import loop, simplified_points  # same directory: run as a script
from gyrodyn.constants import EARTH
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass
from gyrodyn.stability import monodromy


def workload(n: int) -> HighLatitudeCompass:
    rng = np.random.default_rng(1)
    mu = rng.uniform(0.05, 0.25, n)
    period = rng.uniform(120.0, 600.0, n)
    return HighLatitudeCompass(
        math.radians(80.0),
        EARTH.rate_rad_s,
        EARTH.schuler_frequency_sq,
        2.1e-5,
        mu,
        2 * np.pi / period,
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=4000)
    ap.add_argument("--baseline-points", type=int, default=40)
    args = ap.parse_args()

    hl = workload(args.points)
    t0 = time.perf_counter()
    res = monodromy(hl.matrix, hl.period_s, rtol=1e-10)
    t_batch = time.perf_counter() - t0
    assert np.all(res.ok)

    k = args.baseline_points
    t0 = time.perf_counter()
    ref = loop(simplified_points(hl, k), 1e-10, 1e-13)  # the per-point loop of bench_chart
    t_loop = time.perf_counter() - t0
    err = np.max(np.abs(np.array(ref) - res.matrix[:k])) / np.max(np.abs(res.matrix[:k]))

    rate_batch, rate_loop = args.points / t_batch, k / t_loop
    print(
        f"batched engine : {args.points} monodromies in {t_batch:.3f} s = {rate_batch:,.0f} /s ({res.steps} steps)"
    )
    print(f"scipy loop     : {k} monodromies in {t_loop:.3f} s = {rate_loop:,.0f} /s")
    print(f"max rel. difference on the common points: {err:.1e}")
    print(f"ratio (batched / loop): {rate_batch / rate_loop:.1f}")


if __name__ == "__main__":
    main()
