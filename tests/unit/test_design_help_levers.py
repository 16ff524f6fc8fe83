"""Advice: every lever with its estimated effect, the sign-flip hint, never advising "auto" for
a value already "auto", and plain statements where floats overflow."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from certify.api.check import with_advice
from certify.check import run_check
from certify.design_help.gains import estimate_lqr_gain, estimate_place_gain, sign_flip_gain
from certify.design_help.levers import lever_advice
from certify.design_help.tau import round_down
from certify.spec.reader import read_plant
from tests.reference.chain import as_float, chain_A

ROOT = Path(__file__).resolve().parents[2]
MOTOR = ROOT / "examples" / "dc_motor_lqr.json"
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


def _doc(path: Path) -> dict:
    return json.loads(path.read_text())


def test_advice_is_not_in_the_certificate() -> None:
    from certify.certificate.writer import to_json

    r = with_advice(run_check(read_plant(str(MOTOR))))
    assert r.advice and "estimate:" not in to_json(r)


def test_sign_flip_hint_exact_text() -> None:
    doc = _doc(PAPER)
    doc["K"] = [0, 3]  # scipy's convention u = -K X: A - BK is Hurwitz, A + BK is not
    r = run_check(read_plant(doc))
    assert r.check("hurwitz").verdict.value == "false"
    hint = ("did you mean K = [0, -3]? (certify uses u = K X, the paper's A + BK")
    assert any(s.startswith(hint) for s in r.suggestions)
    assert not any("M_sigma" in s for s in r.suggestions)  # Hurwitz first


def test_no_sign_flip_hint_when_neither_sign_works() -> None:
    A = np.array([[1.0, 0.0], [0.0, 1.0]])
    B = np.array([0.0, 1.0])
    assert sign_flip_gain(A, B, np.array([0.0, 1.0])) is None  # mode 1 is uncontrollable


def test_lqr_and_pole_placement_gains_are_hurwitz_in_certify_convention() -> None:
    A = np.array([[0.0, 1.0, 0.0], [0.0, -10.0, 1.0], [0.0, -0.02, -2.0]])
    B = np.array([0.0, 0.0, 2.0])
    K = estimate_lqr_gain(A, B, 1.0)
    assert K is not None and np.allclose(K, [-1, -0.1069, -0.4515], rtol=1e-3)
    P = estimate_place_gain(A, B, K)
    assert P is not None
    ev = np.linalg.eigvals(A + np.outer(B, P))
    alpha = -np.max(np.linalg.eigvals(A + np.outer(B, K)).real)
    # the slow pole moved to 2 alpha (Ackermann in floats: 1e-6 relative is ample)
    assert -np.max(ev.real) == pytest.approx(2 * alpha, rel=1e-3)


def test_motor_advice_names_every_lever_with_its_effect() -> None:
    r = run_check(read_plant(str(MOTOR)))
    lines = lever_advice(r)
    joined = "\n".join(lines)
    for lever in ("quantizer step:", "range M:", "delay D:", "K: the LQR gain K = [",
                  "K: the pole-placement gain K = [", "tau (auto) = 0.2533"):
        assert lever in joined, lever
    assert all(s.startswith("estimate: ") for s in lines)
    assert all(re.search(r"rate -[0-9.e+-]+/s", s) for s in lines if "tau" not in s)
    # ranked: the first lever improves the rate the most
    rates = [float(m.group(1)) for s in lines if (m := re.search(r"gives rate -([0-9.e+-]+)/s", s))]
    assert rates == sorted(rates, reverse=True)
    # tau is auto: it is reported, never advised
    assert not any('set "tau"' in s for s in lines)


def test_user_tau_is_advised_with_its_effect_on_gamma() -> None:
    doc = _doc(MOTOR)
    doc["design"]["tau"] = 1
    r = with_advice(run_check(read_plant(doc)))
    line = next(s for s in r.advice if 'set "tau": "auto"' in s)
    assert "tau = 0.2533, now 1" in line and "gamma x 1e-" in line


def test_never_advise_auto_for_a_value_already_auto() -> None:
    doc = _doc(PAPER)
    doc["quantizer"]["Delta"] = "0.02"  # fails delta_over_M for every choice
    doc["design"] = {"mu0": 1, "tau": 1}  # everything else auto
    r = with_advice(run_check(read_plant(doc)))
    assert r.verdict.value == "not-certified"
    text = "\n".join(r.suggestions + r.advice)
    assert r.advice  # the levers were estimated
    for name in ("lambda", "sigma", "M_sigma", "epsilon", "nu"):
        assert f'"{name}": "auto"' not in text
        assert f"set {name}" not in text


def test_user_lambda_gets_the_lambda_small_gain_needs() -> None:
    doc = _doc(PAPER)
    doc["design"]["lambda"] = 2
    r = run_check(read_plant(doc))
    line = next(s for s in r.suggestions if s.startswith("small_gain needs lambda > "))
    need = float(line.split("> ")[1].split(" ")[0])
    # e^D (M_sigma |B| / sigma + 1) - 1 with D = 1, M_sigma = 3/2, |B| = 1, sigma = 1
    assert need == pytest.approx(np.e * 2.5 - 1, rel=1e-5)
    assert line.endswith("now 2")


@pytest.mark.parametrize("where,value", [
    (("D",), "710"), (("design", "sigma"), "1e-399"),
    (("design", "M_sigma"), "1e399"),
])
def test_advice_degrades_to_a_plain_statement(where: tuple[str, ...], value: str) -> None:
    doc = _doc(PAPER)
    if len(where) == 1:
        doc[where[0]] = value
    else:
        doc[where[0]][where[1]] = value
    r = with_advice(run_check(read_plant(doc)))  # no OverflowError / ZeroDivisionError
    assert r.verdict.value == "not-certified"
    line = next(s for s in r.suggestions if s.startswith("small_gain needs lambda > "))
    assert "e+3" in line  # a magnitude beyond binary64, written out


def test_round_down_never_rounds_up() -> None:
    from fractions import Fraction

    for x in (0.2533789, 1.0, 9.99999, 1234.5678, 3e-7):
        q = round_down(x)
        assert q <= Fraction(x) and len(str(q.numerator).rstrip("0")) <= 4


def test_exp_bound_advice_depends_on_what_is_user_set() -> None:
    doc = _doc(PAPER)
    doc["design"]["M_sigma"] = "1/2"  # below 1: refuted at t = 0
    r = run_check(read_plant(doc))
    assert any(s.startswith('set "M_sigma": "auto"') for s in r.suggestions)
    doc["design"]["M_sigma"] = "auto"
    r = run_check(read_plant(doc))
    assert not any('"M_sigma": "auto"' in s for s in r.suggestions)


def test_phi_advice_names_only_user_set_parameters() -> None:
    doc = _doc(PAPER)
    doc["design"].update({"epsilon": 50, "nu": "auto", "lambda": 2})
    r = run_check(read_plant(doc))
    assert r.check("phi_lt_1").verdict.value == "false"
    line = next(s for s in r.suggestions if s.startswith("decrease"))
    assert line == 'decrease epsilon, or increase lambda (or set lambda, epsilon to "auto")'
    assert "nu" not in line  # nu is already auto


def test_lqr_gain_from_numpy_matches_scipy() -> None:
    """The Hamiltonian-eigenvector Riccati solution (no scipy at start-up) gives scipy's gain."""
    from scipy.linalg import solve_continuous_are

    rng = np.random.default_rng(7)
    compared = 0
    for n in (1, 2, 3, 5):
        for _ in range(20):
            A = rng.normal(size=(n, n))
            B = rng.normal(size=n)
            for rr in (0.1, 1.0, 10.0):
                K = estimate_lqr_gain(A, B, rr)
                P = solve_continuous_are(A, B.reshape(n, 1), np.eye(n), np.array([[rr]]))
                ref = -(B.reshape(1, n) @ P).ravel() / rr
                assert K is not None
                # both rounded to 4 digits: agreement to rounding (5e-4 relative, plus a floor
                # for components near 0)
                assert np.allclose(K, ref, rtol=1e-3, atol=1e-3 * np.max(np.abs(ref))), (A, B)
                compared += 1
    assert compared == 240


