"""Known-good plants are certified, known-bad are not, borderline ones are never decided wrongly."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from flint import arb, ctx

from certify.check import run_check
from certify.numeric.balls import lower_q, upper_q
from certify.numeric.truth import Truth
from certify.result import Verdict
from certify.spec.reader import parse_plant_bytes, read_plant


@pytest.mark.parametrize("path", ["examples/paper_theorem1_holds.json",
                                  "examples/input_theorem2_holds.json"])
def test_known_good_certified(path: str) -> None:
    r = run_check(read_plant(path))
    assert r.verdict is Verdict.CERTIFIED, [(c.id, c.verdict, c.detail) for c in r.checks]
    assert all(c.verdict is Truth.TRUE for c in r.checks)
    assert r.constants["Omega"].upper is not None and r.constants["Omega"].upper < 1


@pytest.mark.parametrize("path, failing", [
    ("examples/paper_as_printed.json", {"exp_bound", "delta_over_M", "Omega_lt_1"}),
    ("examples/not_stabilizable.json", {"stabilizable", "hurwitz"}),
    ("examples/small_gain_fails.json", {"small_gain"}),
])
def test_known_bad_not_certified(path: str, failing: set[str]) -> None:
    r = run_check(read_plant(path))
    assert r.verdict is Verdict.NOT_CERTIFIED
    false = {c.id for c in r.checks if c.verdict is Truth.FALSE}
    assert failing <= false, false


def _borderline_doc(rel: Fraction) -> bytes:
    """The paper plant with every parameter explicit and the step Delta chosen so that
    Delta_P / M = threshold * (1 + rel), from a 1024-bit enclosure of the threshold."""
    with open("examples/paper_theorem1_holds.json") as f:
        base = json.loads(f.read())
    plant = parse_plant_bytes(json.dumps(base).encode(), "base.json")
    r = run_check(plant, start_prec=1024)
    thr = r.constants["threshold"]
    assert thr.lower is not None and thr.upper is not None
    # enclosure width ~2^-1000 relative: far below rel = 1e-25, so the side is known exactly
    target = (thr.lower if rel < 0 else thr.upper) * (1 + rel)
    M = Fraction(2)
    with ctx.workprec(1024):
        s2 = arb(2).sqrt() + 1  # Delta_P = (sqrt 2 + 1) Delta / 2 for n = 2
        step_ball = arb(2) * arb(M.numerator) * arb(target.numerator) / arb(target.denominator) / s2
        step = lower_q(step_ball) if rel < 0 else upper_q(step_ball)
    base["quantizer"]["Delta"] = f"{step.numerator}/{step.denominator}"
    return json.dumps(base).encode()


@pytest.mark.parametrize("rel", [Fraction(-1, 10**25), Fraction(1, 10**25)])
def test_borderline_never_wrong(rel: Fraction) -> None:
    plant = parse_plant_bytes(_borderline_doc(rel), "borderline.json")
    low = run_check(plant, prec_cap=64)
    assert low.verdict is Verdict.INCONCLUSIVE
    assert low.check("delta_over_M").verdict is Truth.UNKNOWN
    refined = run_check(plant)
    expected = Verdict.CERTIFIED if rel < 0 else Verdict.NOT_CERTIFIED
    assert refined.verdict is expected
    assert refined.precision_bits > 64
