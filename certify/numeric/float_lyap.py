"""A float Lyapunov solver for estimates (a candidate matrix that ball arithmetic then checks)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Final

import numpy as np

if TYPE_CHECKING:
    from numpy.typing import NDArray

__all__ = ["estimate_lyapunov", "KRONECKER_MAX_N"]

#: Up to this n the n^2 x n^2 Kronecker system is solved with numpy (256 unknowns at most, well
#: under a millisecond); above it scipy's Bartels-Stewart solver is imported, on first use only,
#: so that ``certify check`` on a small plant never loads scipy.
KRONECKER_MAX_N: Final = 16


def estimate_lyapunov(a: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """X with a X + X a^T = q (float; like ``scipy.linalg.solve_continuous_lyapunov(a, q)``).

    Raises ``numpy.linalg.LinAlgError`` when the system is singular (a and -a share an
    eigenvalue).  The result is only a candidate: every use proves its property in balls.
    """
    n = a.shape[0]
    if n > KRONECKER_MAX_N:
        import scipy.linalg

        out: NDArray[np.float64] = scipy.linalg.solve_continuous_lyapunov(a, q)
        return out
    eye = np.eye(n)
    # column-major vec: vec(a X) = (I kron a) vec X and vec(X a^T) = (a kron I) vec X
    big = np.kron(eye, a) + np.kron(a, eye)
    x = np.linalg.solve(big, q.reshape(-1, order="F"))
    return np.asarray(x.reshape((n, n), order="F"), dtype=np.float64)
