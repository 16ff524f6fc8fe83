"""||w||_inf recorded by the simulator against an independent evaluation of eq.
backstepping_direct_transformation on the same nodes (found by certify validate: the
equivalence claim failed by 10% on a plant whose e^{A dx} has an entry below the diagonal)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from certify.laws.registry import Law
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import Scheme, simulate


def _w_sup_reference(A: np.ndarray, B: np.ndarray, K: np.ndarray, X: np.ndarray,
                     u: np.ndarray, dx: float) -> float:
    """max_i |u_i - K int_0^{x_i} e^{A(x_i - y)} B u(y) dy - K e^{A x_i} X| (trapezoid)."""
    N = u.size - 1
    h = np.array([K @ expm(A * (m * dx)) @ B for m in range(N + 1)])  # K e^{A m dx} B
    best = 0.0
    for i in range(N + 1):
        vals = h[i::-1] * u[: i + 1]  # K e^{A (x_i - x_j)} B u_j, j = 0..i
        integ = float(np.trapezoid(vals, dx=dx)) if i > 0 else 0.0
        best = max(best, abs(u[i] - integ - K @ expm(A * (i * dx)) @ X))
    return best


@pytest.mark.parametrize("A, B, K, scheme", [
    # the plant where the bug showed: e^{A dx} full
    (np.array([[1.44, -0.63], [-0.81, -0.37]]), np.array([0.0, 1.0]),
     np.array([16.763, -4.874]), Scheme.CHARACTERISTICS),
    (np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.3, -0.2, 0.5]]), np.array([0.0, 0.0, 1.0]),
     np.array([-1.3, -3.2, -3.5]), Scheme.CHARACTERISTICS),
    (np.array([[1.44, -0.63], [-0.81, -0.37]]), np.array([0.0, 1.0]),
     np.array([16.763, -4.874]), Scheme.CHARACTERISTICS4),
])
def test_recorded_w_sup_matches_the_transformation(A: np.ndarray, B: np.ndarray,
                                                   K: np.ndarray, scheme: Scheme) -> None:
    n, N, D = A.shape[0], 20, 0.5
    fp = FloatPlant(A=A, B=B, K=K, D=D, M=1.0, step=1e-6, paper_floor=False, layer=0.0)
    x = np.linspace(0.0, D, N + 1)
    u0 = np.sin(3 * x) + 2.0
    X0 = np.arange(1.0, n + 1.0)
    tr = simulate([fp], Law.UNQUANTIZED, N=N, horizon=1.0, X0=X0[None, :], u0_nodes=u0[None, :],
                  scheme=scheme, samples=10**6, want_w=True)
    stream = np.concatenate([u0, tr.U[0, 1:]])  # u(x_j, t_k) = stream[k + j]
    for k in (0, 7, N, N + 5, tr.t.size - 1):
        ref = _w_sup_reference(A, B, K, tr.X[0, k], stream[k:k + N + 1], tr.dx)
        # the same trapezoid on the same nodes: agreement to rounding (e^{A dx} powers vs expm)
        assert tr.w_sup[0, k] == pytest.approx(ref, rel=1e-9, abs=1e-12), k
