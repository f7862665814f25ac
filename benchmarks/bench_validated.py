"""Widths and times of the validated (ball-arithmetic) enclosures, against float baselines.

    python benchmarks/bench_validated.py [--repeat N]

For Koshlyakov's (4.5) at the paper's point (80 deg, 30 kn, 4 min; the printed p^2, Omega0^2,
nu^2 of sect. 4) it prints the monodromy enclosure's largest entry diameter and its time at
53 and 128 bits, the time of the float monodromy (SciPy DOP853 at rtol 1e-12, same process)
and their ratio; the same for the exact form (2.3) of the physical compass; and the time of
the stability proof over the box 29-31 kn x 3.9-4.1 min; and Kuzmina's drift over T
(against the float analysis ``analyze_gimbal_drift``, which also computes the rigorous
successive-approximation bound). Goals: width <= 1e-12 in
<= 0.1 s at 53 bits, <= 1e-30 at 128 bits.
"""

from __future__ import annotations

import argparse
import math
import time

from flint import arb, ctx
from scipy.integrate import solve_ivp

from gyrodyn.analysis.certify import (
    PARAMETERS,
    certify_two_rotor,
    two_rotor_ball_system,
)
from gyrodyn.analysis.gimbal_drift import analyze_gimbal_drift
from gyrodyn.analysis.gimbal_validated import validated_gimbal_drift
from gyrodyn.bounds.validated import enclose_monodromy
from gyrodyn.models.gimbal_gyroscope import GimbalGyroscope
from gyrodyn.models.two_rotor_gyrocompass import HighLatitudeCompass
from gyrodyn.reproduce.koshlyakov1959 import PUBLISHED, paper_ball_system

KN = 1852.0 / 3600.0


def paper_system(prec: int):
    old = ctx.prec
    ctx.prec = prec
    try:
        return paper_ball_system()
    finally:
        ctx.prec = old


def best(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def float_monodromy() -> None:
    hl = HighLatitudeCompass.from_paper(
        PUBLISHED["p2"], PUBLISHED["Omega0_sq"], PUBLISHED["nu2"], math.radians(80.0), 240.0
    )
    solve_ivp(lambda t, y: (hl.matrix(t) @ y.reshape(4, 4)).ravel(), (0.0, 240.0),
              [1.0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], method="DOP853",
              rtol=1e-12, atol=1e-14)  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    t_float, _ = best(float_monodromy, args.repeat)
    print(f"float baseline (SciPy DOP853, rtol 1e-12): {t_float * 1e3:.1f} ms")
    print(f"{'case':42s} {'bits':>5s} {'width':>10s} {'time':>9s} {'/ float':>8s}")
    for prec in (53, 128):
        sys = paper_system(prec)
        t, enc = best(lambda s=sys, p=prec: enclose_monodromy(s, prec=p), args.repeat)
        print(f"{'(4.5), printed parameters, paper point':42s} {prec:5d} {enc.width:10.2e} "
              f"{t * 1e3:7.1f}ms {t / t_float:8.2f}")  # fmt: skip
    ctx.prec = 53
    p = {k: arb(v) for k, v in PARAMETERS.items()}
    for form in ("simplified", "exact"):
        sys = two_rotor_ball_system(p, form)
        t, enc = best(lambda s=sys: enclose_monodromy(s, prec=53), args.repeat)
        print(f"{'physical compass, form ' + form:42s} {53:5d} {enc.width:10.2e} "
              f"{t * 1e3:7.1f}ms {t / t_float:8.2f}")  # fmt: skip
    gyro = GimbalGyroscope.kuzmina1985()
    beta0 = math.radians(30.0)
    t_f, _ = best(lambda: analyze_gimbal_drift(gyro, beta0, 8.0, 0.0), 1)
    t_v, v = best(lambda: validated_gimbal_drift(gyro, beta0, 8.0, 0.0), args.repeat)
    print(f"{'gimbal (Kuzmina 1985), drift over T':42s} {v.precision_bits:5d} "
          f"{float(2 * v.drift_over_T_enclosure.rad()):10.2e} {t_v * 1e3:7.1f}ms "
          f"{t_v / t_f:8.2f}  (vs analyze_gimbal_drift, {t_f * 1e3:.0f} ms)")  # fmt: skip
    t0 = time.perf_counter()
    cert = certify_two_rotor(
        {"speed": (29 * KN, 31 * KN), "circulation-period": (234.0, 246.0)}, max_depth=6
    )
    t = time.perf_counter() - t0
    print(f"box 29-31 kn x 3.9-4.1 min: {cert.verdict.value} with {cert.pieces} pieces "
          f"in {t:.2f} s")  # fmt: skip


if __name__ == "__main__":
    main()
