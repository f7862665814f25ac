"""Peak memory of ``gyrodyn chart two-rotor`` against the chart size (a subprocess per size).

    python benchmarks/bench_memory.py [--sides 316,1000,3163] [--chunk C] [--keep]

Runs the chart over speed 0..40 kn x circulation period 1..20 min at 80 deg, N x N points
for each N, each in a fresh process, writing NetCDF; prints the peak resident set size of
each run (``getrusage`` of the child) and its ratio to the smallest. The chart's memory is
bounded by the chunk size (10^7 points must stay under 2 GiB), so the ratio stays near 1
while the points grow 100-fold.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def peak_rss_mib(cmd: list[str]) -> tuple[float, float]:
    """(peak RSS in MiB, wall time in s) of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of children is the max over all waited-for children: run sizes ascending
    return max(after, before) / 1024, wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sides", default="316,1000,3163")
    ap.add_argument("--chunk", type=int, default=65536)
    ap.add_argument("--keep", action="store_true", help="keep the output files")
    args = ap.parse_args()
    sides = sorted(int(s) for s in args.sides.split(","))
    exe = shutil.which("gyrodyn") or str(Path(sys.executable).with_name("gyrodyn"))
    work = Path(tempfile.mkdtemp(prefix="gyrodyn-mem-"))
    rows = []
    try:
        for n in sides:
            out = work / f"chart{n}.nc"
            cmd = [
                exe, "chart", "two-rotor",
                "--x", f"speed=0kn:40kn:{n}", "--y", f"circulation-period=1min:20min:{n}",
                "--latitude", "80deg", "--chunk", str(args.chunk), "--out", str(out), "--json",
            ]  # fmt: skip
            rss, wall = peak_rss_mib(cmd)
            rows.append((n * n, rss, wall, os.path.getsize(out) / 2**20))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(f"{'points':>10s} {'peak RSS/MiB':>13s} {'ratio':>7s} {'wall/s':>8s} {'NetCDF/MiB':>11s}")
    for pts, rss, wall, size in rows:
        print(f"{pts:10d} {rss:13.0f} {rss / rows[0][1]:7.2f} {wall:8.1f} {size:11.0f}")


if __name__ == "__main__":
    main()
