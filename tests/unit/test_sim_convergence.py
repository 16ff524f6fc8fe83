"""Order of accuracy of the two schemes against the exact closed loop (eq. nominalU).

With the unquantized predictor feedback, X on [0, D] is the open loop driven by u0 and after
t = D it obeys dX/dt = (A + BK) X exactly.  u0 is the constant c = U_nom(0), so the data are
compatible (u0(D) = U(0+)) and the solution is smooth enough for the formal orders to show.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from certify.laws.registry import Law
from certify.simulate.discretize import FloatPlant
from certify.simulate.run import Scheme, simulate

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
D = 1.0
X0 = np.array([1.0, 0.5])
FP = FloatPlant(A=A, B=B, K=K, D=D, M=2.0, step=0.02, paper_floor=False, layer=0.0)


def _int_expA_B(t: float) -> np.ndarray:
    """int_0^t e^{As} ds B via the augmented exponential."""
    Mg = np.zeros((3, 3))
    Mg[:2, :2] = A * t
    Mg[:2, 2] = B * t
    return np.asarray(scipy.linalg.expm(Mg)[:2, 2])


C = float(K @ scipy.linalg.expm(A * D) @ X0 / (1.0 - K @ _int_expA_B(D)))


def exact_X(t: float) -> np.ndarray:
    if t <= D:
        return np.asarray(scipy.linalg.expm(A * t) @ X0 + _int_expA_B(t) * C)
    return np.asarray(scipy.linalg.expm((A + B[:, None] * K[None, :]) * (t - D)) @ exact_X(D))


def _error(N: int, scheme: Scheme, t_end: float = 3.0) -> float:
    dx = D / N
    dt = dx if scheme is Scheme.CHARACTERISTICS else dx / 2
    tr = simulate([FP], Law.UNQUANTIZED, N=N, horizon=t_end, X0=X0[None, :],
                  u0_nodes=np.full((1, N + 1), C), scheme=scheme, dt=dt, samples=10,
                  want_w=False)
    return float(np.linalg.norm(tr.X_end[0] - exact_X(t_end)))


def test_open_loop_phase_is_exact() -> None:
    tr = simulate([FP], Law.UNQUANTIZED, N=20, horizon=1.0, X0=X0[None, :],
                  u0_nodes=np.full((1, 21), C), samples=20, want_w=False)
    for r, t in enumerate(tr.t):
        # exact ODE step for a piecewise-linear input: only rounding error remains
        assert np.allclose(tr.X[0, r], exact_X(float(t)), rtol=0, atol=1e-12)


def test_characteristics_second_order() -> None:
    errs = [_error(N, Scheme.CHARACTERISTICS) for N in (20, 40, 80)]
    rates = [np.log2(errs[i] / errs[i + 1]) for i in range(2)]
    # formal order 2; the band allows the pre-asymptotic drift seen at N = 20
    assert all(1.8 < r < 2.3 for r in rates), (errs, rates)
    assert errs[-1] < 1e-3


def test_lax_friedrichs_first_order() -> None:
    errs = [_error(N, Scheme.LAX_FRIEDRICHS) for N in (40, 80, 160)]
    rates = [np.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(0.8 < r < 1.3 for r in rates), (errs, rates)


def test_characteristics_beats_lax_friedrichs() -> None:
    assert _error(40, Scheme.CHARACTERISTICS) < 0.1 * _error(40, Scheme.LAX_FRIEDRICHS)


@pytest.mark.parametrize("law", [Law.UNQUANTIZED, Law.FIXED])
def test_batch_equals_single_runs(law: Law) -> None:
    X0s = np.array([[1.0, 0.5], [-2.0, 3.0], [0.1, 0.0]])
    u0s = np.stack([np.full(21, v) for v in (C, 1.0, -0.5)])
    kw = dict(N=20, horizon=2.0, mu=1.0, samples=50)
    tb = simulate([FP], law, X0=X0s, u0_nodes=u0s, **kw)
    for b in range(3):
        ts = simulate([FP], law, X0=X0s[b:b + 1], u0_nodes=u0s[b:b + 1], **kw)
        assert np.array_equal(tb.X[b], ts.X[0])
        assert np.array_equal(tb.norm[b], ts.norm[0])
