"""Distance to the boundary of Lyapunov's region (3.8) (Koshlyakov 1959) in the (A1, A2) plane."""

import numpy as np
from scipy.spatial import cKDTree

from gyrodyn.stability.lyapunov import boundary_distance, lyapunov_region


def test_distance_against_a_densely_sampled_boundary():
    """Brute force: 120k points on the arc A2 = A1^2/4 + 2 (|A1| <= 4) and the segments
    A2 = 2|A1| - 2 to (+-4, 6); the sampling spacing (< 3e-4) bounds the difference."""
    rng = np.random.default_rng(0)
    A1, A2 = rng.uniform(-7, 7, 3000), rng.uniform(-4, 9, 3000)
    d = boundary_distance(A1, A2)
    x = np.linspace(-4, 4, 40001)
    t = np.linspace(0, 1, 40001)
    B = np.concatenate(
        [np.stack([x, x**2 / 4 + 2], 1), np.stack([4 * t, -2 + 8 * t], 1),
         np.stack([-4 * t, -2 + 8 * t], 1)]
    )  # fmt: skip
    brute, _ = cKDTree(B).query(np.stack([A1, A2], 1))
    assert np.max(np.abs(np.abs(d) - brute)) < 3e-4
    assert np.all((d > 0) == lyapunov_region(A1, A2))


def test_known_points():
    assert abs(boundary_distance(0.0, -2.0)) < 1e-15  # the corner where rho = +1 and -1 meet
    assert abs(boundary_distance(0.0, 2.0)) < 1e-12  # the vertex of the arc
    assert abs(boundary_distance(4.0, 6.0)) < 1e-12  # where the arc meets a segment
    # (0, 0) inside: nearest are the two segments, distance |0 + 2| / sqrt(5)
    assert abs(boundary_distance(0.0, 0.0) - 2 / np.sqrt(5)) < 1e-12
    assert np.isnan(boundary_distance(np.nan, 1.0))
