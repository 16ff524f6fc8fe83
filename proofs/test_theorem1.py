"""Theorem 1 (and Theorem 2): the steps that chain Lemmas 1-4, and the final bound.

The last step (eq. expAt0) needs e^{|A| t0} <= Mbar3 (|X0| + ||u0||); t0 >= 0 makes the left side
>= 1, so it fails whenever Mbar3 N0 < 1 (small initial conditions, where the event fires at
t0 = 0).  Then the printed bound gamma N0^p (p > 2) is below N0 = |X(0)| + ||u(0)|| at t = 0:
the theorem's estimate fails at t = 0.  Minimal case: the paper's plant with the parameters of
examples/paper_theorem1_holds.json and X0 = (1e-11, 0), u0 = 0 (gamma = 1.7e11 and p = 2.17 there, so any N0 < 2.6e-10 fails; checked rigorously with the
constants of certify check).
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import sympy as sp

from certify.check import run_check
from certify.spec.reader import parse_plant_bytes

M1, M2, M0, M, mu, Om, T, t, t0, nA, N0, Mb3, g, p = sp.symbols(
    "M1 M2 M0 M mu Omega T t t0 normA N0 Mbar3 gamma p", positive=True)
ROOT = Path(__file__).resolve().parents[1]


def test_lemma1_gives_hyplemma2() -> None:
    # |X|+||w|| <= M1 (|X|+||u||) <= M1 M Mbar mu = M2 M mu/(1+M0) by eq. (M)
    Mbar = M2 / (M1 * (1 + M0))
    assert sp.simplify(M1 * M * Mbar * mu - M2 * M * mu / (1 + M0)) == 0


def test_lemma3_gives_hyplemma4input() -> None:
    # Theorem 2: |X|+||u|| <= M Mbar mu / M3 (bound_in_time_t0input) gives hyplemma4input
    M3 = sp.symbols("M3", positive=True)
    Mbar = M2 / (M1 * (1 + M0))
    assert sp.simplify(M1 * M * Mbar * mu / M3 - M2 * M * mu / ((1 + M0) * M3)) == 0


def test_geometric_decay_between_switches() -> None:
    # for t in (t0+(i-1)T, t0+iT]: Omega^{i-1} <= Omega^{(t-t0)/T} / Omega since (t-t0)/T <= i and
    # Omega < 1; checked at the worst point t = t0 + iT and by monotonicity in t
    i = sp.symbols("i", positive=True, integer=True)
    worst = (Om ** ((t - t0) / T) / Om).subs(t, t0 + i * T)
    assert sp.simplify(worst - Om ** (i - 1)) == 0
    assert sp.simplify(sp.diff(Om ** ((t - t0) / T), t) - sp.log(Om) / T * Om ** ((t - t0) / T)) \
        == 0  # log(Omega) < 0: decreasing


def test_expAt0_needs_Mbar3_N0_at_least_1() -> None:
    # t0 <= (1/|A|) ln(Mbar3 N0) gives e^{|A| t0} <= Mbar3 N0 only through the log; with t0 >= 0
    # the left side is >= 1, so for Mbar3 N0 < 1 the inequality is false (t0 = 0: 1 <= Mbar3 N0)
    lhs_at_0 = sp.exp(nA * 0)
    assert lhs_at_0 == 1
    assert (lhs_at_0 <= (Mb3 * N0).subs({Mb3: sp.Rational(1, 2), N0: 1})) is sp.false
    # the corrected step: e^{|A| t0} <= max(1, Mbar3 N0)
    assert sp.Max(1, Mb3 * N0).subs({Mb3: sp.Rational(1, 2), N0: 1}) == 1


def test_printed_bound_fails_at_t0_for_small_initial_conditions() -> None:
    # p > 1: gamma N0^p < N0 as soon as N0 < gamma^{-1/(p-1)}
    ratio = g * N0 ** (p - 1)  # gamma N0^p / N0, increasing in N0
    assert sp.simplify(sp.powdenest(ratio.subs(N0, g ** (-1 / (p - 1))), force=True) - 1) == 0
    # rigorous minimal case with certify's constants (balls), Theorem 1 certified
    doc = json.loads((ROOT / "examples" / "paper_theorem1_holds.json").read_text())
    doc["initial"] = {"X0": ["1e-11", 0], "u0": 0}
    r = run_check(parse_plant_bytes(json.dumps(doc).encode(), "<small N0>"))
    assert r.verdict.value == "certified"
    bound, n0 = r.constants["bound_paper_t0"], r.constants["norm_initial"]
    assert bound.upper is not None and n0.lower is not None and r.constants["p"].lower is not None
    assert r.constants["p"].lower > 2
    assert n0.lower <= Fraction(1, 10**11) <= n0.upper  # a ball around N0 = 1e-11
    # |X(0)| + ||u(0)|| = N0 > gamma N0^p: the printed estimate is false at t = 0
    assert bound.upper < n0.lower
