"""A float Lyapunov solver for estimates (a candidate matrix that ball arithmetic then checks)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Final

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["estimate_lyapunov", "KRONECKER_MAX_N"]

#: Up to this n the n^2 x n^2 Kronecker system is solved with numpy (256 unknowns at most, well
#: under a millisecond); above it the sign-function iteration (numpy, ~1 ms at n = 32) is tried
#: first, and scipy's Bartels-Stewart solver is imported (on first use only) when that one does
#: not reach a small residual, so that ``certify check`` rarely loads scipy (0.3-1 s of import).
KRONECKER_MAX_N: Final = 16
#: relative residual the sign-function solution must reach (else Bartels-Stewart)
_RESIDUAL: Final = 1e-10


def _by_sign_function(a: NDArray[np.float64],
                      q: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """X for a Hurwitz a by the matrix sign function (Roberts' Newton iteration with determinant
    scaling: a_k -> -I, Q_k -> 2 X, Q_0 = -q); None when it does not converge or the residual
    of X is not small (a not Hurwitz, or badly conditioned)."""
    n = a.shape[0]
    A, Q = a.copy(), -q.copy()
    with np.errstate(all="ignore"):
        for _ in range(60):
            try:
                Ai = np.linalg.inv(A)
            except np.linalg.LinAlgError:
                return None
            c = abs(float(np.linalg.det(A))) ** (1.0 / n)
            if not (math.isfinite(c) and c > 0):
                return None
            An = (A / c + c * Ai) / 2
            Q = (Q / c + c * (Ai @ Q @ Ai.T)) / 2
            done = float(np.linalg.norm(An - A, 1)) <= 1e-13 * float(np.linalg.norm(An, 1))
            A = An
            if done:
                break
        x = Q / 2
        res = float(np.linalg.norm(a @ x + x @ a.T - q))
        scale = float(np.linalg.norm(q)) + 2 * float(np.linalg.norm(a)) * float(np.linalg.norm(x))
    if not (math.isfinite(res) and math.isfinite(scale)) or res > _RESIDUAL * scale:
        return None
    return np.asarray(x, dtype=np.float64)


def estimate_lyapunov(a: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """X with a X + X a^T = q (float; like ``scipy.linalg.solve_continuous_lyapunov(a, q)``).

    Raises ``numpy.linalg.LinAlgError`` when the system is singular (a and -a share an
    eigenvalue).  The result is only a candidate: every use proves its property in balls.
    """
    n = a.shape[0]
    if n > KRONECKER_MAX_N:
        fast = _by_sign_function(a, q)
        if fast is not None:
            return fast
        import scipy.linalg

        out: NDArray[np.float64] = scipy.linalg.solve_continuous_lyapunov(a, q)
        return out
    eye = np.eye(n)
    # column-major vec: vec(a X) = (I kron a) vec X and vec(X a^T) = (a kron I) vec X
    big = np.kron(eye, a) + np.kron(a, eye)
    x = np.linalg.solve(big, q.reshape(-1, order="F"))
    return np.asarray(x.reshape((n, n), order="F"), dtype=np.float64)
