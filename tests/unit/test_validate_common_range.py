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
    # the auto horizon 55.196...: 5520 steps of 0.01 reach 55.2, 11039 of 0.005 only 55.195;
    # the rerun is run to the coarse run's end, so nothing is left without an error estimate
    return validate_plant(read_plant(str(T2)))


def test_the_rerun_covers_the_whole_run(report2: ValidationReport) -> None:
    """Formerly the last time had no half-step sample (an "unresolved" claim when lhs > rhs
    there); now every applicable recorded time is judged and the output says up to where."""
    assert report2.trajectory is not None
    end = float(report2.trajectory.t[-1])
    assert end > report2.horizon  # the grid rounds the horizon up here: the case in point
    assert report2.common_horizon == end
    assert report2.to_json()["common_horizon"] == float(f"{end:.12g}")
    assert not any("judged up to" in n for n in report2.notes)
    for c in report2.claims:
        assert c.status is ClaimStatus.HOLDS and c.unjudged_times == 0, (c.id, c.reason)
        assert c.judged_range is not None and c.judged_range[1] <= end
        assert "judged on" not in c.reason
    for cid in ("thm_bound_printed", "equivalence", "bound_i2"):
        r = report2.claim(cid).judged_range
        assert r is not None and r[1] == end, cid
    assert report2.claim("thm_bound_printed").to_json()["judged_range"] == [0.0, end]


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
