"""One proof, one verdict: exit code, text and Markdown reports and the certificate agree, and
``certify verify`` accepts the certificate, on the three cases that once disagreed:

1. the paper plant with M_sigma = 1.414213563, 6e-10 above its supremum sqrt(2): the sweep
   proves exp_bound, but no evidence the independent checker accepts reaches M_sigma, so the
   check itself leaves it undecided (the certificate once said "inconclusive" after exit 0);
2. X0 = 0, u0 = 0 (N0 = 0): t0_bound and gamma N0^p are 0 on both sides (the checker once took
   log N0);
3. A+BK+sigma I with a Jordan block at 0: refuted exactly (a Jordan chain), in every format.
"""

from __future__ import annotations

import copy
import json
import re
from fractions import Fraction
from pathlib import Path
from typing import Any

import jsonschema
import pytest

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import verify_bytes
from certify.cli.main import main
from certify.render.markdown import render_markdown
from certify.render.text import render_text
from certify.result import CheckResult
from certify.spec.reader import parse_plant_bytes

ROOT = Path(__file__).resolve().parents[2]
PAPER = json.loads((ROOT / "examples" / "paper_theorem1_holds.json").read_text())
_VERDICT = re.compile(r"Verdict:\**\s*([A-Za-z-]+)|^\*\*(Certified|Not certified|Inconclusive):",
                      re.MULTILINE)


def rendered_verdicts(text: str) -> list[str]:
    """The verdicts a report states (text: "Verdict: X"; Markdown: its bold headline)."""
    return [(a or b).lower().replace(" ", "-") for a, b in _VERDICT.findall(text)]

SCHEMA = json.loads((ROOT / "proofs" / "certificate.schema.json").read_text())


def _plant(**changes: Any) -> bytes:
    doc = copy.deepcopy(PAPER)
    for key, value in changes.items():
        section, _, field = key.partition("__")
        if field:
            doc[section][field] = value
        else:
            doc[section] = value
    return json.dumps(doc).encode()


JORDAN = json.dumps({
    "format": "certify/plant@1", "name": "Jordan block at 0 after the shift",
    "A": [[-1, 1], [0, 0]], "B": [0, 1], "K": [0, -1], "D": "1/2",
    "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-9"},
    "design": {"lambda": 265, "sigma": 1, "M_sigma": "1e12", "epsilon": 1, "nu": 1,
               "mu0": 1, "tau": 1},
    "initial": {"X0": [1, 0], "u0": 0}}).encode()


def assert_one_verdict(result: CheckResult) -> dict[str, Any]:
    """The three renderings and the exit code say the same; verify accepts; the certificate."""
    cert_text = to_json(result)
    cert = json.loads(cert_text)
    jsonschema.validate(cert, SCHEMA)
    v = result.verdict.value
    assert cert["verdict"] == v
    assert {"certified": 0, "not-certified": 1, "inconclusive": 3}[v] == result.verdict.exit_code
    for rendered in (render_text(result), render_markdown(result)):
        found = rendered_verdicts(rendered)
        assert found and set(found) == {v}, found
    claims = {c["id"]: c["verdict"] for c in cert["checks"]}
    assert claims == {c.id: c.verdict.value for c in result.checks}
    out = verify_bytes(cert_text.encode())
    assert (out.status, out.message) == ("accepted", "every recorded claim is re-derived")
    return cert


def _check(text: bytes) -> CheckResult:
    return run_check(parse_plant_bytes(text, "<case>"))


def test_case1_M_sigma_within_1e_9_of_the_supremum_is_undecided_everywhere() -> None:
    result = _check(_plant(design__M_sigma="1.414213563"))
    exp = result.check("exp_bound")
    assert exp.verdict.value == "unknown" and "independent checker" in exp.detail
    assert exp.margin_lower is None and exp.margin_upper is None  # nothing it could carry
    assert result.verdict.value == "inconclusive"
    cert = assert_one_verdict(result)
    assert cert["hints"]["exp_bound"] == {"upper": None, "lower": None}


def test_case1_a_little_more_headroom_is_certified_everywhere() -> None:
    result = _check(_plant(design__M_sigma="1.4143"))
    assert result.check("exp_bound").verdict.value == "true"
    cert = assert_one_verdict(result)
    assert cert["verdict"] == "certified"


