"""Butcher tableaus of the explicit embedded Runge-Kutta pairs used by the Floquet engine.

Coefficients are data, transcribed from the original publications; each tableau is checked
against its order conditions in the test suite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DORMAND_PRINCE_54", "Tableau"]


@dataclass(frozen=True)
class Tableau:
    """An explicit embedded Runge-Kutta pair.

    Parameters
    ----------
    name : str
    order : int
        Order of the propagated solution ``b``.
    error_order : int
        Order of the embedded solution ``b_hat`` (the error estimate is ``b - b_hat``).
    a : ndarray, shape (s, s)
        Strictly lower-triangular stage matrix.
    b, b_hat : ndarray, shape (s,)
    c : ndarray, shape (s,)
        Nodes.
    source : str
    """

    name: str
    order: int
    error_order: int
    a: np.ndarray
    b: np.ndarray
    b_hat: np.ndarray
    c: np.ndarray
    source: str

    @property
    def stages(self) -> int:
        return len(self.b)


DORMAND_PRINCE_54 = Tableau(
    name="dopri5",
    order=5,
    error_order=4,
    a=np.array(
        [
            [0, 0, 0, 0, 0, 0, 0],
            [1 / 5, 0, 0, 0, 0, 0, 0],
            [3 / 40, 9 / 40, 0, 0, 0, 0, 0],
            [44 / 45, -56 / 15, 32 / 9, 0, 0, 0, 0],
            [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0, 0],
            [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0, 0],
            [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0],
        ]
    ),
    b=np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0]),
    b_hat=np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40]),
    c=np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1]),
    source="J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6 (1980) 19-26, Table 2",
)
