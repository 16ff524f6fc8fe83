"""Practicality notes: each note fires on a plant built for it, with its numbers, and not on
plants without the problem; notes never change a verdict."""

from __future__ import annotations

import copy
import json
import math
from functools import cache
from pathlib import Path

import pytest

from certify.check import run_check
from certify.design_help.notes import (
    GAMMA_LIMIT_LOG10,
    MU_LIMIT_LOG10,
    SLOW_FACTOR,
    binary64_spacing,
    practical_notes,
)
from certify.result import CheckResult, Verdict
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]
MOTOR = ROOT / "examples" / "dc_motor_lqr.json"
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"


def _doc(path: Path) -> dict:
    return json.loads(path.read_text())


@cache
def _check(text: str) -> CheckResult:
    return run_check(read_plant(json.loads(text)))


def check_doc(doc: dict) -> CheckResult:
    return _check(json.dumps(doc, sort_keys=True))


def _ids(r: CheckResult) -> set[str]:
    return {n.id for n in r.practical}


def _note(r: CheckResult, nid: str):
    return next(n for n in r.practical if n.id == nid)


def test_binary64_spacing_is_the_ulp_at_M() -> None:
    from fractions import Fraction

    assert binary64_spacing(Fraction(2)) == 2.0**-51
    assert binary64_spacing(Fraction(3)) == math.ulp(3.0)


def test_step_below_binary64_resolution() -> None:
    doc = _doc(PAPER)
    doc["quantizer"]["Delta"] = "2.5e-16"
    r = check_doc(doc)
    n = _note(r, "step_below_binary64")
    assert n.numbers["Delta"] == 2.5e-16 and n.numbers["binary64_spacing"] == math.ulp(2.0)
    assert "2.5e-16" in n.message and "change:" in n.message
    assert "step_below_binary64" not in _ids(check_doc(_doc(PAPER)))  # 1e-9 is representable


def test_motor_slow_decay_and_zoom_in_with_numbers() -> None:
    r = check_doc(_doc(MOTOR))
    slow = _note(r, "slow_decay")
    rate = r.constants["rate"].mid
    assert slow.numbers["decay_time"] == pytest.approx(1 / abs(rate))
    assert slow.numbers["decay_time"] > SLOW_FACTOR * slow.numbers["time_scale"]
    z = _note(r, "slow_zoom_in")
    assert z.numbers["T"] == pytest.approx(r.constants["T"].mid)
    assert "certify simulate" in z.message


def test_horizon_before_first_zoom_in_is_named() -> None:
    doc = _doc(MOTOR)
    doc["simulation"] = {"horizon": 30}
    z = _note(check_doc(doc), "slow_zoom_in")
    assert z.numbers["horizon"] == 30 and "after the simulation horizon 30 s" in z.message


def test_zoom_out_overflow_with_user_tau_points_at_auto() -> None:
    doc = _doc(MOTOR)
    doc["design"]["tau"] = 1
    n = _note(check_doc(doc), "zoom_out_overflow")
    assert n.numbers["mu_t0_log10"] > MU_LIMIT_LOG10
    assert n.numbers["tau_auto"] < 1 and n.numbers["mu_t0_log10_auto"] < n.numbers["mu_t0_log10"]
    assert '"tau": "auto"' in n.message
    # with tau = auto the zoom-out stays moderate here, and nothing advises setting it
    assert "zoom_out_overflow" not in _ids(check_doc(_doc(MOTOR)))


def test_vacuous_bound() -> None:
    r = check_doc(_doc(MOTOR))
    n = _note(r, "vacuous_bound")
    assert n.numbers["bound_coefficient_log10"] - math.log10(n.numbers["norm_initial"]) > (
        GAMMA_LIMIT_LOG10)
    assert n.numbers["useful_after"] > 0


def test_a_quick_well_scaled_loop_gets_no_slow_notes() -> None:
    doc = _doc(PAPER)
    r = check_doc(doc)
    assert not _ids(r) & {"slow_decay", "slow_zoom_in", "step_below_binary64",
                          "zoom_out_overflow"}


def test_notes_are_a_pure_function_and_survive_huge_values() -> None:
    r = check_doc(_doc(MOTOR))
    assert practical_notes(r) == r.practical
    doc = _doc(PAPER)
    doc["D"] = 710  # constants beyond binary64: no note may raise
    assert practical_notes(check_doc(doc)) == ()  # nothing meaningful to note, no exception
    doc = copy.deepcopy(_doc(PAPER))
    doc["design"]["sigma"] = "1e-399"
    assert practical_notes(check_doc(doc)) == ()


def test_motor_example_is_certified() -> None:
    assert check_doc(_doc(MOTOR)).verdict is Verdict.CERTIFIED
