"""The simulator against a plain, independent reference written here.

Unquantized predictor feedback U(t) = K (e^{AD} X(t) + int_0^D e^{A(D-y)} B u(y,t) dy) makes
U(t - D) = K X(t) for t >= D (the predictor is exact), so the reference is
X(t) = X_ol(t) on [0, D] (open loop driven by u(0,t) = u0(t), solved by scipy's solve_ivp
at rtol 1e-11) and X(t) = e^{(A+BK)(t-D)} X(D) afterwards (scipy expm).  Nothing of certify's
simulator (step matrices, quadrature, numba kernels) is used.

Tolerance: the characteristics scheme is second order, so its error at N cells is about
C (D/N)^2; we assert the error at N = 400 is below 1e-2 max(1, e^{|A|D}/100) of the
trajectory's size (observed
C up to ~30 (D/N)^-2-units for kinked sampled u0 and non-normal A: 2e-3 at N = 400) and, the
real test, at most 0.3 of the error at N = 100 (second order gives 1/16, observed 0.25; 0.3
leaves room for the rounding floor and the start-up of the quadrature).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from certify.laws.registry import Law
from certify.simulate.from_plant import simulate_plant
from certify.strategies import plant_docs, plant_from_doc

PLANTS = plant_docs(n=None).filter(lambda d: Fraction(d["D"]) >= Fraction(1, 4))


def _u0(doc):
    """u0 as a float function of x (constant / samples / expression by the grammar)."""
    from certify.simulate.discretize import sample_u0

    plant = plant_from_doc(doc)
    D = float(plant.D)
    xs = np.linspace(0.0, D, 4001)
    us = sample_u0(plant, xs)
    return lambda x: float(np.interp(x, xs, us))


def _reference(doc, t: np.ndarray) -> np.ndarray:
    A = np.array([[float(Fraction(x)) for x in r] for r in doc["A"]])
    B = np.array([float(Fraction(x)) for x in doc["B"]])
    K = np.array([float(Fraction(x)) for x in doc["K"]])
    D = float(Fraction(doc["D"]))
    X0 = np.array([float(Fraction(x)) for x in doc["initial"]["X0"]])
    u0 = _u0(doc)
    sol = solve_ivp(lambda s, x: A @ x + B * u0(s), (0.0, D), X0, rtol=1e-11, atol=1e-14,
                    dense_output=True, max_step=D / 200)
    XD = sol.y[:, -1]
    out = np.empty((len(t), len(X0)))
    for i, ti in enumerate(t):
        out[i] = sol.sol(ti) if ti <= D else expm((A + np.outer(B, K)) * (ti - D)) @ XD
    return out


@given(PLANTS)
def test_unquantized_law_matches_the_closed_form_reference(doc) -> None:
    plant = plant_from_doc(doc)
    D = float(plant.D)
    errs = []
    for N in (100, 400):
        tr = simulate_plant(plant, Law.UNQUANTIZED, N=N, horizon=3 * D, samples=31)
        ref = _reference(doc, tr.t)
        size = max(1e-300, float(np.max(np.linalg.norm(ref, axis=1))))
        errs.append(float(np.max(np.linalg.norm(tr.X[0] - ref, axis=1))) / size)
    # the predictor integrates e^{A(D - y)}: the scheme's error constant grows like e^{|A| D}
    # (observed 1.1e-2 at N = 400 for A = 2, D = 2.9, e^{|A|D} = 330)
    grow = max(1.0, float(np.exp(np.linalg.norm(
        np.array([[float(Fraction(x)) for x in r] for r in doc["A"]]), 2) * D)) / 100.0)
    assert errs[1] <= 1e-2 * grow, errs
    assert errs[1] <= 0.3 * errs[0] or errs[1] <= 1e-9, errs
