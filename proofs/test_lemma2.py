"""Lemma 2 (and Lemma 4): the algebraic steps of the proof, with sympy.

Symbols are positive reals; "phi < 1" etc. are imposed where the proof assumes them.
"""

from __future__ import annotations

import sympy as sp

lam, eps, nu, D, Ms, sig, nB, Delta, M, M2, M3, mu, N = sp.symbols(
    "lambda epsilon nu D M_sigma sigma normB Delta M M2 M3 mu N", positive=True)
M0 = sp.symbols("M0", positive=True)
ms = Ms / sig * nB
phi = (1 + eps) / (1 + lam) * sp.exp(D * (nu + 1))  # eq. (phi and psy)
varphi1 = (1 + eps) / (1 - phi) * phi * ms  # eq. (phi and psy)
Omega = (1 + lam) * (1 + M0) ** 2 * Delta * M3 / (M2 * M)  # eq. (Omega)
delta = sp.symbols("delta", positive=True)
T = -sp.log(Omega / (1 + M0)) / delta  # eq. (T)


def test_T_gives_exp_minus_delta_T() -> None:
    # (T) gives e^{-delta T} = Omega/(1+M0); the "M0 e^{-delta T} = Omega/(1+M0)" is not
    # an identity (it would need M0 = 1) ...
    assert sp.simplify(sp.exp(-delta * T) - Omega / (1 + M0)) == 0
    assert sp.simplify(M0 * sp.exp(-delta * T) - Omega / (1 + M0)) != 0
    # ... and what the proof of Lemma 2 needs (norm_X_u1 at t0+T with hyplemma2 gives
    # norm_X_u_T) is M0 e^{-delta T} <= Omega, which follows: Omega - M0 e^{-delta T} = Omega/(1+M0)
    assert sp.simplify(Omega - M0 * sp.exp(-delta * T) - Omega / (1 + M0)) == 0


def test_Omega_turns_the_quantization_error_into_a_gain() -> None:
    # under (condition), Omega M2 M mu/(1+M0)^2 <= |X|+||w|| =: N, so mu <= (1+M0)^2 N/(Omega M2 M)
    # and |d| <= M3 Delta mu <= M3 Delta (1+M0)^2/(Omega M2 M) N = N/(1+lambda) by eq. (Omega)
    mu_max = (1 + M0) ** 2 * N / (Omega * M2 * M)
    assert sp.simplify(M3 * Delta * mu_max - N / (1 + lam)) == 0
    # the left end of (condition) is exactly where mu = mu_max
    assert sp.simplify((Omega * M2 * M * mu / (1 + M0) ** 2).subs(mu, mu_max) - N) == 0


def test_small_gain2_is_equivalent_to_varphi1_lt_1() -> None:
    # (1 - phi)(1 - varphi1) = 1 - phi (ms (1+eps) + 1) = 1 - lhs(small_gain2); with phi < 1 the
    # signs agree, so small_gain2 <=> varphi1 < 1
    lhs2 = (1 + eps) / (1 + lam) * sp.exp(D * (nu + 1)) * (ms * (eps + 1) + 1)  # eq. small_gain2
    assert sp.simplify((1 - phi) * (1 - varphi1) - (1 - lhs2)) == 0
    # and small_gain2 implies small_gain1 (phi < 1): lhs2 - phi = phi ms (1+eps) > 0
    assert sp.simplify(lhs2 - phi - phi * ms * (1 + eps)) == 0


def test_small_gain_is_the_limit_of_small_gain2() -> None:
    lhs = sp.exp(D) / (1 + lam) * (ms + 1)  # eq. (small_gain)
    h = (1 + eps) / (1 + lam) * sp.exp(D * (nu + 1)) * (ms * (eps + 1) + 1)
    assert sp.simplify(h.subs({eps: 0, nu: 0}) - lhs) == 0  # h(0, 0) = lhs < 1, h continuous


def test_normw1_and_normX1_from_norm_x_w_and_normw() -> None:
    # worst case of the two linear inequalities |X| <= Ms X0 + c W, W <= a + b |X| (W, |X| the
    # weighted sups): solve as equalities
    X0, W0, Xs, Ws = sp.symbols("X0 W0 Xs Ws", positive=True)
    c = (1 + eps) * ms
    a_ = sp.exp(D) * W0 / (1 - phi)
    b_ = phi / (1 - phi)
    sol = sp.solve([sp.Eq(Xs, Ms * X0 + c * Ws), sp.Eq(Ws, a_ + b_ * Xs)], [Xs, Ws], dict=True)[0]
    normw1 = sp.exp(D) * W0 / ((1 - phi) * (1 - varphi1)) + phi * Ms * X0 / ((1 - phi) * (1 - varphi1))
    normX1 = Ms * X0 / (1 - varphi1) + (1 + eps) * sp.exp(D) * ms * W0 / ((1 - phi) * (1 - varphi1))
    assert sp.simplify(sol[Ws] - normw1) == 0
    assert sp.simplify(sol[Xs] - normX1) == 0


def test_M0_dominates_the_sum() -> None:
    # alpha W0 + beta X0 <= max(alpha, beta)(X0 + W0): C0, C1 of the proof, M0 = C0 + C1
    al, be, X0, W0 = sp.symbols("alpha beta X0 W0", positive=True)
    for big, small in ((al, be), (be, al)):
        gap = sp.Max(al, be) * (X0 + W0) - (al * W0 + be * X0)
        assert sp.simplify(gap.subs(big, small + sp.Symbol("g", positive=True))).is_positive


def test_max_term_and_next_interval() -> None:
    # forMaxTerm: M0 e^{-delta(t-t0)} M2 M mu/(1+M0) <= M2 M mu because M0/(1+M0) < 1
    assert sp.simplify(1 - M0 / (1 + M0) - 1 / (1 + M0)) == 0
    # at t0+T the bound Omega M2 M mu/(1+M0) is hyplemma2 for the next interval with mu -> Omega mu
    nxt = (M2 * M * mu / (1 + M0)).subs(mu, Omega * mu)
    assert sp.simplify(nxt - Omega * M2 * M * mu / (1 + M0)) == 0
