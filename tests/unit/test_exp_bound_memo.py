"""The process-wide memo of sup |e^{Ft}| enclosures (certify.constants.exp_bound): a campaign's
cases of one group share (A+BK, sigma), so a repeated enclosure is the same object, and sharing
it changes no answer (the certificate of a repeated check is byte-identical)."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.constants.exp_bound import enclose_exp_sup
from certify.spec.reader import read_plant

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_theorem1_holds.json"


def _acl(a: int) -> tuple[tuple[Fraction, ...], ...]:
    return ((Fraction(-a), Fraction(10)), (Fraction(0), Fraction(-a - 1)))


def test_repeated_enclosure_is_shared_and_distinct_inputs_are_not() -> None:
    first = enclose_exp_sup(_acl(1), Fraction(1, 2))
    assert enclose_exp_sup(_acl(1), Fraction(1, 2)) is first
    other = enclose_exp_sup(_acl(1), Fraction(1, 4))
    assert other is not first and other.upper != first.upper
    assert enclose_exp_sup(_acl(1), Fraction(1, 2), prec=192) is not first


def test_memo_is_bounded() -> None:
    first = enclose_exp_sup(_acl(2), Fraction(1, 3))
    for a in range(3, 40):  # more distinct inputs than the memo keeps (16)
        enclose_exp_sup(_acl(a), Fraction(1, 3))
    again = enclose_exp_sup(_acl(2), Fraction(1, 3))
    assert again is not first  # evicted, recomputed ...
    assert (again.lower, again.upper, again.kind) == (first.lower, first.upper, first.kind)


def test_a_repeated_check_writes_the_same_certificate() -> None:
    plant = read_plant(EXAMPLE)
    one, two = run_check(plant), run_check(plant)
    assert one.verdict == two.verdict
    assert to_json(one) == to_json(two)
    assert json.loads(to_json(one))["verdict"] == "certified"
