"""The fourth-order characteristics scheme (unquantized law) and the prepared-run API."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from certify.laws.registry import Law
from certify.simulate.discretize import FloatPlant, cubic_steps, exact_steps
from certify.simulate.kernel4 import SHORT_W, piece_weight
from certify.simulate.run import Scheme, prepare, simulate

A = np.array([[-1.0, 1.0], [0.0, 1.0]])
B = np.array([0.0, 1.0])
K = np.array([0.0, -3.0])
D = 1.0
X0 = np.array([1.0, 0.5])
FP = FloatPlant(A=A, B=B, K=K, D=D, M=2.0, step=0.02, paper_floor=False, layer=0.0)


def _int_expA_B(t: float, Am: np.ndarray) -> np.ndarray:
    Mg = np.zeros((Am.shape[0] + 1, Am.shape[0] + 1))
    Mg[:-1, :-1] = Am * t
    Mg[:-1, -1] = B * t
    return np.asarray(scipy.linalg.expm(Mg)[:-1, -1])


def _exact_after_D(t: float, Am: np.ndarray, c: float) -> np.ndarray:
    """X(t), t >= D, for u0 = c: open loop on [0, D], then dX/dt = (A + BK) X (eq. nominalU
    compensates the delay exactly for t > 0, compatible data or not)."""
    XD = scipy.linalg.expm(Am * D) @ X0 + _int_expA_B(D, Am) * c
    return np.asarray(scipy.linalg.expm((Am + np.outer(B, K)) * (t - D)) @ XD)


def _compatible_c(Am: np.ndarray) -> float:
    return float(K @ scipy.linalg.expm(Am * D) @ X0 / (1.0 - K @ _int_expA_B(D, Am)))


def _err(N: int, scheme: Scheme, Am: np.ndarray, c: float, t_end: float = 3.0) -> float:
    fp = FloatPlant(A=Am, B=B, K=K, D=D, M=2.0, step=0.02, paper_floor=False, layer=0.0)
    tr = simulate([fp], Law.UNQUANTIZED, N=N, horizon=t_end, X0=X0[None, :],
                  u0_nodes=np.full((1, N + 1), c), scheme=scheme, samples=10, want_w=False)
    return float(np.linalg.norm(tr.X_end[0] - _exact_after_D(t_end, Am, c)))


@pytest.mark.parametrize("Am", [A, np.array([[-1.0, 1.0], [0.0, -0.5]])],
                         ids=["paper-A", "hurwitz-A"])
def test_fourth_order_for_compatible_data(Am: np.ndarray) -> None:
    c = _compatible_c(Am)
    errs = [_err(N, Scheme.CHARACTERISTICS4, Am, c) for N in (20, 40, 80)]
    rates = [float(np.log2(errs[i] / errs[i + 1])) for i in range(2)]
    # formal order 4 (measured 3.9-4.0 here); the band leaves room for the pre-asymptotic
    # regime at N = 20 and would catch any drop to order 3 (a stencil straddling the kink)
    assert all(3.6 < r < 4.4 for r in rates), (errs, rates)
    assert errs[-1] < 1e-6
    # and it is the more accurate scheme at every N tried
    assert errs[0] < 0.05 * _err(20, Scheme.CHARACTERISTICS, Am, c)


@pytest.mark.parametrize("Am", [A, np.array([[-1.0, 1.0], [0.0, -0.5]])],
                         ids=["paper-A", "hurwitz-A"])
def test_fourth_order_error_falls_at_every_coarse_n(Am: np.ndarray) -> None:
    # regression: at N = 4 Simpson's rule on the whole window gave the discrete loop a
    # parasitic root (relative error at t = 20: 0.885 on the Hurwitz A, 5.6e11 on the paper's)
    # while N = 3 and N = 5 were fine. The unquantized law is the only one the scheme supports.
    c = _compatible_c(Am)
    t_end = 20.0  # long enough for a parasitic mode decaying slower than the exact one to show
    exact = float(np.linalg.norm(_exact_after_D(t_end, Am, c)))
    errs = {N: _err(N, Scheme.CHARACTERISTICS4, Am, c, t_end) / exact for N in range(3, 25)}
    assert all(errs[N + 1] < errs[N] for N in range(3, 24)), errs
    C = errs[24] * 24**4  # the order-4 constant fitted at the finest N
    # measured err(N) N^4 / C in [0.5, 1.0] for N = 4..24 on both plants (pre-asymptotic
    # N are *more* accurate than C N^-4); the factor 2 is slack for that, where the bug was a
    # factor 115 (Hurwitz) and 1e13 (paper's A) above. N = 3 (Simpson 3/8, the only symmetric
    # cubic-exact rule on 3 cells) keeps a slowly decaying parasitic mode on the paper's A
    # (err 5.8, 20 C / 3^4): only the monotone fall above is asserted there
    assert all(errs[N] <= 2.0 * C / N**4 for N in range(4, 25)), errs


def test_incompatible_data_still_converge() -> None:
    # u0 = 0 while U(0+) != 0: a jump at x = D, smeared over one cell (first order, as the
    # second-order scheme); the fourth-order scheme must still converge and not be worse
    errs = [_err(N, Scheme.CHARACTERISTICS4, A, 0.0) for N in (40, 80, 160)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < _err(160, Scheme.CHARACTERISTICS, A, 0.0)


def test_open_loop_phase_matches_second_order_scheme() -> None:
    # on [0, D] with constant u0 both ODE steps are exact (a constant is linear and cubic)
    c = _compatible_c(A)
    runs = [simulate([FP], Law.UNQUANTIZED, N=20, horizon=1.0, X0=X0[None, :],
                     u0_nodes=np.full((1, 21), c), scheme=s, samples=20, want_w=False)
            for s in (Scheme.CHARACTERISTICS, Scheme.CHARACTERISTICS4)]
    # rounding only: both are products of the same 20 exact steps (1e-12 >> 20 ulps of |X|)
    assert np.allclose(runs[0].X, runs[1].X, rtol=0, atol=1e-12)


@pytest.mark.parametrize("L", [1, 2, 3, 4, 5, 6, 9, 40])
def test_piece_weights_integrate_polynomials(L: int) -> None:
    w = np.array([piece_weight(L, m, SHORT_W) for m in range(L + 1)])
    x = np.arange(L + 1, dtype=np.float64)
    top = 1 if L == 1 else 3  # the one-cell trapezoid is exact for lines, the rest for cubics
    for deg in range(top + 1):
        exact = L ** (deg + 1) / (deg + 1)
        # a sum of L + 1 terms of size <= L^deg * 4/3: a few ulps of L^(deg+1)
        assert abs(float(w @ x**deg) - exact) <= 1e-13 * max(1.0, exact)


def test_cubic_steps_reproduce_polynomial_inputs() -> None:
    # X+ for u(0, t_a + theta h) = theta^3 must equal the exact integral, for each stencil
    N = 10
    h = D / N
    gam, kG = cubic_steps(FP, N)
    st = exact_steps(FP, N)
    Mg = np.zeros((6, 6))
    Mg[:2, :2] = A * h
    Mg[:2, 2] = B * h
    Mg[2, 3] = Mg[3, 4] = Mg[4, 5] = 1.0
    target = scipy.linalg.expm(Mg)[:2, 5] * 6.0  # int_0^1 e^{hA(1-th)} hB th^3 dth
    for o in (-2, -1, 0):
        vals = np.arange(o, o + 4, dtype=np.float64) ** 3
        got = np.einsum("m,mc->c", vals, gam[o + 2])
        # the Lagrange inverse of a 4x4 integer Vandermonde: relative rounding ~1e-15
        assert np.allclose(got, target, rtol=1e-12, atol=1e-15)
    assert np.allclose(kG, st.G @ K, rtol=1e-14, atol=0)


def test_rejected_configurations() -> None:
    with pytest.raises(ValueError, match="unquantized law only"):
        prepare([FP], Law.FIXED, N=20, horizon=1.0, mu=1.0, scheme=Scheme.CHARACTERISTICS4)
    with pytest.raises(ValueError, match="N >= 3"):
        prepare([FP], Law.UNQUANTIZED, N=2, horizon=1.0, scheme=Scheme.CHARACTERISTICS4)
    strong = FloatPlant(A=A, B=B, K=np.array([0.0, -50.0]), D=D, M=2.0, step=0.02,
                        paper_floor=False, layer=0.0)
    with pytest.raises(ValueError, match="take N >= 50"):
        prepare([strong], Law.UNQUANTIZED, N=20, horizon=1.0, scheme=Scheme.CHARACTERISTICS4)


@pytest.mark.parametrize("scheme", list(Scheme))
def test_prepared_runs_are_independent_and_complete(scheme: Scheme) -> None:
    c = _compatible_c(A)
    law = Law.UNQUANTIZED
    pr = prepare([FP], law, N=20, horizon=2.5, samples=7, scheme=scheme, dt=0.05)
    X0s = np.array([[1.0, 0.5], [-2.0, 3.0], [0.1, 0.0]])
    u0 = np.full((3, 21), c)
    first = pr.run(X0s, u0)
    again = pr.run(X0s, u0)
    single = [pr.run(X0s[b:b + 1], u0[b:b + 1]) for b in range(3)]
    for name in ("X", "U", "mu", "norm", "norm_max", "X_end", "u_end"):
        got = getattr(first, name)
        # outputs are allocated uninitialised: every recorded entry must have been written
        assert np.all(np.isfinite(got)), name
        assert np.array_equal(got, getattr(again, name)), name
        for b in range(3):  # the parallel batch and the serial call agree bit for bit
            assert np.array_equal(got[b], getattr(single[b], name)[0]), name
    assert np.all(np.isnan(first.t0)) and first.switch_times == [[], [], []]
    direct = simulate([FP], law, N=20, horizon=2.5, X0=X0s, u0_nodes=u0, samples=7,
                      scheme=scheme, dt=0.05)
    assert np.array_equal(direct.X, first.X)


def test_prepared_run_checks_shapes() -> None:
    pr = prepare([FP], Law.UNQUANTIZED, N=10, horizon=1.0)
    with pytest.raises(ValueError, match="u0_nodes"):
        pr.run(X0[None, :], np.zeros((1, 10)))
    with pytest.raises(ValueError, match="plant_of"):
        pr.run(X0[None, :], np.zeros((1, 11)), plant_of=np.array([1]))