def _chain(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The bench's chain of 2 x 2 non-normal blocks, driven at its last state: its Hamiltonian
    has nearly repeated eigenvalues, so the eigenvector basis of the Riccati solution is
    singular to working accuracy (residual ~1e-4 at n = 32)."""
    A = as_float(chain_A(n))
    B = np.zeros(n)
    B[-1] = 1.0
    return A, B


def test_lqr_gain_by_the_sign_function_where_eigenvectors_fail(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """At n = 32 on the chain the eigenvector solution fails its residual test; the matrix
    sign function gives scipy's gain without scipy (its solver is not called)."""
    import scipy.linalg
    from scipy.linalg import solve_continuous_are

    A, B = _chain(32)
    n = 32
    refs = {rr: -(B.reshape(1, n) @ solve_continuous_are(A, B.reshape(n, 1), np.eye(n),
                                                          np.array([[rr]]))).ravel() / rr
            for rr in (0.1, 1.0, 10.0)}

    def no_scipy(*args: object, **kwargs: object) -> None:
        raise AssertionError("scipy's Riccati solver was called")

    monkeypatch.setattr(scipy.linalg, "solve_continuous_are", no_scipy)
    for rr, ref in refs.items():
        K = estimate_lqr_gain(A, B, rr)
        assert K is not None
        # rounded to 4 digits: agreement to rounding (5e-4 relative of the largest component;
        # the components below 1e-12 of it are rounding noise of either solver)
        assert np.allclose(K, ref, rtol=1e-3, atol=1e-3 * np.max(np.abs(ref)))


def test_advice_estimates_each_sup_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """One run of the advice asks for sup |e^{(A+BK+sigma I)t}| once per distinct exact input
    (the step, M and D levers share the base's A + BK and sigma), with the same advice."""
    from certify.constants import exp_bound as eb

    r = run_check(read_plant(str(MOTOR)))
    plain = lever_advice(r)
    calls: list[object] = []
    real = eb.estimate_shifted_sup

    def counted(Ff: np.ndarray) -> float:  # F = A + BK + sigma I in floats: the exact input
        calls.append(Ff.tobytes())
        return real(Ff)

    monkeypatch.setattr(eb, "estimate_shifted_sup", counted)
    assert lever_advice(r) == plain
    assert calls and len(calls) == len(set(calls))
    # base + the LQR gains + the pole placement, never one per lever
    assert len(calls) <= 5
