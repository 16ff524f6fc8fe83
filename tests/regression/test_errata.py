"""Each erratum of proofs/errata.md, shown on its minimal case with the rigorous backend."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
from flint import arb, ctx

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import verify_bytes
from certify.numeric.balls import ball, lt
from certify.numeric.truth import Truth
from certify.result import Verdict
from certify.spec.reader import parse_plant_bytes, read_plant

PAPER = "examples/paper_as_printed.json"
GOOD = "examples/paper_theorem1_holds.json"


def _doc(path: str) -> dict:
    with open(path) as fh:
        return json.load(fh)


def _plant(doc: dict):
    return parse_plant_bytes(json.dumps(doc).encode(), "errata.json")


def test_E1_M_sigma_half_fails_at_t0_and_true_sup_is_sqrt2() -> None:
    r = run_check(read_plant(PAPER))
    eb = r.check("exp_bound")
    assert eb.verdict is Truth.FALSE
    # the margin M_sigma - sup is at most 0.5 - 1 < 0 (t = 0 already violates it)
    assert eb.margin_upper is not None and eb.margin_upper <= Fraction(-1, 2)
    doc = _doc(PAPER)
    doc["design"]["M_sigma"] = "auto"
    r2 = run_check(_plant(doc))
    ms = r2.params["M_sigma"]
    # auto M_sigma: a certified upper bound within 1e-5 of sqrt(2), the supremum as t -> inf
    # (the headroom auto_M_sigma leaves an approached-only sup so that verify re-proves it)
    with ctx.workprec(128):
        s2 = arb(2).sqrt()
        assert lt(s2, ball(ms)) is Truth.TRUE
        assert lt(ball(ms), s2 * (1 + ball(Fraction(11, 10**6)))) is Truth.TRUE


def test_E2_printed_M1_M2_Mbar_are_not_the_formulas() -> None:
    r = run_check(read_plant(PAPER))
    M1, M2 = r.constants["M1"], r.constants["M2"]
    assert M1.lower is not None and M1.lower > Fraction(16)  # printed: 4.5
    assert M2.upper is not None and M2.upper < Fraction(33, 1000)  # printed: 0.2
    # Mbar = M2 / (M1 (1 + M0)) <= M2 / M1, so certify's enclosures put it far below the
    # printed 0.6 (this bound holds for any M0 >= 0, i.e. whatever M_sigma is used)
    mb = r.constants["Mbar"]
    assert mb.upper is not None and M2.upper is not None and M1.lower is not None
    assert mb.upper <= M2.upper / M1.lower < Fraction(6, 10) / 100
    doc = _doc(PAPER)
    doc["design"]["M_sigma"] = "auto"
    mbar = run_check(_plant(doc)).constants["Mbar"]
    assert mbar.upper is not None and mbar.upper < Fraction(1, 1000)


def test_E3_paper_quantizer_far_too_coarse_for_its_theorem() -> None:
    doc = _doc(PAPER)
    for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu"):
        doc["design"][k] = "auto"
    r = run_check(_plant(doc))
    assert r.verdict is Verdict.NOT_CERTIFIED
    assert r.check("delta_over_M").verdict is Truth.FALSE
    thr = r.constants["threshold"]
    assert thr.upper is not None and thr.upper < Fraction(1, 10**4)  # Delta/M = 1/100 printed


def test_E4_printed_bound_fails_at_t0_for_small_initial_conditions() -> None:
    doc = _doc(GOOD)
    # gamma ~ 1.7e11 and p ~ 2.18 here, so gamma N0^p < N0 once N0 < gamma^(-1/(p-1)) ~ 3e-10
    doc["initial"] = {"X0": ["1e-12", 0], "u0": 0}
    r = run_check(_plant(doc))
    assert r.verdict is Verdict.CERTIFIED
    bound, n0 = r.constants["bound_paper_t0"], r.constants["norm_initial"]
    # gamma N0^p < N0 = |X(0)| + ||u(0)||: the printed bound is violated at t = 0
    assert bound.upper is not None and n0.lower is not None and bound.upper < n0.lower
    corrected = r.constants["bound_coefficient"]
    assert corrected.lower is not None and corrected.lower >= n0.upper


def test_E5_A_zero_is_not_covered() -> None:
    doc = {
        "format": "certify/plant@1", "name": "integrator", "A": [[0]], "B": [1], "K": [-1],
        "D": 1, "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-12"},
        "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": 1},
        "initial": {"X0": [1000], "u0": 0},
    }
    r = run_check(_plant(doc))
    assert r.check("norm_A_positive").verdict is Truth.FALSE
    assert r.verdict is Verdict.NOT_CERTIFIED
    assert not r.constants["gamma"].meaningful


def test_E6_P1_with_the_step_fails_for_the_pair() -> None:
    """For eq. quantizer_simus with step Delta and n = 2, P1 with constant Delta fails:
    X = (-Delta/2, -Delta/2), u = -Delta/2 gives an error of (sqrt 2 + 1) Delta / 2."""
    from certify.laws.quantizer import estimate_q

    doc = _doc(PAPER)
    M, Delta = float(Fraction(doc["quantizer"]["M"])), float(Fraction(doc["quantizer"]["Delta"]))
    # certify's own quantizer (the simulator's eq. quantizer_simus, usual floor) at the case
    x, u = np.array([-Delta / 2, -Delta / 2]), -Delta / 2
    qx = np.array([estimate_q(float(h), M, Delta, False, 0.0) for h in x])
    err = float(np.linalg.norm(qx - x)) + abs(estimate_q(u, M, Delta, False, 0.0) - u)
    # the error is (sqrt 2 + 1) Delta / 2 = 1.207 Delta; the 0.2 Delta margin dwarfs rounding
    assert err > 1.2 * Delta
    r = run_check(read_plant(PAPER))
    dp = r.constants["Delta_P"]
    # certify's P1 constant covers this worst case and is tight on it (rel. 1e-12: float error)
    assert dp.lower is not None and dp.upper is not None
    assert float(dp.lower) > Delta and abs(float(dp.upper) - err) <= 1e-12 * err


def test_E7_printed_Omega_and_T_cannot_come_from_eq_Omega() -> None:
    """With the printed lambda = 12, Delta/M = 1/100 and even the printed M2 = 0.2 and M0 = 0,
    eq. (Omega) gives Omega >= 13 * 0.01 * M3 / 0.2 > 19 (M3 = 30.259 by eq. M3), not 0.63."""
    r = run_check(read_plant(PAPER))
    M3 = r.constants["M3"]
    assert M3.lower is not None
    omega_floor = Fraction(13) * Fraction(1, 100) * M3.lower / Fraction(2, 10)
    assert omega_floor > 19
    assert r.constants["Omega"].lower is not None and r.constants["Omega"].lower > 1


def _simulate_json(capsys, *argv: str) -> dict:
    from certify.cli.main import main

    rc = main(["simulate", PAPER, "--law", "switched", "--as-printed", "--format", "json", *argv])
    out = capsys.readouterr().out
    assert rc == 0
    return json.loads(out)


def test_E8_event_at_t0_0_needs_an_unstated_tau(capsys) -> None:
    """Section 5 claims event (first_time_t0) holds at t0 = 0; with the printed constants that
    needs mu(0) = Mbar1 e^{2|A| tau} mu0 large enough, i.e. tau >= ~0.66 (never stated)."""
    assert _simulate_json(capsys, "--tau", "1")["t0"] == 0
    assert _simulate_json(capsys, "--tau", "0.1")["t0"] > 0


def test_E9_fig2_as_printed_diverges_for_small_tau(capsys) -> None:
    """With tau = 0.1 the printed constants do not stabilize (float simulation, N = 100; the
    divergence is by orders of magnitude, far beyond discretization error)."""
    d = _simulate_json(capsys, "--tau", "0.1")
    assert d["converged"] is False
    assert d["norm_final"] > 1e4 * 20  # |X0| + ||u0|| = 20


def test_E11_K_zero_is_not_covered() -> None:
    doc = {"format": "certify/plant@1", "name": "K = 0, A Hurwitz", "A": [["-2"]], "B": ["1"],
           "K": ["0"], "D": "1/10",
           "quantizer": {"mode": "state", "type": "uniform", "M": "2", "Delta": "1e-12"},
           "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                      "nu": "auto", "mu0": "1", "tau": "1"},
           "initial": {"X0": ["-2"], "u0": "1"}}
    r = run_check(_plant(doc))
    assert r.check("norm_K_positive").verdict is Truth.FALSE
    assert r.verdict is Verdict.NOT_CERTIFIED  # not "inconclusive": no precision cures it
    # M3 = 0 exactly, so Omega = 0: T and everything downstream is meaningless, with the reason
    assert r.constants["M3"].upper == 0 and r.constants["Omega"].upper == 0
    for name in ("T", "rate", "p", "Mbar2", "gamma", "bound_coefficient"):
        assert not r.constants[name].meaningful and "K = 0" in r.constants[name].reason
    # the independent checker re-derives the same verdict from the certificate
    out = verify_bytes(to_json(r).encode())
    assert (out.status, out.item) == ("accepted", "")
    # Theorem 2 too: there Mbar3 = M3 / (mu0 M Mbar) = 0 and eq. (t0) would take ln 0
    doc["quantizer"]["mode"] = "input"
    r2 = run_check(_plant(doc))
    assert r2.verdict is Verdict.NOT_CERTIFIED and not r2.constants["t0_bound"].meaningful
    out2 = verify_bytes(to_json(r2).encode())
    assert (out2.status, out2.item) == ("accepted", "")
