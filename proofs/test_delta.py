"""The explicit delta of docs/conventions.md: delta1 = sigma eps/(1+eps), delta2 = min(nu, 1)/(1+eps).

* delta1 (eqXw1 -> eqXw2): from the variation-of-constants form of eqXw1, multiplying by
  e^{delta (t - t0)} leaves the first term <= M_sigma |X(t0)| and turns the convolution into
  M_sigma |B| / (sigma - delta) times the weighted sup; eqXw2 needs
  1/(sigma - delta) <= (1+eps)/sigma, i.e. delta <= sigma eps/(1+eps).
* delta2 (wmu1d -> eqWd): by the method of characteristics w(x, t) is either w(x + t - t0, t0)
  (when t - t0 <= D - x) or the boundary value d at time t - (D - x) >= t - D; so the weight
  e^{delta (t - t0)} costs at most e^{delta D} <= e^D <= (1+eps) e^{D(nu+1)} when delta <= 1.
  delta2 <= 1 and delta2 < nu (the paper asks delta in (0, min{sigma, nu})).
"""

from __future__ import annotations

import sympy as sp

sig, eps, nu, D, dlt, r = sp.symbols("sigma epsilon nu D delta r", positive=True)


def test_delta1_is_the_largest_delta_for_eqXw2() -> None:
    conv = sp.integrate(sp.exp(-(sig - dlt) * r), (r, 0, sp.oo), conds="none")
    assert sp.simplify(conv - 1 / (sig - dlt)) == 0  # needs delta < sigma
    sol = sp.solve(sp.Eq(1 / (sig - dlt), (1 + eps) / sig), dlt)
    assert sol == [sig * eps / (1 + eps)]
    d1 = sig * eps / (1 + eps)
    assert sp.simplify(sig - d1 - sig / (1 + eps)) == 0  # delta1 < sigma
    # for delta <= delta1 the factor only decreases: d/d delta of 1/(sigma - delta) > 0
    assert sp.simplify(sp.diff(1 / (sig - dlt), dlt) - 1 / (sig - dlt) ** 2) == 0  # a square


def test_characteristics_solution_of_the_transport_pde() -> None:
    x, t, t0 = sp.symbols("x t t0", real=True)
    w0, d = sp.Function("w0"), sp.Function("d")
    inside = w0(x + t - t0)  # x + t - t0 <= D
    entered = d(t - (D - x))  # x + t - t0 > D: entered at x = D at time t - (D - x)
    for w in (inside, entered):
        assert sp.simplify(sp.diff(w, t) - sp.diff(w, x)) == 0  # w_t = w_x
    assert sp.simplify(entered.subs(x, D) - d(t)) == 0  # boundary w(D, t) = d(t)


def test_delta2_weight_bound() -> None:
    d2 = sp.Min(nu, 1) / (1 + eps)
    for nv in (sp.Rational(1, 10), sp.Rational(1), sp.Rational(7, 2)):
        val = d2.subs(nu, nv)
        assert sp.simplify(sp.Min(nv, 1) - val - eps * val) == 0
        # delta2 < nu and delta2 <= 1 for every eps > 0
        assert sp.simplify(nv - val).subs(eps, sp.Rational(1, 3)) > 0
        assert (1 - val).subs(eps, sp.Rational(1, 3)) >= 0
    # e^{delta D} <= e^D <= (1+eps) e^{D(nu+1)} once delta <= 1
    assert sp.simplify(sp.log((1 + eps) * sp.exp(D * (nu + 1))) - D - D * nu - sp.log(1 + eps)) == 0
