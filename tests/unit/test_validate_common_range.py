"""certify.validate judges every claim on the times both runs cover (the run at dt and the
half-step rerun) and says which; "tau": "auto" is simulated with the check's resolved tau."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from certify.check import run_check
from certify.spec.reader import read_plant
from certify.validate import ClaimStatus, ValidationOptions, ValidationReport, validate_plant

ROOT = Path(__file__).resolve().parents[2]
T1 = ROOT / "examples" / "paper_theorem1_holds.json"
T2 = ROOT / "examples" / "input_theorem2_holds.json"


@pytest.fixture(scope="module")
def report2() -> ValidationReport:
    # the auto horizon 55.196...: 5520 steps of 0.01 (to 55.2) but 11039 of 0.005 (to 55.195)
    return validate_plant(read_plant(str(T2)))


def test_the_horizon_is_trimmed_to_what_both_runs_cover(report2: ValidationReport) -> None:
    assert report2.trajectory is not None
    end = float(report2.trajectory.t[-1])
    common = report2.common_horizon
    assert common is not None and common < end
    assert any(f"claims are judged up to t = {common:.6g}" in n for n in report2.notes)
    assert report2.to_json()["common_horizon"] == pytest.approx(common, rel=1e-12)
    for c in report2.claims:
        assert c.status is ClaimStatus.HOLDS, (c.id, c.reason)
        assert c.judged_range is not None and c.judged_range[1] <= common, c
        assert c.worst_t is not None and c.worst_t <= common
    # the series claims lose exactly the coarse run's last time, and say so
    bound = report2.claim("thm_bound_printed")
    assert bound.unjudged_times == 1 and f"first at t = {end:.6g}" in bound.reason
    # judged up to the coarse run's last grid time within the common range
    last = float(report2.trajectory.t[-2])
    assert last <= common and bound.judged_range == (0.0, last)
    assert bound.to_json()["judged_range"] == [0.0, float(f"{last:.12g}")]


def test_without_a_rerun_everything_recorded_is_judged() -> None:
    plant = read_plant(str(T2))
    rep = validate_plant(plant, run_check(plant), ValidationOptions(error_estimate=False,
                                                                    horizon=20.0))
    assert rep.trajectory is not None and rep.common_horizon == float(rep.trajectory.t[-1])
    assert all(c.unjudged_times == 0 for c in rep.claims)
    assert not any("judged up to" in n for n in rep.notes)


def test_tau_auto_is_simulated_with_the_checks_choice(tmp_path: Path) -> None:
    """Formerly an internal error (float("auto")) on every plant with "tau": "auto"."""
    doc = json.loads(T1.read_text())
    doc["design"]["tau"] = "auto"
    auto = tmp_path / "auto.json"
    auto.write_text(json.dumps(doc))
    plant = read_plant(str(auto))
    result = run_check(plant)
    tau = result.params["tau"]
    doc["design"]["tau"] = f"{tau.numerator}/{tau.denominator}"
    fixed = tmp_path / "fixed.json"
    fixed.write_text(json.dumps(doc))
    opts = ValidationOptions(horizon=12.0, error_estimate=False)
    a = validate_plant(plant, result, opts)
    b = validate_plant(read_plant(str(fixed)), None, opts)
    assert a.trajectory is not None and b.trajectory is not None
    assert tau != 1 and a.claims == b.claims
    assert a.trajectory.switch_times == b.trajectory.switch_times
