"""certify.validate: the paper's claims along simulated trajectories (float estimates against
the check's rigorous constants)."""

from __future__ import annotations

import dataclasses
import json
from fractions import Fraction
from pathlib import Path

import pytest

from certify.check import run_check
from certify.result import CheckResult, Verdict
from certify.spec.reader import read_plant
from certify.validate import (
    CLAIM_IDS,
    ClaimStatus,
    ValidationOptions,
    ValidationReport,
    validate_plant,
)
from certify.validate.run import ValidationInputError

T1 = "examples/paper_theorem1_holds.json"
T2 = "examples/input_theorem2_holds.json"


@pytest.fixture(scope="module")
def check1() -> CheckResult:
    return run_check(read_plant(T1))


@pytest.fixture(scope="module")
def report1(check1: CheckResult) -> ValidationReport:
    return validate_plant(check1.plant, check1)


@pytest.fixture(scope="module")
def report2() -> ValidationReport:
    return validate_plant(read_plant(T2))


@pytest.mark.parametrize("which", ["report1", "report2"])
def test_every_claim_holds_on_the_certified_examples(which: str,
                                                     request: pytest.FixtureRequest) -> None:
    rep: ValidationReport = request.getfixturevalue(which)
    assert rep.verdict is Verdict.CERTIFIED
    assert [c.id for c in rep.claims] == list(CLAIM_IDS)
    for c in rep.claims:
        assert c.status is ClaimStatus.HOLDS, (c.id, c.reason)
        # tightness is a number in (0, 1] for every claim on these plants, reached at a
        # recorded time, with both sides and an error estimate from the half-step rerun
        assert c.max_ratio is not None and 0 < c.max_ratio <= 1, c
        assert c.worst_t is not None and 0 <= c.worst_t <= rep.horizon
        assert c.lhs is not None and c.rhs is not None and c.lhs <= c.rhs
        assert c.error_estimate is not None and c.error_source.startswith("half-step rerun")
    assert rep.exit_code == 0
    # several zoom-in intervals are seen (auto horizon t0_bound + 4 T)
    assert rep.curves is not None and len(rep.curves.zoom_in_times) >= 4


def test_theorem2_uses_the_input_mode_equations(report2: ValidationReport) -> None:
    assert report2.theorem == 2
    refs = {c.id: c.paper_ref for c in report2.claims}
    assert "t0input" in refs["lemma1_t0"]
    assert "bound_in_time_t0input" in refs["lemma1_at_t0"]
    assert "norm_X_winput" in refs["lemma2_interval"]
    assert "stability_result_uinput" in refs["thm_bound_printed"]


def test_json_has_the_issue_shape(report1: ValidationReport) -> None:
    d = report1.to_json()
    assert d["verdict"] == "certified" and d["exit_code"] == 0
    assert {"id", "paper_ref", "status", "max_ratio", "worst_t", "lhs", "rhs",
            "error_estimate", "reason"} <= set(d["claims"][0])
    assert [c["status"] for c in d["claims"]] == ["holds"] * len(CLAIM_IDS)


def test_E4_printed_bound_fails_for_small_N0_the_corrected_one_holds(
        check1: CheckResult) -> None:
    """errata E4: at t = 0 the printed bound gamma N0^p is below N0 when N0 is small."""
    rep = validate_plant(check1.plant, check1,
                         ValidationOptions(X0=(Fraction(1, 10**12), 0), u0=0))
    printed = rep.claim("thm_bound_printed")
    assert printed.status is ClaimStatus.VIOLATED
    assert printed.worst_t == 0.0 and printed.max_ratio is not None and printed.max_ratio > 100
    assert printed.lhs == pytest.approx(1e-12, rel=1e-9)  # N0 itself, sampled at t = 0
    assert rep.claim("thm_bound_corrected").status is ClaimStatus.HOLDS
    assert rep.exit_code == 1


def _scaled(result: CheckResult, name: str, factor: Fraction) -> CheckResult:
    e = result.constants[name]
    assert e.lower is not None and e.upper is not None and e.mid is not None
    new = dataclasses.replace(e, lower=e.lower * factor, upper=e.upper * factor,
                              mid=e.mid * float(factor))
    return dataclasses.replace(result, constants={**result.constants, name: new})


@pytest.mark.parametrize("name, factor, claim", [
    ("M1", Fraction(1, 10), "equivalence"),  # max ratio 0.51 becomes 5.1
    ("M2", Fraction(10), "equivalence"),
    ("bound_coefficient", Fraction(1, 10**12), "thm_bound_corrected"),
    ("gamma", Fraction(1, 10**12), "thm_bound_printed"),  # via N0 re-derivation below
    ("t0_bound", Fraction(1, 10), "lemma1_t0"),
    ("M2", Fraction(1, 1000), "bound_i2"),  # (Mbar would move the simulated event too)
    ("delta", Fraction(1000), "lemma2_interval"),  # the transient M0 e^{-delta t} vanishes
])
def test_a_broken_constant_makes_its_claim_violated(check1: CheckResult, name: str,
                                                    factor: Fraction, claim: str) -> None:
    """The claims can fail: a constant scaled the wrong way is caught (the simulation itself
    still uses the true constants, only the claims' right sides change)."""
    broken = _scaled(check1, name, factor)
    if name == "gamma":
        broken = _scaled(broken, "bound_paper_t0", factor)
    rep = validate_plant(check1.plant, broken)
    c = rep.claim(claim)
    assert c.status is ClaimStatus.VIOLATED, c
    assert c.lhs is not None and c.rhs is not None and c.error_estimate is not None
    assert c.lhs - c.rhs > c.error_estimate
    assert rep.exit_code == 1


