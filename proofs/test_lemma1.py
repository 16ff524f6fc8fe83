"""Lemma 1 (and Lemma 3) and eq. (equivalence): algebra with sympy, bounds numerically."""

from __future__ import annotations

import numpy as np
import scipy.linalg
import sympy as sp

nA, nB, nK, nF, D, t, X0, U0, N0, mu0, M, Mbar, Dl, tau = sp.symbols(
    "normA normB normK normF D t X0 U0 N0 mu0 M Mbar Delta tau", positive=True)


def test_normXt0_coefficient() -> None:
    # |X(t)| <= e^{|A|t}|X0| + |B| ||u0|| int_0^{min(t,D)} e^{|A|(t-s)} ds
    #        <= e^{|A|t}(|X0| + D|B| ||u0||) <= Mbar1 e^{|A|t}(|X0| + ||u0||), Mbar1 = 1 + D|B|
    e = sp.exp(nA * t)
    gap = (1 + D * nB) * e * (X0 + U0) - e * (X0 + D * nB * U0)
    assert sp.simplify(gap - e * (D * nB * X0 + U0)) == 0  # >= 0
    # normX0t0 adds ||u(t)|| <= ||u0|| and uses e^{|A|t} >= 1 (t >= 0)
    gap2 = (1 + D * nB) * e * (X0 + U0) - (e * (X0 + D * nB * U0) + U0)
    assert sp.simplify(gap2 - (e * D * nB * X0 + (e - 1) * U0)) == 0


def test_normX0t0_on_the_paper_open_loop() -> None:
    # checked numerically: the exact open-loop solution of the paper's plant (U = 0, u0 = 10)
    A = np.array([[-1.0, 1.0], [0.0, 1.0]])
    B = np.array([0.0, 1.0])
    X0v, u0, Dv = np.array([10.0, 0.0]), 10.0, 1.0
    nAv = np.linalg.norm(A, 2)
    for tv in np.linspace(0, 3, 301):
        m = min(tv, Dv)
        # closed form: e^{Ar} = [[e^-r, sinh r], [0, e^r]], so
        # int_0^m e^{A(t-s)} B u0 ds = u0 (cosh t - cosh(t-m), e^t - e^(t-m))
        X = np.array([np.exp(-tv) * X0v[0] + np.sinh(tv) * X0v[1], np.exp(tv) * X0v[1]])
        X = X + u0 * np.array([np.cosh(tv) - np.cosh(tv - m), np.exp(tv) - np.exp(tv - m)])
        assert np.allclose(scipy.linalg.expm(A * tv)[0, 1], np.sinh(tv))  # the closed form
        unorm = u0 if tv < Dv else 0.0
        lhs = np.linalg.norm(X) + unorm
        rhs = (1 + Dv * np.linalg.norm(B)) * np.exp(nAv * tv) * (np.linalg.norm(X0v) + u0)
        assert lhs <= rhs * (1 + 1e-12)  # float rounding only


def test_t0_bound() -> None:
    # mu(t) >= Mbar1 e^{2|A|t} mu0 on [(j-1)tau, j tau] (j tau >= t), so by normX0t0
    # (|X|+||u||)/mu <= e^{-|A|t} N0/mu0, which is <= M Mbar - 2 Delta from eq. (t0) on
    sol = sp.solve(sp.Eq(sp.exp(-nA * t) * N0 / mu0, M * Mbar - 2 * Dl), t)
    assert len(sol) == 1
    assert sp.simplify(sol[0] - sp.log(N0 / (mu0 * (M * Mbar - 2 * Dl))) / nA) == 0
    # monotone: the ratio bound decreases in t
    assert sp.simplify(sp.diff(sp.exp(-nA * t) * N0 / mu0, t) + nA * sp.exp(-nA * t) * N0 / mu0) == 0


