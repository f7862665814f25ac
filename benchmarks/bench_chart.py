"""Throughput table for the reference chart: every Floquet path against the solve_ivp loop.

    python benchmarks/bench_chart.py [--points N] [--loop-points K] [--rk-points M]
                                     [--general-points G] [--rtol R] [--chunk C]

The reference chart: Koshlyakov's simplified circulation system (4.5) at 80 deg over
k = mu/mu0 in [0, 3] (mu0: 30 kn) and T in [60 s, 1200 s], uniformly random points. All paths
run in this process on the same machine; each ratio is against the per-point
``scipy.integrate.solve_ivp`` loop (DOP853 at the same rtol, atol = rtol * 1e-3) on the same
equations. Accuracy is max |dA| / max(|A|, 1) over Lyapunov's A1, A2 against a tight
reference (DOP853 at rtol 1e-13, atol 1e-16) on the loop's subsample. Rows:

* structured fast path: the model declares A(t) = A0 + sin(w t) B (one harmonic), the Taylor
  kernel takes the exact Fourier coefficients; A1, A2 included; in chunks, as a chart runs;
* general callable, auto: the same A(t) as an opaque callable; the engine probes its Fourier
  series (8 harmonics, off-grid checks) and takes the Taylor path;
* exact form (2.3), auto: A(t) with sqrt and quotients of the ship's velocity (not a
  trigonometric polynomial): resolved with up to 64 harmonics, then Taylor; its loop is
  timed on the same exact form;
* batched RK: the general Runge-Kutta engine (any callable, also non-smooth ones);
* chart driver: ``gyrodyn chart two-rotor`` per chunk with every output (multipliers, both
  verdicts, Krein signatures where needed) over speed 0..90 kn x T 60..1200 s.
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp

from gyrodyn.constants import EARTH, KNOT_M_S
from gyrodyn.errors import GyrodynWarning
from gyrodyn.models.two_rotor_gyrocompass import (
    HighLatitudeCompass,
    TwoRotorGyrocompass,
    two_rotor_system,
)
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.scenarios.ship import Maneuver
from gyrodyn.stability import monodromy
from gyrodyn.stability.floquet import LinearPeriodicSystem
from gyrodyn.stability.lyapunov import reciprocal_invariants
from gyrodyn.stability.solve import floquet_monodromy
from gyrodyn.sweep import Axis, Chart, evaluate_chunk

SPACE = TWO_ROTOR.space

LATITUDE = math.radians(80.0)
MU0 = 30 * KNOT_M_S / (EARTH.equatorial_speed_m_s * math.cos(LATITUDE))


def workload(n: int, seed: int = 1) -> HighLatitudeCompass:
    rng = np.random.default_rng(seed)
    mu = rng.uniform(0.0, 3.0, n) * MU0
    period = rng.uniform(60.0, 1200.0, n)
    return HighLatitudeCompass(
        LATITUDE, EARTH.rate_rad_s, EARTH.schuler_frequency_sq, 2.1e-5, mu, 2 * np.pi / period
    )


def subset(hl: HighLatitudeCompass, a: int, b: int) -> HighLatitudeCompass:
    return HighLatitudeCompass(
        hl.latitude_rad, hl.earth_rate_rad_s, hl.nu2, hl.p2, hl.mu[a:b], hl.omega_rad_s[a:b]
    )


def exact_system(hl: HighLatitudeCompass, a: int, b: int) -> LinearPeriodicSystem:
    """The exact form (2.3) on the same circulations (speed mu R u cos(phi), period 2 pi/w)."""
    speed = hl.mu[a:b] * EARTH.equatorial_speed_m_s * math.cos(LATITUDE)
    motion = Maneuver.circulation(LATITUDE, speed, 2 * np.pi / hl.omega_rad_s[a:b])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GyrodynWarning)
        return two_rotor_system(TwoRotorGyrocompass.koshlyakov1959(), motion, "exact")


def loop(systems, rtol: float, atol: float) -> np.ndarray:
    """One solve_ivp call per point: ``systems`` yields (A, T) of single points."""
    out = []
    for A, T in systems:
        sol = solve_ivp(
            lambda t, y, A=A: (A(t) @ y.reshape(4, 4)).ravel(),
            (0.0, T),
            np.eye(4).ravel(),
            method="DOP853",
            rtol=rtol,
            atol=atol,
        )
        out.append(sol.y[:, -1].reshape(4, 4))
    return np.array(out)


def simplified_points(hl: HighLatitudeCompass, k: int):
    for i in range(k):
        one = subset(hl, i, i + 1)
        yield (lambda t, one=one: one.matrix(t)[0]), float(one.period_s[0])


def exact_points(hl: HighLatitudeCompass, k: int):
    for i in range(k):
        one = exact_system(hl, i, i + 1)
        yield (lambda t, one=one: one.matrix(t)[0]), float(one.period_s[0])


def accuracy(M: np.ndarray, ref: np.ndarray) -> float:
    a1, a2 = reciprocal_invariants(M)
    r1, r2 = reciprocal_invariants(ref)
    scale = np.maximum(np.maximum(np.abs(r1), np.abs(r2)), 1.0)
    return float(np.max(np.maximum(np.abs(a1 - r1), np.abs(a2 - r2)) / scale))


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--loop-points", type=int, default=100)
    ap.add_argument("--rk-points", type=int, default=4000)
    ap.add_argument("--general-points", type=int, default=65536)
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--chunk", type=int, default=65536)
    args = ap.parse_args()
    hl, k, rtol = workload(args.points), args.loop_points, args.rtol

    # compile (cached on disk after the first run) outside the timings
    floquet_monodromy(subset(hl, 0, 8).system())
    floquet_monodromy(exact_system(hl, 0, 8))

    def structured():
        first = None
        for a in range(0, args.points, args.chunk):
            res = floquet_monodromy(subset(hl, a, a + args.chunk).system(), rtol=rtol)
            assert np.all(res.ok)
            reciprocal_invariants(res.matrix)
            first = res if first is None else first
        return first

    res, t_fast = timed(structured)
    g = min(args.general_points, args.points)
    gen = subset(hl, 0, g)
    opaque = LinearPeriodicSystem(gen.matrix, gen.period_s, 4)  # no declared structure
    res_gen, t_gen = timed(lambda: floquet_monodromy(opaque, rtol=rtol))
    ex = exact_system(hl, 0, g)
    res_ex, t_ex = timed(lambda: floquet_monodromy(ex, rtol=rtol))
    rk = subset(hl, 0, args.rk_points)
    res_rk, t_rk = timed(lambda: monodromy(rk.matrix, rk.period_s, rtol=rtol))

    n_side = max(int(math.sqrt(min(args.points, 262_144))), 2)
    chart = Chart(
        TWO_ROTOR,
        Axis.parse(f"speed=0kn:90kn:{n_side}", SPACE),
        Axis.parse(f"circulation-period=60s:1200s:{n_side}", SPACE),
        chunk_size=args.chunk,
    )
    evaluate_chunk(chart, 0, 8)

    def run_chart():
        for a, b in chart.chunks():
            evaluate_chunk(chart, a, b)

    _, t_chart = timed(run_chart)

    M_loop, t_loop = timed(lambda: loop(simplified_points(hl, k), rtol, rtol * 1e-3))
    ref = loop(simplified_points(hl, k), 1e-13, 1e-16)
    ke = max(k // 3, 5)
    M_loop_ex, t_loop_ex = timed(lambda: loop(exact_points(hl, ke), rtol, rtol * 1e-3))
    ref_ex = loop(exact_points(hl, ke), 1e-13, 1e-16)
    rate_loop, rate_loop_ex = k / t_loop, ke / t_loop_ex

    rows = [
        ("structured fast path (4.5)", args.points, t_fast, rate_loop,
         accuracy(res.matrix[:k], ref)),
        ("general callable, auto", g, t_gen, rate_loop, accuracy(res_gen.matrix[:k], ref)),
        ("exact form (2.3), auto", g, t_ex, rate_loop_ex, accuracy(res_ex.matrix[:ke], ref_ex)),
        ("batched RK (DOP 5(4))", args.rk_points, t_rk, rate_loop,
         accuracy(res_rk.matrix[:k], ref)),
        ("chart driver, all outputs", chart.n_points, t_chart, rate_loop, float("nan")),
        ("solve_ivp loop (4.5)", k, t_loop, rate_loop, accuracy(M_loop, ref)),
        ("solve_ivp loop (2.3)", ke, t_loop_ex, rate_loop_ex, accuracy(M_loop_ex, ref_ex)),
    ]  # fmt: skip
    print(f"reference chart (4.5) at 80 deg, k in [0, 3], T in [60, 1200] s, rtol {rtol:g}")
    print(f"{'method':28s} {'points':>9s} {'time/s':>8s} {'points/s':>11s} {'ratio':>8s} {'max dA':>9s}")  # fmt: skip
    for name, n, t, base, acc in rows:
        print(f"{name:28s} {n:9d} {t:8.3f} {n / t:11,.0f} {n / t / base:8.1f} {acc:9.1e}")
    print(f"10^6 points on the structured fast path: {1e6 * t_fast / args.points:.1f} s")
    print(f"10^6 points through the chart driver: {1e6 * t_chart / chart.n_points:.1f} s")


if __name__ == "__main__":
    main()
