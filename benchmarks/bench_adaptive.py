"""The boundary-first chart against the dense chart of the same plane, in the same process.

    python benchmarks/bench_adaptive.py [--sizes 513:5,1025:6] [--band B] [--chunk C]
                                        [--repeat R]

The plane: the two-rotor compass over speed 0..40 kn x circulation period 1..60 min (the
other parameters at their defaults). Per size ``N:L`` (N x N points, ``levels=L``) the dense
chart (:func:`gyrodyn.sweep.run_chart`, every point, chunk files in a temporary directory,
then assembled) and the adaptive one (:func:`gyrodyn.sweep.run_adaptive`) are timed on the
same Chart; the ratio is dense time / adaptive time (the adaptive time: the best of
``--repeat`` runs; the dense chart runs once). Then their verdicts are compared, counting the
points that differ and, of those, the ones away from any boundary (whose 3 x 3 neighbourhood in
the dense chart holds one verdict, not UNDECIDED): the adaptive mode's misses, which a
boundary-first refinement would ideally keep at zero.
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np

from gyrodyn.models.two_rotor_gyrocompass.space import TWO_ROTOR
from gyrodyn.sweep import Axis, Chart, evaluate_points, run_adaptive, run_chart

SPACE = TWO_ROTOR.space


def plane(n: int, chunk: int) -> Chart:
    return Chart(
        TWO_ROTOR,
        Axis.parse(f"speed=0kn:40kn:{n}", SPACE),
        Axis.parse(f"circulation-period=1min:60min:{n}", SPACE, "--y"),
        chunk_size=chunk,
    )


def near_boundary(verdict: np.ndarray) -> np.ndarray:
    """Points whose 3 x 3 neighbourhood (clipped at the edges) holds more than one verdict."""
    p = np.pad(verdict, 1, mode="edge")
    ny, nx = verdict.shape
    shifts = [p[dy : dy + ny, dx : dx + nx] for dy in range(3) for dx in range(3)]
    return np.max(shifts, axis=0) != np.min(shifts, axis=0)


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="513:5,1025:6", help="N:levels, comma-separated")
    ap.add_argument("--band", type=float, default=0.5)
    ap.add_argument("--chunk", type=int, default=65536, help="points per dense batch")
    ap.add_argument("--repeat", type=int, default=3, help="adaptive runs (best time kept)")
    args = ap.parse_args()
    sizes = [tuple(int(v) for v in s.split(":")) for s in args.sizes.split(",")]

    evaluate_points(plane(17, args.chunk), np.arange(8))  # compile outside the timings
    print("two-rotor compass, speed 0..40 kn x circulation period 1..60 min")
    header = (
        f"{'points':>13s} {'levels':>6s} {'dense/s':>8s} {'adaptive/s':>10s} {'evaluated':>10s}"
        f" {'ratio':>6s} {'differ':>7s} {'off band':>8s}"
    )
    print(header)
    for n, levels in sizes:
        chart = plane(n, args.chunk)
        undecided = chart.verdict_enum.UNDECIDED.code
        with tempfile.TemporaryDirectory() as workdir:
            dense, t_dense = timed(lambda chart=chart, workdir=workdir: run_chart(chart, workdir))
            d = dense["verdict"].values
        t_adaptive = float("inf")
        for _ in range(max(args.repeat, 1)):
            (adaptive, n_eval), t = timed(
                lambda chart=chart, levels=levels: run_adaptive(
                    chart, levels=levels, band=args.band
                )
            )
            t_adaptive = min(t_adaptive, t)
        a = adaptive["verdict"].values
        differ = d != a
        in_band = near_boundary(d) | (d == undecided)
        off_band = int(np.count_nonzero(differ & ~in_band))
        print(
            f"{n:>5d} x {n:<5d} {levels:6d} {t_dense:8.2f} {t_adaptive:10.3f} {n_eval:10,d}"
            f" {t_dense / t_adaptive:6.1f} {int(differ.sum()):7d} {off_band:8d}"
        )
        print(
            f"    {int(differ.sum())} differing verdicts, "
            + (
                "all in finest cells next to a boundary"
                if off_band == 0
                else f"{off_band} of them away from any boundary"
            )
        )


if __name__ == "__main__":
    main()
