"""Machine checks behind the upper bound of ``certify tune`` (proofs/tuning-bound.md).

Monotonicity of every term of C0, C1 (hence of M0, eq. M0) in phi, varphi1, epsilon, M_sigma,
of phi and varphi1 (eq. phi and psy) in lambda, epsilon, nu; the threshold (conditionMDelta,
conditionMDeltainput) and Omega (eq. Omega) in lambda and M0; the rate identity
|ln Omega| / T = delta L / (L + ln(1 + M0)), L = -ln Omega (eq. T); and the limits as
lambda -> oo.  A derivative is proved positive by writing phi = 1/(1+s), varphi1 = 1/(1+w)
(s, w > 0 cover phi, varphi1 in (0, 1)) and showing that, as a rational function of positive
symbols, its numerator and denominator have only positive coefficients.
"""

from __future__ import annotations

import sympy as sp

lam, eps, nu, D, m, b, sig = sp.symbols("lambda epsilon nu D M_sigma B sigma", positive=True)
s, w, E, L, c, dl = sp.symbols("s w E L c delta", positive=True)  # E stands for e^D >= 1
phi_s = 1 / (1 + s)
v_w = 1 / (1 + w)


def _positive(expr: sp.Expr, symbols: tuple[sp.Symbol, ...]) -> bool:
    """True when expr is a ratio of polynomials in positive symbols with positive coefficients
    (then expr > 0 for all positive values)."""
    num, den = sp.fraction(sp.together(sp.expand(expr)))
    for part in (num, den):
        poly = sp.Poly(sp.expand(part), *symbols)
        if not all(co > 0 for co in poly.coeffs()):
            return False
    return True


def _terms(phi: sp.Expr, v: sp.Expr, ms: sp.Expr) -> dict[str, sp.Expr]:
    inv = 1 / ((1 - phi) * (1 - v))
    return {"C0a": inv * E, "C0b": inv * phi * m, "C1a": m / (1 - v),
            "C1b": (1 + eps) * inv * E * ms}


def test_every_M0_term_increases_in_phi_varphi1_eps_and_M_sigma() -> None:
    p, v, ms = sp.symbols("phi varphi1 ms", positive=True)
    syms = (s, w, E, m, eps, sp.Symbol("ms", positive=True))
    for name, t in _terms(p, v, ms).items():
        for x in (p, v, eps, m, ms):
            d = sp.diff(t, x)
            if d == 0:
                continue
            d = d.subs({p: phi_s, v: v_w})
            assert _positive(d, syms), (name, x)


def test_phi_and_varphi1_monotone() -> None:
    phi = (1 + eps) * sp.exp(D * (nu + 1)) / (1 + lam)
    assert sp.simplify(sp.diff(phi, eps) / phi - 1 / (1 + eps)) == 0  # > 0
    assert sp.simplify(sp.diff(phi, nu) / phi - D) == 0  # > 0
    assert sp.simplify(sp.diff(phi, lam) / phi + 1 / (1 + lam)) == 0  # < 0
    p, ms = sp.symbols("phi ms", positive=True)
    varphi1 = (1 + eps) * p * ms / (1 - p)
    for x in (p, eps, ms):
        d = sp.diff(varphi1, x).subs(p, phi_s)
        assert _positive(d, (s, eps, ms)), x


def test_varphi1_lt_1_is_the_reparametrization_constraint() -> None:
    # varphi1 < 1 with phi < 1  <=>  phi (1 + (1+eps) ms) < 1  (optimize.py's lambda)
    p, ms = sp.symbols("phi ms", positive=True)
    lhs = (1 + eps) * p * ms - (1 - p)  # (1 - phi)(varphi1 - 1)
    assert sp.expand(lhs - (p * (1 + (1 + eps) * ms) - 1)) == 0


def test_threshold_and_Omega_monotone_in_lambda_and_M0() -> None:
    M0, M1, M2, M3, Dp, M = sp.symbols("M0 M1 M2 M3 Delta_P M", positive=True)
    thr2 = M2 / (M3 * (1 + lam) * (1 + M0) ** 2)
    thr1_branches = (M2 / ((1 + M0) * M3 * (1 + lam) * (1 + M0)), M2 / ((1 + M0) * 2 * M1))
    Omega = (1 + lam) * (1 + M0) ** 2 * Dp * M3 / (M2 * M)
    syms = (lam, M0, M1, M2, M3, Dp, M)
    for x in (lam, M0):
        assert _positive(-sp.diff(thr2, x), syms)
        assert _positive(sp.diff(Omega, x), syms)
        for br in thr1_branches:  # a max of increasing terms in the denominator
            d = sp.diff(br, x)
            assert d == 0 or _positive(-d, syms)


def test_rate_identity_and_monotonicity() -> None:
    Om, M0 = sp.symbols("Omega M0", positive=True)
    T = -sp.log(Om / (1 + M0)) / dl  # eq. (T)
    rate = -sp.log(Om) / T
    ident = dl * (-sp.log(Om)) / (-sp.log(Om) + sp.log(1 + M0))
    assert sp.simplify(sp.expand_log(rate - ident, force=True)) == 0
    f = dl * L / (L + c)  # c = ln(1 + M0) > 0
    assert _positive(sp.diff(f, L), (dl, L, c))
    assert _positive(-sp.diff(f, c), (dl, L, c))
    assert _positive(sp.diff(f, dl), (dl, L, c))


def test_delta_bounded_by_sigma_over_1_plus_sigma() -> None:
    # min(sigma eps, 1)/(1+eps): increasing below eps = 1/sigma, decreasing above
    d1 = sig * eps / (1 + eps)
    d2 = 1 / (1 + eps)
    assert _positive(sp.diff(d1, eps), (sig, eps))
    assert _positive(-sp.diff(d2, eps), (eps,))
    assert sp.simplify(d1.subs(eps, 1 / sig) - sig / (1 + sig)) == 0
    assert sp.simplify(d2.subs(eps, 1 / sig) - sig / (1 + sig)) == 0


def test_limits_as_lambda_to_infinity() -> None:
    ms = m * b / sig
    phi = (1 + eps) * sp.exp(D * (nu + 1)) / (1 + lam)
    varphi1 = (1 + eps) * phi * ms / (1 - phi)
    assert sp.limit(phi, lam, sp.oo) == 0
    assert sp.limit(varphi1, lam, sp.oo) == 0
    t = _terms(phi, varphi1, ms)
    M0_inf = sp.Max(sp.limit(t["C0a"], lam, sp.oo), sp.limit(t["C0b"], lam, sp.oo)) + sp.Max(
        sp.limit(t["C1a"], lam, sp.oo), sp.limit(t["C1b"], lam, sp.oo))
    assert sp.simplify(M0_inf - (E + sp.Max(m, (1 + eps) * E * ms))) == 0
    # so the threshold ~ 1/lambda -> 0 and Omega ~ lambda -> oo: the sup is at a finite lambda
    M2, M3 = sp.symbols("M2 M3", positive=True)
    assert sp.limit(M2 / (M3 * (1 + lam) * (1 + M0_inf) ** 2), lam, sp.oo) == 0