def test_case2_N0_zero_verifies() -> None:
    result = _check(_plant(initial={"X0": [0, 0], "u0": 0}))
    assert result.verdict.value == "certified"
    for name in ("norm_initial", "t0_bound", "bound_paper_t0"):
        c = result.constants[name]
        assert c.lower is not None and c.upper is not None and c.lower <= 0 <= c.upper, name
    cert = assert_one_verdict(result)
    assert cert["constants"]["norm_initial"]["upper"] == "0"
    assert Fraction(cert["constants"]["bound_paper_t0"]["upper"]) == 0


def test_case2_X0_zero_u0_nonzero_verifies() -> None:
    result = _check(_plant(initial={"X0": [0, 0], "u0": "1/1000"}))
    assert result.verdict.value == "certified"
    assert_one_verdict(result)


def test_case3_jordan_block_refuted_exactly() -> None:
    result = _check(JORDAN)
    exp = result.check("exp_bound")
    assert exp.verdict.value == "false" and "Jordan chain" in exp.detail
    assert result.verdict.value == "not-certified"
    cert = assert_one_verdict(result)
    lower = cert["hints"]["exp_bound"]["lower"]
    assert lower == {"jordan": {"c": None, "v": ["0", "1"]}}


def _status(cert: dict[str, Any]) -> tuple[str, str]:
    out = verify_bytes(json.dumps(cert).encode())
    return out.status, out.item


def test_case3_a_vector_that_is_no_jordan_chain_is_rejected() -> None:
    cert = json.loads(to_json(_check(JORDAN)))
    bad = copy.deepcopy(cert)
    bad["hints"]["exp_bound"]["lower"]["jordan"]["v"] = ["1", "0"]  # an eigenvector: G v = 0
    assert _status(bad) == ("rejected", "checks/exp_bound")
    bad = copy.deepcopy(cert)
    bad["hints"]["exp_bound"]["lower"]["jordan"]["c"] = "1"  # G^2 + I is invertible
    assert _status(bad) == ("rejected", "checks/exp_bound")


def test_case3_a_quadratic_jordan_chain() -> None:
    # A + BK = companion of ((x + 1)^2 + 1)^2 (Hurwitz, a double pair -1 +- i; companion
    # matrices are non-derogatory); sigma = 1 puts the double pair +-i on the axis: F^2 + I is
    # nilpotent of index 2 there, so S = inf
    doc = json.loads(JORDAN)
    doc.update(A=[[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]], B=[0, 0, 0, 1],
               K=[-4, -8, -8, -4], D="1/10")
    doc["initial"]["X0"] = [1, 0, 0, 0]
    result = _check(json.dumps(doc).encode())
    exp = result.check("exp_bound")
    assert result.check("hurwitz").verdict.value == "true"
    assert exp.verdict.value == "false" and "+-i sqrt(1)" in exp.detail
    cert = assert_one_verdict(result)
    assert cert["hints"]["exp_bound"]["lower"]["jordan"]["c"] == "1"


@pytest.mark.parametrize("fmt", ["json", "text", "md"])
def test_cli_out_directory_agrees_with_stdout(fmt: str, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    plant = tmp_path / "p.json"
    plant.write_bytes(_plant(design__M_sigma="1.414213563"))
    rc = main(["check", str(plant), "--format", fmt, "--out", str(tmp_path / "d")])
    out = capsys.readouterr()
    assert rc == 3 and out.err == ""  # no stderr note: nothing disagrees any more
    cert = (tmp_path / "d" / "certificate.json").read_text()
    assert json.loads(cert)["verdict"] == "inconclusive"
    if fmt == "json":
        assert out.out == cert
    for name in ("report.txt", "report.md"):
        found = rendered_verdicts((tmp_path / "d" / name).read_text())
        assert found and set(found) == {"inconclusive"}, (name, found)


def test_sigma_just_below_the_decay_rate_is_not_called_unbounded() -> None:
    # A + BK has eigenvalues -1, -2; sigma = 1 - 1e-30 leaves A + BK + sigma I Hurwitz with
    # S <= sqrt(2) (its sup is approached as t -> oo): whatever the sweep proves, the detail must
    # not claim that no finite M_sigma exists
    result = _check(_plant(design__sigma="0.999999999999999999999999999999"))
    exp = result.check("exp_bound")
    assert "no finite M_sigma" not in exp.detail
    assert exp.verdict.value in ("true", "unknown")
    assert_one_verdict(result)
