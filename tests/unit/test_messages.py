"""Messages: a failed condition never reads like a true statement; exact user values print
exactly; Delta_P is called Delta_P."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from certify.check import run_check
from certify.render.text import exact_decimal, fmt_q, render_text
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]


def test_failed_condition_says_what_was_found_and_needed() -> None:
    r = run_check(read_plant(str(ROOT / "examples" / "paper_as_printed.json")))
    d = r.check("delta_over_M").detail
    assert d.startswith("Delta_P/M < threshold fails: 0.012071068 ≥ ")
    assert d.endswith("(needs <)")
    o = r.check("Omega_lt_1").detail
    assert o.startswith("Omega < 1 fails: ") and "≥ 1.0000000 (needs <)" in o
    held = run_check(read_plant(str(ROOT / "examples" / "paper_theorem1_holds.json")))
    assert " holds: " in held.check("delta_over_M").detail
    assert "≥" not in held.check("delta_over_M").detail


@pytest.mark.parametrize("text,shown", [
    ("2.5e-16", "2.5e-16"), ("3/5000000000", "6e-10"), ("1/3", "1/3"), ("1e399", "1e+399"),
    ("0.01", "0.01"), ("-7/8", "-7/8"), ("123456.789", "123456.789"), ("100", "100"),
])
def test_exact_values_print_exactly(text: str, shown: str) -> None:
    assert fmt_q(Fraction(text), exact=True) == shown
    if exact_decimal(Fraction(text)) is not None:
        assert Fraction(exact_decimal(Fraction(text))) == Fraction(text)


def test_long_user_rational_prints_in_full_computed_one_abridged() -> None:
    q = Fraction(1, 7000000000001)
    assert fmt_q(q, exact=True) == "1/7000000000001"
    assert fmt_q(q).endswith("...")


def test_report_prints_the_users_step_exactly() -> None:
    doc = json.loads((ROOT / "examples" / "paper_theorem1_holds.json").read_text())
    doc["quantizer"]["Delta"] = "2.5e-16"
    text = render_text(run_check(read_plant(doc)))
    assert "  Delta    = 2.5e-16 " in text and "2.5e-16..." not in text
    assert "Delta_P (P1-P3 constant of the pair)" in text