def test_Mbar_le_1() -> None:
    # Lemma 1 uses Mbar <= 1: M2 <= 1 <= M1 and M0 > 0
    M1 = nK * sp.exp(nA * D) * sp.Max(1, D * nB) + 1
    M2 = 1 / (nK * sp.exp(nF * D) * sp.Max(1, D * nB) + 1)
    M0 = sp.symbols("M0", positive=True)
    Mb = M2 / (M1 * (1 + M0))
    assert sp.simplify(1 / Mb - (1 + M0) * M1 / M2) == 0
    assert ((1 + M0) * M1 / M2 - 1).subs({nK: 1, nA: 1, D: 1, nB: 1, nF: 1, M0: sp.Rational(1, 100)}) > 0
    assert sp.simplify(M1 - 1 - nK * sp.exp(nA * D) * sp.Max(1, D * nB)) == 0  # M1 > 1
    assert sp.simplify(1 / M2 - 1 - nK * sp.exp(nF * D) * sp.Max(1, D * nB)) == 0  # M2 < 1


def test_equivalence_coefficients() -> None:
    # |w(x)| <= ||u|| + |K| e^{|A|D} D|B| ||u|| + |K| e^{|A|D} |X|, so
    # |X| + ||w|| <= (1 + |K|e^{|A|D})|X| + (1 + |K|e^{|A|D} D|B|)||u|| <= M1 (|X| + ||u||)
    c = nK * sp.exp(nA * D)
    m = sp.Max(1, D * nB)
    M1 = c * m + 1
    for xs, us in ((X0, U0),):
        gap = M1 * (xs + us) - ((1 + c) * xs + (1 + c * D * nB) * us)
        assert sp.simplify(gap - (c * (m - 1) * xs + c * (m - D * nB) * us)) == 0  # each >= 0


def test_equivalence_on_the_paper_plant_numerically() -> None:
    # checked numerically: ||(X, w)|| / ||(X, u)|| <= M1 and ||(X, u)|| <= ||(X, w)|| / M2 for
    # random (X, u) on a grid; w from eq. (backstepping_direct_transformation) by quadrature
    rng = np.random.default_rng(3)
    A = np.array([[-1.0, 1.0], [0.0, 1.0]])
    B = np.array([0.0, 1.0])
    K = np.array([0.0, -3.0])
    Dv, N = 1.0, 201
    xs = np.linspace(0, Dv, N)
    nAv, nFv = np.linalg.norm(A, 2), np.linalg.norm(A + np.outer(B, K), 2)
    M1 = np.linalg.norm(K) * np.exp(nAv * Dv) * max(1, Dv) + 1
    M2 = 1 / (np.linalg.norm(K) * np.exp(nFv * Dv) * max(1, Dv) + 1)
    kern = np.array([K @ scipy.linalg.expm(A * r) @ B for r in xs])
    keA = np.array([K @ scipy.linalg.expm(A * r) for r in xs])
    for _ in range(20):
        X = rng.normal(size=2)
        u = rng.normal(size=N)
        w = np.array([u[i] - np.trapezoid(kern[i::-1] * u[: i + 1], xs[: i + 1]) - keA[i] @ X
                      for i in range(N)])
        nxu = np.linalg.norm(X) + np.abs(u).max()
        nxw = np.linalg.norm(X) + np.abs(w).max()
        assert nxw <= M1 * nxu * (1 + 1e-6) and M2 * nxu <= nxw * (1 + 1e-6)


def test_printed_M1_M2_of_the_example_are_not_eq_M1_M2() -> None:
    # Section 5 prints M1 = 4.5 and M2 = 0.2; eqs. (M1), (M2) with the induced 2-norms give
    # about 16.13 and 0.0327 (proposed erratum; the checker re-derives the certified values)
    A = np.array([[-1.0, 1.0], [0.0, 1.0]])
    F = np.array([[-1.0, 1.0], [0.0, -2.0]])
    M1 = 3 * np.exp(np.linalg.norm(A, 2)) + 1
    M2 = 1 / (3 * np.exp(np.linalg.norm(F, 2)) + 1)
    assert abs(M1 - 16.1295) < 1e-3 and abs(M2 - 0.0327087) < 1e-6
    assert abs(M1 - 4.5) > 10 and abs(M2 - 0.2) > 0.15
