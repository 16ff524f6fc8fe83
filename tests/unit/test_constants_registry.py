"""The constants registry is the one list: what the formulas compute, what the check reports,
what the certificate writes and what the checker re-derives are exactly its names."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import _constants as checker_constants  # noqa: PLC2701
from certify.checker.verify import _load, _params
from certify.checker.verify import _plant as checker_plant  # noqa: PLC2701 - test of internals
from certify.constants.enclose import enclose_all
from certify.constants.registry import BY_NAME, CONSTANTS, HYPOTHESIS_REASONS, needs_reason
from certify.numeric.balls import workprec
from certify.numeric.truth import Truth
from certify.quantizers.pair import pair_constants
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]
PLANT = str(ROOT / "examples" / "paper_theorem1_holds.json")
NAMES = [c.name for c in CONSTANTS]


@pytest.fixture(scope="module")
def result():  # noqa: ANN201 - a CheckResult
    return run_check(read_plant(PLANT))


def test_names_unique_and_reasons_known() -> None:
    assert len(set(NAMES)) == len(NAMES) == len(BY_NAME)
    for c in CONSTANTS:
        assert c.symbol and c.paper_ref and c.formula, c.name
        assert set(c.needs) <= set(HYPOTHESIS_REASONS), c.name


def test_formulas_compute_exactly_the_registry(result) -> None:  # noqa: ANN001
    from certify.check import _resolve_design  # noqa: PLC2701 - the design the check used

    plant = read_plant(PLANT)
    pair = pair_constants(plant.quantizer, plant.n)
    design = _resolve_design(plant, pair, Truth.TRUE, []).design
    with workprec(64):
        values = enclose_all(plant, design, pair, 64)
    assert set(values) == set(NAMES)


def test_check_reports_and_certificate_writes_the_registry_in_order(result) -> None:  # noqa: ANN001
    assert list(result.constants) == NAMES
    for name, e in result.constants.items():
        assert e.paper_ref == BY_NAME[name].paper_ref
    cert = json.loads(to_json(result))
    assert sorted(cert["constants"]) == sorted(NAMES)


def test_checker_re_derives_every_registry_constant(result) -> None:  # noqa: ANN001
    cert = json.loads(to_json(result))
    p = checker_plant(_load(cert["plant"]["text"]))
    prm = _params(cert, p)
    from certify.checker.rational import I

    k = checker_constants(p, prm, I(1), I(2), 1)
    assert set(NAMES) <= set(k)


def test_needs_reason_reports_the_first_missing_hypothesis() -> None:
    truths = {h: Truth.TRUE for h in HYPOTHESIS_REASONS}
    assert all(needs_reason(n, truths) == "" for n in NAMES)
    truths["Omega_lt_1"] = Truth.UNKNOWN
    assert needs_reason("T", truths) == HYPOTHESIS_REASONS["Omega_lt_1"]
    assert needs_reason("M0", truths) == ""
    truths["phi_lt_1"] = Truth.FALSE
    assert needs_reason("gamma", truths) == HYPOTHESIS_REASONS["phi_lt_1"]
