"""One verdict over generated plants: the exit code, the text and Markdown reports and the
certificate say the same thing, claim by claim, and ``certify verify`` (the in-process checker)
accepts every certificate ``certify check`` writes, certified or not.

The plants reach the corners where the sides once disagreed: N0 = 0, X0 = 0 with u0 != 0, an
expression u0, M_sigma within 1e-9 of its supremum (the paper family, S = sqrt 2), sigma at the
decay rate (imaginary-axis spectra: semisimple, or a Jordan block when a pole is repeated),
dissipative closed loops (S = 1 at t = 0), "auto" parameters, both quantizer modes.
"""

from __future__ import annotations

import json
import sys
from fractions import Fraction
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from certify.check import run_check
from certify.spec.reader import parse_plant_bytes
from tests.reference.profile import examples

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "regression"))
from test_one_verdict import assert_one_verdict  # noqa: E402

_rate = st.fractions(min_value=Fraction(1, 2), max_value=3, max_denominator=2)
_small = st.fractions(min_value=-2, max_value=2, max_denominator=4)
_U0 = ["0", "1", "-1/2", {"x": ["0", "1/20"], "u": ["1", "-1"]}, "cos(3*x) - x/2",
       "sqrt(1 + x^2)"]
#: sqrt(2) = 1.41421356237...: the paper family's supremum, and values within 1e-9 of it
_NEAR_SQRT2 = ["1.414213562", "1.414213563", "1.4142136", "1.4143", "3/2"]


def _poly(roots: list[Fraction]) -> list[Fraction]:
    poly = [Fraction(1)]
    for r in roots:
        poly = [x + r * y for x, y in zip(poly + [Fraction(0)], [Fraction(0)] + poly,
                                          strict=True)]
    return poly


@st.composite
def _companion(draw: st.DrawFn) -> tuple[list[list[str]], list[str], list[str], Fraction]:
    """A in companion form, B = e_n, K placing the poles (possibly repeated: a Jordan block of
    A + BK + sigma I when sigma is the decay rate)."""
    n = draw(st.integers(1, 3))
    rates = [draw(_rate) for _ in range(n)]
    if n >= 2 and draw(st.booleans()):
        rates[1] = rates[0]  # repeated pole
    poly = _poly(rates)
    open_row = [draw(_small) for _ in range(n)]
    A = [[Fraction(int(j == i + 1)) for j in range(n)] for i in range(n - 1)] + [open_row]
    K = [-poly[n - j] - open_row[j] for j in range(n)]
    return ([[str(x) for x in r] for r in A], ["0"] * (n - 1) + ["1"], [str(x) for x in K],
            min(rates))


@st.composite
def plants(draw: st.DrawFn) -> bytes:
    family = draw(st.sampled_from(["paper", "companion", "dissipative"]))
    design = {"lambda": "265", "epsilon": "1", "nu": "1", "mu0": "1", "tau": "1"}
    if family == "paper":
        A, B, K = [["-1", "1"], ["0", "1"]], ["0", "1"], ["0", "-3"]
        design.update(sigma="1", M_sigma=draw(st.sampled_from(_NEAR_SQRT2)))
    elif family == "dissipative":  # A + BK + sigma I = [[-1/2, 1], [-1, -3/2]]: F + F^T <= 0
        A, B, K = [["-1", "1"], ["0", "1"]], ["0", "1"], ["-1", "-3"]
        design.update(sigma="1/2", M_sigma=draw(st.sampled_from(["1", "1.0000001", "2"])))
    else:
        A, B, K, decay = draw(_companion())
        where = draw(st.sampled_from(["half", "edge", "auto"]))
        if where == "auto":
            design = {k: "auto" for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu")}
            design.update(mu0="1", tau="1")
        else:
            design.update(lambda_="200", epsilon="1/10", nu="1/10",
                          sigma=str(decay if where == "edge" else decay / 2),
                          M_sigma=draw(st.sampled_from(["auto", "1", "3/2", "25"])))
            design["lambda"] = design.pop("lambda_")
    n = len(A)
    x0 = draw(st.sampled_from(["zero", "drawn"]))
    doc = {"format": "certify/plant@1", "name": "generated", "A": A, "B": B, "K": K,
           "D": draw(st.sampled_from(["1/10", "1/2", "1"])),
           "quantizer": {"mode": draw(st.sampled_from(["state", "input"])), "type": "uniform",
                         "M": "2", "Delta": draw(st.sampled_from(["1e-12", "1e-9", "1e-3"]))},
           "design": design,
           "initial": {"X0": ["0"] * n if x0 == "zero" else [str(draw(_small)) for _ in range(n)],
                       "u0": draw(st.sampled_from(_U0))}}
    if isinstance(doc["initial"]["u0"], dict):
        doc["initial"]["u0"]["x"][1] = doc["D"]
    return json.dumps(doc).encode()


# each example runs a whole check and the checker: a fifth of the profile's default count
@settings(max_examples=examples(10))
@given(plants())
def test_one_verdict_and_verify_accepts(text: bytes) -> None:
    assert_one_verdict(run_check(parse_plant_bytes(text, "generated.json")))
