"""Generator vs independent checker over many plants: every certificate ``certify check`` writes
is accepted by ``certify verify``, whatever the verdict.

The plants reach the corners where the two sides once disagreed: closed-loop spectra with a
complex pair, sigma equal to the decay rate (A + BK + sigma I with eigenvalues on the imaginary
axis, or a simple eigenvalue 0), u0 given as an expression, and "auto" parameters.
"""

from __future__ import annotations

import json
from fractions import Fraction

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import verify_bytes
from certify.spec.reader import parse_plant_bytes
from tests.reference.profile import examples

_rate = st.fractions(min_value=Fraction(1, 2), max_value=3, max_denominator=2)
_small = st.fractions(min_value=-2, max_value=2, max_denominator=4)
_U0 = ["1", "-1/2", {"x": ["0", "1/20"], "u": ["1", "-1"]}, "cos(3*x) - x/2",
       "exp(-x)*sin(2*x + 1)", "sqrt(1 + x^2)"]


@st.composite
def plants(draw: st.DrawFn) -> bytes:
    """Companion-form A, B = e_n, K placing the closed-loop poles (real, or one complex pair)."""
    n = draw(st.integers(1, 4))
    complex_pair = n >= 2 and draw(st.booleans())
    if complex_pair:
        a, b = draw(_rate), draw(st.fractions(min_value=Fraction(1, 2), max_value=3,
                                              max_denominator=2))
        poly = [Fraction(1), 2 * a, a * a + b * b]  # (s + a)^2 + b^2
        rates = [a]
        for _ in range(n - 2):
            r = draw(_rate)
            poly = [x + r * y for x, y in zip(poly + [Fraction(0)], [Fraction(0)] + poly,
                                              strict=True)]
            rates.append(r)
    else:
        rates = sorted({draw(_rate) for _ in range(n)})
        n = len(rates)
        poly = [Fraction(1)]
        for r in rates:
            poly = [x + r * y for x, y in zip(poly + [Fraction(0)], [Fraction(0)] + poly,
                                              strict=True)]
    open_row = [draw(_small) for _ in range(n)]
    A = [[Fraction(int(j == i + 1)) for j in range(n)] for i in range(n - 1)] + [open_row]
    K = [-poly[n - j] - open_row[j] for j in range(n)]
    decay = min(rates)
    sigma = draw(st.sampled_from(["half", "edge", "auto"]))
    design = {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
              "nu": "auto", "mu0": "1", "tau": "1"}
    if sigma != "auto":
        design.update({"lambda": "200", "sigma": str(decay if sigma == "edge" else decay / 2),
                       "epsilon": "1/10", "nu": "1/10",
                       # given values too: exp_bound false (a witness), or true with any margin
                       "M_sigma": draw(st.sampled_from(["auto", "1", "3/2", "4", "25"]))})
    doc = {"format": "certify/plant@1", "name": "generated",
           "A": [[str(x) for x in r] for r in A], "B": ["0"] * (n - 1) + ["1"],
           "K": [str(x) for x in K], "D": str(draw(st.sampled_from(["1/10", "1/2", "1"]))),
           "quantizer": {"mode": draw(st.sampled_from(["state", "input"])),
                         "M": "2", "Delta": "1e-12",
                         **draw(st.sampled_from([{"type": "uniform"},
                                                 {"type": "uniform", "floor": "paper"},
                                                 {"type": "uniform", "layer": "1e-13"},
                                                 {"type": "abstract", "M_hat": "1e-13"}]))},
           "design": design,
           "initial": {"X0": [str(draw(_small)) for _ in range(n)],
                       "u0": draw(st.sampled_from(_U0))}}
    if isinstance(doc["initial"]["u0"], dict):
        doc["initial"]["u0"]["x"][1] = doc["D"]
    return json.dumps(doc).encode()


@settings(max_examples=examples(12), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plants())
def test_every_certificate_verifies(text: bytes) -> None:
    result = run_check(parse_plant_bytes(text, "generated.json"))
    out = verify_bytes(to_json(result).encode())
    assert (out.status, out.item) == ("accepted", ""), (result.verdict, out.message)
