"""Tracing every boundary of a plane against the dense chart that would show the same tongues.

    python benchmarks/bench_boundaries.py [--latitude 80] [--dense 300]

The plane: the two-rotor compass (Koshlyakov 1959) over speed 0..40 kn x circulation period
1..60 min at ``--latitude`` deg. ``trace_boundaries`` runs once (its timings by stage). Then
the thinnest traced tongue fixes the resolution a grid needs to show it: two points across its
narrowest traced crossing of a scan line, i.e. ``59 min / (width / 2)`` rows. The dense chart
at ``--dense`` x ``--dense`` points runs once, for its throughput (points/s, same process) and
for how many of the traced tongues it shows at all; the dense time at the needed resolution is
that throughput times the needed points (rows x the same number of columns). The ratio is
that time over the tracing's.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from gyrodyn.boundaries.problem import BoundaryProblem
from gyrodyn.boundaries.trace import trace_boundaries
from gyrodyn.constants.earth import KNOT_M_S as KN
from gyrodyn.errors import GyrodynWarning
from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.sweep import Axis, Chart
from gyrodyn.sweep.chart import evaluate_chunk


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--latitude", type=float, default=80.0)
    ap.add_argument("--dense", type=int, default=300)
    args = ap.parse_args()
    warnings.simplefilter("ignore", GyrodynWarning)
    fixed = {"latitude": np.radians(args.latitude)}
    problem = BoundaryProblem(TWO_ROTOR, ("speed", 0.0, 40 * KN),
                              ("circulation-period", 60.0, 3600.0), fixed)  # fmt: skip
    problem.evaluate(np.array([0.5]), np.array([0.5]))  # kernels loaded before timing
    t0 = time.perf_counter()
    bset = trace_boundaries(problem)
    t_trace = time.perf_counter() - t0
    d = bset.to_dict()
    print(f"traced: {len(d['curves'])} curves, {len(d['tongues'])} tongues, "
          f"{len(d['touches'])} resonances without a measurable tongue in {t_trace:.2f} s "
          f"({', '.join(f'{k} {v:.2f}' for k, v in d['timings'].items())})")  # fmt: skip
    widths = [w["width"] for tg in d["tongues"] for w in tg["widths"] if w["width"]]
    thinnest = min(widths)
    for tg in d["tongues"]:
        ws = [w["width"] for w in tg["widths"] if w["width"]]
        print(f"  {tg['label']:16s} narrowest traced crossing {min(ws):.4g} min")
    rows = int(np.ceil(59.0 / (thinnest / 2)))

    space = TWO_ROTOR.space
    n = args.dense
    chart = Chart(TWO_ROTOR, Axis.linspace(space["speed"], 0.0, 40 * KN, n),
                  Axis.linspace(space["circulation-period"], 60.0, 3600.0, n), fixed)  # fmt: skip
    t1 = time.perf_counter()
    res = evaluate_chunk(chart, 0, chart.n_points)
    t_dense = time.perf_counter() - t1
    rate = chart.n_points / t_dense
    verdict = res["verdict"].reshape(chart.shape)
    seen = 0
    T = chart.y.display
    for tg in d["tongues"]:
        lo_hi = [(w["from"], w["to"]) for w in tg["widths"] if w["at"].get("speed", 0) > 39.9]
        if not lo_hi:
            continue
        lo, hi = lo_hi[0]
        rows_in = (T >= min(lo, hi)) & (T <= max(lo, hi))
        seen += bool(np.any(verdict[rows_in, -1] >= 1))
    needed = rows * n
    print(f"dense {n} x {n}: {t_dense:.2f} s ({rate:,.0f} points/s); shows {seen} of "
          f"{len(d['tongues'])} traced tongues at 40 kn")  # fmt: skip
    print(f"dense chart needed for the thinnest tongue ({thinnest:.3g} min, 2 rows across): "
          f"{rows} x {n} = {needed:,} points, about {needed / rate:.1f} s")  # fmt: skip
    print(f"ratio (dense needed / traced): {needed / rate / t_trace:.1f}x")


if __name__ == "__main__":
    main()
