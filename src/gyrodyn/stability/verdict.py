"""The general stability verdict of a linear periodic system from its monodromy matrix.

For any dimension n (Lyapunov's reciprocal criterion (3.8) is the 4x4 special case):

* all |rho| < 1: asymptotically stable;
* some |rho| > 1: unstable;
* otherwise the multipliers on the unit circle decide: if they are simple (pairwise apart
  beyond the tolerance), the motion is bounded (neutral). For a Hamiltonian system
  (``M^T J M = J``) a multiple multiplier on the circle is still harmless when its Krein
  signature is definite: the quadratic form ``i v* J v`` has one sign on its eigenspace, and
  such multipliers cannot leave the circle under small Hamiltonian perturbations (Krein,
  Gelfand-Lidskii). Mixed signature, or a multiplicity without a symplectic form, is
  undecided at the given tolerance.

All functions are batched over leading axes.
"""

from __future__ import annotations

import enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["FloquetVerdict", "floquet_verdict", "krein_signatures"]


class FloquetVerdict(enum.Enum):
    """Stability of ``x' = A(t) x`` from its multipliers; the value is the message."""

    ASYMPTOTICALLY_STABLE = "asymptotically stable: all multipliers inside the unit circle"
    NEUTRAL_SIMPLE = "stable (bounded): multipliers on the unit circle are simple"
    NEUTRAL_KREIN_DEFINITE = (
        "stable (bounded, strongly): multiple multipliers on the circle have definite Krein "
        "signature"
    )
    UNSTABLE = "unstable: a multiplier outside the unit circle"
    UNDECIDED = "undecided at this tolerance: multiple multipliers on the unit circle"

    @property
    def code(self) -> int:
        return list(FloquetVerdict).index(self)


def krein_signatures(M: ArrayLike, J: ArrayLike, tol: float = 1e-8) -> tuple[NDArray, NDArray]:
    """Multipliers and the sign of ``i v* J v`` of each eigenvector, batched.

    Returns ``(rho, sig)`` of shape ``(..., n)``; ``sig`` is 0 off the unit circle (beyond
    ``tol``) and where the form is degenerate (below ``tol |v|^2``).
    """
    rho, V = np.linalg.eig(np.asarray(M, dtype=float))
    J = np.asarray(J, dtype=float)
    q = np.einsum("...ik,...ij,...jk->...k", np.conj(V), J, V) * 1j  # J may be batched
    norm2 = np.sum(np.abs(V) ** 2, axis=-2)
    tol = np.asarray(tol, dtype=float)[..., None]
    on = np.abs(np.abs(rho) - 1) <= tol
    sig = np.where(on & (np.abs(q.real) > tol * norm2), np.sign(q.real), 0.0)
    return rho, sig


def floquet_verdict(
    M: ArrayLike,
    *,
    tol: float = 1e-8,
    symplectic_form: ArrayLike | None = None,
    multipliers: ArrayLike | None = None,
) -> NDArray:
    """:class:`FloquetVerdict` codes for a batch of monodromy matrices, shape ``(...)``.

    Parameters
    ----------
    M : array_like, shape (..., n, n)
    tol : float or array_like (broadcast to the batch)
        Uncertainty of the multipliers (from the integration error): ``|rho| - 1`` within
        ``tol`` counts as on the circle, and multipliers closer than ``sqrt(tol)`` (a double
        multiplier splits like the square root of a perturbation) as coincident.
    symplectic_form : array_like, shape (n, n) or (..., n, n), optional
        J with ``M^T J M = J`` (Hamiltonian systems), for the Krein signatures.
    multipliers : array_like, shape (..., n), optional
        The eigenvalues of M, if the caller has them already.
    """
    M = np.asarray(M, dtype=float)
    finite = np.all(np.isfinite(M), axis=(-2, -1))
    Mf = np.where(finite[..., None, None], M, 0.0)
    rho = np.linalg.eigvals(Mf) if multipliers is None else np.asarray(multipliers, complex)
    rho = np.where(finite[..., None], rho, 0.0)
    mod = np.abs(rho)
    n = rho.shape[-1]
    tol = np.broadcast_to(np.asarray(tol, dtype=float), mod.shape[:-1])
    on = np.abs(mod - 1) <= tol[..., None]
    pair = np.abs(rho[..., :, None] - rho[..., None, :]) <= np.sqrt(tol)[..., None, None]
    pair &= on[..., :, None] & on[..., None, :] & ~np.eye(n, dtype=bool)
    multiple = np.any(pair, axis=(-2, -1))
    definite = np.zeros(multiple.shape, dtype=bool)
    if symplectic_form is not None and np.any(multiple):
        # Krein signatures (eigenvectors) only where a multiple multiplier sits on the circle
        J = np.broadcast_to(np.asarray(symplectic_form, dtype=float), M.shape)
        rho_m, sig = krein_signatures(Mf[multiple], J[multiple], tol[multiple])
        # eig and eigvals may order the multipliers differently: pair them up again
        pair_m = (
            np.abs(rho_m[..., :, None] - rho_m[..., None, :])
            <= np.sqrt(tol[multiple])[..., None, None]
        )
        on_m = np.abs(np.abs(rho_m) - 1) <= tol[multiple][..., None]
        pair_m &= on_m[..., :, None] & on_m[..., None, :] & ~np.eye(n, dtype=bool)
        mixed = pair_m & ((sig[..., :, None] != sig[..., None, :]) | (sig[..., :, None] == 0))
        definite[multiple] = ~np.any(mixed, axis=(-2, -1))
    V = FloquetVerdict
    out = np.where(definite, V.NEUTRAL_KREIN_DEFINITE.code, V.UNDECIDED.code).astype(np.int8)
    out = np.where(~multiple, V.NEUTRAL_SIMPLE.code, out)
    out = np.where(np.max(mod, axis=-1) < 1 - tol, V.ASYMPTOTICALLY_STABLE.code, out)
    out = np.where(np.max(mod, axis=-1) > 1 + tol, V.UNSTABLE.code, out)
    return np.where(finite, out, V.UNDECIDED.code).astype(np.int8)
