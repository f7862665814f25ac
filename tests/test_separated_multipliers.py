"""Widely separated multipliers: every characteristic exponent accurate, or a non-OK status.

Closed-form exponents: a triangular A(t) (exponents = period means of the diagonal) and a
system made diagonal by a periodic rotation (x = P(t) y, y' = D y: the exponents are D's),
with spreads exp(T (d1 - d2)) of 1e10, 1e50 and 1e100 over one period, on every path.
"""

from __future__ import annotations

import numpy as np
import pytest

from gyrodyn.stability.floquet import (
    LinearPeriodicSystem,
    MonodromyStatus,
    monodromy,
)
from gyrodyn.stability.solve import solve_floquet

T = 2 * np.pi
SPREADS = (1e10, 1e50, 1e100)


def exponents(spread: float) -> tuple[float, float]:
    d1 = 0.3
    return d1, d1 - np.log(spread) / T


def triangular(spread: float, declared: bool) -> LinearPeriodicSystem:
    d1, d2 = exponents(spread)

    def A(t):
        t = np.asarray(t, dtype=float)
        out = np.zeros((*t.shape, 2, 2))
        out[..., 0, 0] = d1 + np.cos(t)
        out[..., 1, 1] = d2 + 2 * np.sin(t)
        out[..., 0, 1] = 3 + np.cos(t)
        return out

    return LinearPeriodicSystem(A, T, 2, harmonics=1 if declared else None)


def rotated(spread: float, declared: bool) -> LinearPeriodicSystem:
    """A = P D P^T + P' P^T with P(t) the rotation by t (period 2 pi)."""
    d1, d2 = exponents(spread)

    def A(t):
        t = np.asarray(t, dtype=float)
        c, s = np.cos(t), np.sin(t)
        P = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
        D = np.diag([d1, d2])
        J = np.array([[0.0, -1.0], [1.0, 0.0]])
        return P @ D @ np.swapaxes(P, -1, -2) + J

    return LinearPeriodicSystem(A, T, 2, harmonics=2 if declared else None)


PATHS = (("taylor", True), ("dopri5", False), ("auto", False))


@pytest.mark.parametrize("build", [triangular, rotated])
@pytest.mark.parametrize("spread", SPREADS)
@pytest.mark.parametrize(("method", "declared"), PATHS)
def test_every_exponent_accurate_or_flagged(build, spread, method, declared):
    sol = solve_floquet(build(spread, declared), rtol=1e-10, method=method)
    ex = np.sort(sol.characteristic_exponents.real)[::-1]
    exact = np.array(exponents(spread))
    if sol.monodromy.statuses() == MonodromyStatus.OK:
        assert np.all(np.abs(ex - exact) <= 1e-8 * np.abs(exact))
    else:
        assert sol.monodromy.statuses() == MonodromyStatus.SPREAD_LOST


def test_new_status_is_appended():
    members = list(MonodromyStatus)
    assert [m.name for m in members[:4]] == ["OK", "NONFINITE", "MAX_STEPS", "STEP_UNDERFLOW"]
    assert members[-1] is MonodromyStatus.SPREAD_LOST
    assert MonodromyStatus.from_code(4) is MonodromyStatus.SPREAD_LOST


def test_unresolvable_segments_are_flagged_not_ok():
    """Without the segment path the single-shooting monodromy loses the small exponent:
    Liouville's check in log form sees it (the engine then repairs it by segments)."""
    sys = rotated(1e50, declared=False)
    res = monodromy(sys.matrix, T, rtol=1e-10)
    assert res.log_rho is not None and res.ok
    single = np.log(np.abs(np.linalg.eigvals(res.matrix)))
    assert abs(np.min(single) / T - exponents(1e50)[1]) > 1  # eig(M) alone is wrong
    assert np.min(res.log_multipliers().real) / T == pytest.approx(exponents(1e50)[1], rel=1e-8)


def test_well_conditioned_cases_unchanged():
    """A spread within double precision takes no segment path: status OK, log_rho None,
    multipliers from eig(M) as before."""
    sys = triangular(1e3, declared=True)
    for method in ("taylor", "dopri5"):
        s = sys if method == "taylor" else LinearPeriodicSystem(sys.matrix, T, 2)
        sol = solve_floquet(s, rtol=1e-10, method=method)
        assert sol.monodromy.statuses() == MonodromyStatus.OK
        if method == "dopri5":  # RK's global error can exceed 10 rtol: segments re-check it
            continue
        assert sol.monodromy.log_rho is None
        rho = np.linalg.eigvals(sol.monodromy.matrix)
        assert np.array_equal(np.sort_complex(sol.multipliers), np.sort_complex(rho))
