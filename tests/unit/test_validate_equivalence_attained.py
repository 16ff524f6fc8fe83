"""Why the campaign saw ``equivalence`` at max lhs/rhs = 1.0 (seed 12, case 151): the upper
side of eq. (equivalence), |X| + ||w|| <= M1 (|X| + ||u||), is *attained* by construction for
n = 1, A > 0, D |B| <= 1 whenever u = 0 on all of [0, D] (eq. M1: M1 = |K| e^{|A| D}
max(1, D |B|) + 1; with u = 0, w(x) = -K e^{A x} X, so ||w||_inf = |K| e^{A D} |X| exactly).
Under input quantization this happens at t = 0 when u0 = 0 and whenever the quantized input
has been 0 for a whole delay.  It is no bug: the float evaluation cannot confirm an equality,
so the claim is ``within-error`` (neither confirmed nor refuted), never ``holds``, never
``violated``.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from certify.check import run_check
from certify.cli.main import main
from certify.strategies import docs as dk
from certify.validate import ValidationOptions, validate_plant
from certify.validate.bounds import claim_constants
from certify.validate.claims import ClaimStatus
from certify.validate.simulation import run_switched, switching_constants

# the campaign's case 151 of seed 12 (default profile), with X0 = 1 and u0 = 0
CASE_151: dict[str, Any] = {
    "format": "certify/plant@1", "name": "campaign seed 12, case 151 (X0 = 1, u0 = 0)",
    "A": [["3/4"]], "B": ["1"], "K": ["-11/4"], "D": "9/20",
    "quantizer": {"type": "uniform", "mode": "input", "Delta": "941/1000000", "M": "5",
                  "floor": "standard"},
    "design": {"M_sigma": "100000001/100000000", "epsilon": "4217/1000000",
               "lambda": "5249/1000", "mu0": "100", "nu": "4217/1000000", "sigma": "19/10",
               "tau": "1"},
    "initial": {"X0": ["1"], "u0": "0"}, "simulation": {"dt": "9/800"}}


def _doc(A: str = "3/4") -> dict[str, Any]:
    return dict(CASE_151, A=[[A]])


@pytest.mark.parametrize("A", ["3/4", "-3/4"])
def test_the_upper_side_is_attained_iff_u_is_zero_and_A_positive(A: str) -> None:
    plant = dk.plant_from_doc(_doc(A))
    res = run_check(plant)
    sc, why = switching_constants(res)
    assert sc is not None, why
    s = run_switched(plant, sc, 40, 2.0, float(res.params["tau"])).series
    cc = claim_constants(res, plant, False)
    assert cc.M1_lo is not None
    zero_u = np.flatnonzero(s.norm_u == 0.0)
    assert zero_u.size > 0 and zero_u[0] == 0  # u0 = 0, and again later
    ratio = s.norm_Xw[zero_u] / (cc.M1_lo * s.norm[zero_u])
    if A == "3/4":  # e^{A x} peaks at x = D: ||w|| = |K| e^{|A| D} |X|, the bound itself
        assert np.all(np.abs(ratio - 1.0) < 1e-14), ratio.max()
    else:  # A < 0: e^{A x} peaks at x = 0, ||w|| = |K| |X| < |K| e^{|A| D} |X|
        bound = (1 + 11 / 4) / (1 + 11 / 4 * np.exp(0.75 * 0.45))
        assert np.all(ratio < bound * (1 + 1e-12)), ratio.max()


def test_an_attained_bound_is_within_error_not_holds_nor_violated() -> None:
    plant = dk.plant_from_doc(_doc())
    res = run_check(plant)
    c = validate_plant(plant, res, ValidationOptions(horizon=2.0)).claim("equivalence")
    assert c.status is ClaimStatus.WITHIN_ERROR, c.reason
    assert c.max_ratio is not None and abs(c.max_ratio - 1.0) < 1e-14
    lo = validate_plant(plant, res, ValidationOptions(horizon=2.0, X0=(Fraction(1),),
                                                      u0=Fraction(1, 10)))
    # with u0 = 1/10 the quantized input is never 0 for a whole delay within t <= 2: the
    # bound is not attained and the claim holds beyond the error estimate
    c = lo.claim("equivalence")
    assert c.status is ClaimStatus.HOLDS and c.max_ratio is not None and c.max_ratio < 0.999


def test_cli_json_reports_within_error_and_exits_5(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "case151.json"
    f.write_text(json.dumps(_doc()))
    out_dir = tmp_path / "v"
    assert main(["validate", str(f), "--horizon", "2", "--format", "json",
                 "--out", str(out_dir)]) == 5
    d = json.loads(capsys.readouterr().out)
    status = {c["id"]: c["status"] for c in d["claims"]}
    assert status.pop("equivalence") == "within-error"
    assert set(status.values()) == {"holds"} and d["exit_code"] == 5
    eq = next(c for c in d["claims"] if c["id"] == "equivalence")
    assert eq["reason"].startswith("within the error estimate at ")
    assert json.loads((out_dir / "validation.json").read_text()) == d
    assert main(["validate", str(f), "--horizon", "2"]) == 5
    text = capsys.readouterr().out
    assert "? equivalence" in text and "? within the error estimate" in text