def test_n0_rederivation_matches_the_check(check1: CheckResult) -> None:
    """Overriding X0, u0 with the plant's own values re-derives t0_bound, gamma N0^p and the
    corrected coefficient; they must agree with the check's to float accuracy."""
    plant = check1.plant
    same = ValidationOptions(X0=tuple(plant.initial.X0), u0=Fraction(10))
    a = validate_plant(plant, check1, dataclasses.replace(same, error_estimate=False))
    b = validate_plant(plant, check1, ValidationOptions(error_estimate=False))
    for x, y in zip(a.claims, b.claims, strict=True):
        assert x.status is y.status
        assert x.rhs == pytest.approx(y.rhs, rel=1e-12)  # both ways are ball evaluations


def test_not_certified_plant_is_not_applicable_with_ratios_for_information() -> None:
    rep = validate_plant(read_plant("examples/paper_as_printed.json"),
                         options=ValidationOptions(horizon=5.0))
    assert rep.verdict is Verdict.NOT_CERTIFIED
    assert all(c.status is ClaimStatus.NOT_APPLICABLE for c in rep.claims)
    assert all("does not cover" in c.reason for c in rep.claims)
    eq = rep.claim("equivalence")
    assert eq.max_ratio is not None and 0 < eq.max_ratio <= 1  # evaluated, for information
    assert rep.exit_code == 3


def test_law_that_cannot_be_formed_reports_why() -> None:
    rep = validate_plant(read_plant("examples/small_gain_fails.json"))
    assert rep.trajectory is None and rep.exit_code == 3
    assert all("needs Mbar" in c.reason for c in rep.claims)


def test_without_error_estimate_the_source_says_so(check1: CheckResult) -> None:
    rep = validate_plant(check1.plant, check1, ValidationOptions(error_estimate=False,
                                                                 horizon=8.0))
    assert rep.error_source == "none (no rerun)"
    assert rep.claim("equivalence").error_source == "none (no rerun)"


def test_auto_horizon_is_capped_with_a_note(check1: CheckResult) -> None:
    rep = validate_plant(check1.plant, check1, ValidationOptions(max_steps=500,
                                                                 error_estimate=False))
    assert rep.horizon == pytest.approx(5.0)
    assert any("capped" in n for n in rep.notes)


def test_bad_options_are_refused(check1: CheckResult) -> None:
    with pytest.raises(ValidationInputError, match="X0 override has 3 entries"):
        validate_plant(check1.plant, check1, ValidationOptions(X0=(1, 2, 3)))
    with pytest.raises(ValidationInputError, match="horizon"):
        validate_plant(check1.plant, check1, ValidationOptions(horizon=-1.0))
    with pytest.raises(ValidationInputError, match="dt"):
        validate_plant(check1.plant, check1, ValidationOptions(dt=0.0))


def test_public_names_are_pinned() -> None:
    import certify.validate as v

    assert v.__all__ == ["CLAIM_IDS", "ClaimResult", "ClaimStatus", "ValidationCurves",
                         "ValidationOptions", "ValidationReport", "validate_plant"]
    assert CLAIM_IDS == ("thm_bound_printed", "thm_bound_corrected", "lemma1_t0",
                         "lemma1_at_t0", "lemma2_interval", "bound_i2", "no_saturation",
                         "equivalence")


def test_equivalence_holds_when_e_A_dx_is_full(tmp_path: Path) -> None:
    """A plant whose e^{A dx} has an entry below the diagonal (the paper's A is triangular):
    the recorded ||w||_inf once made eq. equivalence fail by 10% here."""
    doc = {"format": "certify/plant@1", "name": "full A", "A": [[1.44, -0.63], [-0.81, -0.37]],
           "B": [0, 1], "K": [16.763, -4.874], "D": "0.5",
           "quantizer": {"mode": "state", "type": "uniform", "M": 1, "Delta": "2e-13"},
           "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto",
                      "epsilon": "auto", "nu": "auto", "mu0": "1e-3", "tau": "0.76"},
           "initial": {"X0": [-21, -59], "u0": 106}, "simulation": {"horizon": 5, "dt": "0.01"}}
    f = tmp_path / "full.json"
    f.write_text(json.dumps(doc))
    rep = validate_plant(read_plant(str(f)), options=ValidationOptions(horizon=3.0))
    eq = rep.claim("equivalence")
    assert rep.verdict is Verdict.CERTIFIED
    assert eq.status is ClaimStatus.HOLDS and eq.max_ratio is not None
    assert 0.9 < eq.max_ratio <= 1.0  # tight here (open loop, u = 0 after t = D)
