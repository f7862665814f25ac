"""Throughput table for the reference chart: Taylor fast path, batched RK, solve_ivp loop.

    python benchmarks/bench_chart.py [--points N] [--loop-points K] [--rk-points M] [--rtol R]
                                     [--chunk C]

The reference chart (issue 5): Koshlyakov's simplified circulation system (4.5) at 80 deg over
k = mu/mu0 in [0, 3] (mu0: 30 kn) and T in [60 s, 1200 s], uniformly random points. All three
methods run in this process on the same machine; the ratios are against the per-point
``scipy.integrate.solve_ivp`` loop (DOP853 at the same rtol, atol = rtol * 1e-3). Accuracy is
max |dA| / max(|A|, 1) over A1, A2 against a tight reference (DOP853 at rtol 1e-13, atol 1e-16)
on the loop's subsample.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from gyrodyn.constants import EARTH, KNOT_M_S
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass
from gyrodyn.stability import monodromy
from gyrodyn.stability.lyapunov import reciprocal_invariants
from gyrodyn.stability.taylor import TrigPolynomialSystem, monodromy_trig

LATITUDE = math.radians(80.0)


def workload(n: int, seed: int = 1) -> HighLatitudeCompass:
    rng = np.random.default_rng(seed)
    mu0 = 30 * KNOT_M_S / (EARTH.equatorial_speed_m_s * math.cos(LATITUDE))
    mu = rng.uniform(0.0, 3.0, n) * mu0
    period = rng.uniform(60.0, 1200.0, n)
    return HighLatitudeCompass(
        LATITUDE, EARTH.rate_rad_s, EARTH.schuler_frequency_sq, 2.1e-5, mu, 2 * np.pi / period
    )


def subset(hl: HighLatitudeCompass, k: int) -> HighLatitudeCompass:
    return HighLatitudeCompass(
        hl.latitude_rad, hl.earth_rate_rad_s, hl.nu2, hl.p2, hl.mu[:k], hl.omega_rad_s[:k]
    )


def loop(hl: HighLatitudeCompass, rtol: float, atol: float) -> np.ndarray:
    out = []
    for i in range(np.size(hl.mu)):
        one = HighLatitudeCompass(
            hl.latitude_rad, hl.earth_rate_rad_s, hl.nu2, hl.p2, hl.mu[i], hl.omega_rad_s[i]
        )
        sol = solve_ivp(
            lambda t, y, one=one: (one.matrix(t) @ y.reshape(4, 4)).ravel(),
            (0.0, float(one.period_s)),
            np.eye(4).ravel(),
            method="DOP853",
            rtol=rtol,
            atol=atol,
        )
        out.append(sol.y[:, -1].reshape(4, 4))
    return np.array(out)


def accuracy(M: np.ndarray, ref: np.ndarray) -> float:
    a1, a2 = reciprocal_invariants(M)
    r1, r2 = reciprocal_invariants(ref)
    scale = np.maximum(np.maximum(np.abs(r1), np.abs(r2)), 1.0)
    return float(np.max(np.maximum(np.abs(a1 - r1), np.abs(a2 - r2)) / scale))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=200_000)
    ap.add_argument("--loop-points", type=int, default=100)
    ap.add_argument("--rk-points", type=int, default=4000)
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--chunk", type=int, default=65536)
    args = ap.parse_args()
    hl = workload(args.points)

    warm = subset(hl, 8)  # compile (cached on disk after the first run) outside the timing
    monodromy_trig(TrigPolynomialSystem.from_function(warm.matrix, warm.period_s, max_harmonics=8))

    # in chunks, as the chart driver runs it: memory is bounded by the chunk, not the chart
    t0 = time.perf_counter()
    first = None
    for a in range(0, args.points, args.chunk):
        part = HighLatitudeCompass(
            hl.latitude_rad, hl.earth_rate_rad_s, hl.nu2, hl.p2,
            hl.mu[a : a + args.chunk], hl.omega_rad_s[a : a + args.chunk],
        )  # fmt: skip
        trig = TrigPolynomialSystem.from_function(part.matrix, part.period_s, max_harmonics=8)
        res = monodromy_trig(trig, rtol=args.rtol)
        assert np.all(res.ok)
        first = res if first is None else first
    t_taylor = time.perf_counter() - t0
    res = first

    rk = subset(hl, args.rk_points)
    t0 = time.perf_counter()
    res_rk = monodromy(rk.matrix, rk.period_s, rtol=args.rtol)
    t_rk = time.perf_counter() - t0

    lp = subset(hl, args.loop_points)
    t0 = time.perf_counter()
    M_loop = loop(lp, args.rtol, args.rtol * 1e-3)
    t_loop = time.perf_counter() - t0
    ref = loop(lp, 1e-13, 1e-16)

    k = args.loop_points
    rows = [
        ("taylor fast path (numba)", args.points, t_taylor, accuracy(res.matrix[:k], ref)),
        ("batched RK (DOP 5(4))", args.rk_points, t_rk, accuracy(res_rk.matrix[:k], ref)),
        ("solve_ivp loop (DOP853)", k, t_loop, accuracy(M_loop, ref)),
    ]
    rate_loop = k / t_loop
    print(f"reference chart (4.5) at 80 deg, k in [0, 3], T in [60, 1200] s, rtol {args.rtol:g}")
    print(
        f"{'method':28s} {'points':>9s} {'time/s':>8s} {'points/s':>11s} {'ratio':>8s} {'max dA':>9s}"
    )
    for name, n, t, acc in rows:
        print(f"{name:28s} {n:9d} {t:8.3f} {n / t:11,.0f} {n / t / rate_loop:8.1f} {acc:9.1e}")
    print(f"10^6 points at the fast path's rate: {1e6 * t_taylor / args.points:.1f} s")


if __name__ == "__main__":
    main()
