"""The "auto" search prefers practical designs: at D = 3 it no longer picks epsilon = nu ~ 1e-9
(zoom-in period ~ 5e9 s), and a certified design near the edge gets a shorter T; verdicts are
unchanged.  ``practical=False`` (certify tune) keeps the plain optimum."""

from __future__ import annotations

import dataclasses
import importlib
import json
import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from certify.check import run_check
from certify.result import CheckResult
from certify.spec.reader import read_plant
from certify.tuning.search import (
    PRACTICAL_T_FACTOR,
    THRESHOLD_SLACK,
    estimate_best_parameters,
    penalized_rate,
    practical_T,
)

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


def _doc(D: str, Delta: str) -> dict:
    doc = json.loads(PAPER.read_text())
    doc["D"] = D
    doc["quantizer"]["Delta"] = Delta
    doc["design"].update({k: "auto" for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu")})
    return doc


@cache
def _check(D: str, Delta: str) -> CheckResult:
    return run_check(read_plant(_doc(D, Delta)))


def _T_est(r: CheckResult) -> float:
    """(ln(1 + M0) - min(ln Omega, 0)) / delta from the check's enclosures (float estimate)."""
    m0, om, de = (r.constants[k].mid for k in ("M0", "Omega", "delta"))
    assert m0 is not None and om is not None and de is not None
    return (math.log1p(m0) - min(math.log(om), 0.0)) / de


def _unpenalized(monkeypatch: pytest.MonkeyPatch, D: str, Delta: str) -> CheckResult:
    """The check with the search's practicality preference off (the behaviour before it)."""
    mod = importlib.import_module("certify.tuning.search")  # the check imports it when run

    def plain(theorem, space, *a):  # type: ignore[no-untyped-def]
        return estimate_best_parameters(theorem, dataclasses.replace(space, practical=False),
                                        *a)

    monkeypatch.setattr(mod, "estimate_best_parameters", plain)
    return run_check(read_plant(_doc(D, Delta)))


def test_practical_T_is_a_multiple_of_the_closed_loop_time_scale() -> None:
    assert practical_T(0.5) == PRACTICAL_T_FACTOR / 0.5
    assert practical_T(0.0) == math.inf


def test_D3_infeasible_no_longer_picks_tiny_epsilon_nu(monkeypatch: pytest.MonkeyPatch) -> None:
    r = _check("3", "1e-9")  # paper plant at D = 3: no design certifies the step 1e-9
    assert r.verdict.value == "not-certified"
    old = _unpenalized(monkeypatch, "3", "1e-9")
    assert old.verdict.value == "not-certified"  # unchanged verdict
    assert old.params["epsilon"] <= 1e-8 and _T_est(old) > 1e9  # what it was: T ~ 5e9 s
    # now: epsilon, nu enlarged, T_est below 1e4 s (~1e2 closed-loop time scales 1/sigma_max)
    assert r.params["epsilon"] > 1e-3 and r.params["nu"] > 1e-3
    assert _T_est(r) < 1e4
    # ... at the price of at most THRESHOLD_SLACK of the threshold
    thr, thr_old = r.constants["threshold"].mid, old.constants["threshold"].mid
    assert thr is not None and thr_old is not None
    assert thr >= (1 - THRESHOLD_SLACK) * thr_old * (1 - 1e-3)  # 1e-3: 4-digit rounding
    assert "a shorter zoom-in period" in " ".join(r.notes)


def test_D3_certified_near_the_edge_gets_a_shorter_T(monkeypatch: pytest.MonkeyPatch) -> None:
    r = _check("3", "1.8e-13")  # Delta_P/M within 7 % of the best threshold at D = 3
    old = _unpenalized(monkeypatch, "3", "1.8e-13")
    assert r.verdict.value == old.verdict.value == "certified"
    T, T_old = r.constants["T"].mid, old.constants["T"].mid
    assert T is not None and T_old is not None
    assert T_old > 1500 and T < 500  # 1679 s before, 475 s now
    rate, rate_old = r.constants["rate"].mid, old.constants["rate"].mid
    assert rate is not None and rate_old is not None and rate < 0  # still a decay


def test_designs_within_the_practical_T_are_unchanged(monkeypatch: pytest.MonkeyPatch) -> None:
    r = _check("3", "1e-14")  # T ~ 28 s < 100 / sigma_max: the plain rate optimum
    old = _unpenalized(monkeypatch, "3", "1e-14")
    assert r.verdict.value == "certified"
    assert {k: r.params[k] for k in ("lambda", "sigma", "epsilon", "nu")} == {
        k: old.params[k] for k in ("lambda", "sigma", "epsilon", "nu")}


def test_the_score_is_well_defined_at_every_period() -> None:
    # rates of a feasible, an infeasible (-inf) and a feasible point; zoom periods T of 10 s,
    # 1e4 s and an undefined one (inf)
    rate = np.array([2.0, -np.inf, 3.0, 4.0])
    T = np.array([10.0, 10.0, 1e4, np.inf])
    # no practicality preference (certify tune): the rate itself, whatever T, never nan
    assert np.array_equal(penalized_rate(rate, T, math.inf), rate)
    # T_prac = 100 s: 10 s unpenalized, 1e4 s scaled by 100 / 1e4, an undefined T scores 0
    got = penalized_rate(rate, T, 100.0)
    assert np.array_equal(got, np.array([2.0, -np.inf, 3.0 * (100.0 / 1e4), 0.0]))
    assert not np.isnan(got).any()
