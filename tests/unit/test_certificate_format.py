"""The certificate's grammar: JSON Schema (proofs/certificate.schema.json) and number texts."""

from __future__ import annotations

import json
import re
from fractions import Fraction

import jsonschema
import pytest
from test_certificate_roundtrip import EXAMPLES, GENERATED, ROOT, certificate

from certify.certificate.writer import DIGITS, decimal_text

SCHEMA = json.loads((ROOT / "proofs" / "certificate.schema.json").read_text())
DEC = re.compile(SCHEMA["$defs"]["decimal"]["pattern"])


def test_schema_is_valid() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("key", EXAMPLES + ["n2_certified", "n1_input", "n3_state", "n2_expr_u0",
                                            "n2_oscillatory"])
def test_certificates_match_the_schema(key: str) -> None:
    assert key in GENERATED or key in EXAMPLES
    jsonschema.validate(json.loads(certificate(key)), SCHEMA)


def test_schema_rejects_a_broken_certificate() -> None:
    cert = json.loads(certificate("n2_certified"))
    cert["constants"]["M1"]["lower"] = "4.5"  # not the normalized decimal form
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(cert, SCHEMA)


@pytest.mark.parametrize("q", [Fraction(2, 3), Fraction(-2, 3), Fraction(1, 100), Fraction(200),
                               Fraction(9999, 1000), Fraction(-1, 7 * 10**40), Fraction(0)])
def test_decimal_text_is_outward_and_in_grammar(q: Fraction) -> None:
    for digits in (1, 3, DIGITS):
        lo, hi = decimal_text(q, False, digits), decimal_text(q, True, digits)
        assert DEC.fullmatch(lo) and DEC.fullmatch(hi), (lo, hi)
        assert Fraction(lo) <= q <= Fraction(hi)
        mant = lo.lstrip("-").split("e")[0].replace(".", "")
        assert len(mant) <= digits
