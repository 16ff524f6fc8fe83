"""``"tau": "auto"``: the documented rule, an exact rational, enclosed and certified like every
other auto parameter, accepted by the independent checker."""

from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import verify_bytes
from certify.design_help.tau import tau_rule
from certify.spec.reader import read_plant

ROOT = Path(__file__).resolve().parents[2]
MOTOR = ROOT / "examples" / "dc_motor_lqr.json"


def _zoom_term(r, tau: float) -> float:
    c = {k: r.constants[k].mid for k in ("M2", "Omega")}
    M, mu0 = float(r.params["M"]), float(r.params["mu0"])
    return c["M2"] * M * math.exp(2 * r.constants["norm_A"].mid * tau) * mu0 / c["Omega"]


def test_tau_auto_is_the_largest_tau_with_zoom_out_term_at_most_M1() -> None:
    r = run_check(read_plant(str(MOTOR)))
    tau = r.params["tau"]
    assert r.param_sources["tau"] == "auto" and isinstance(tau, Fraction)
    assert tau == Fraction(2533, 10000)
    M1 = r.constants["M1"].mid
    assert _zoom_term(r, float(tau)) <= M1
    # rounded down to 4 digits: one unit in the 4th digit more already exceeds M1
    assert _zoom_term(r, float(tau) + 2e-4) > M1


def test_tau_auto_is_recorded_and_the_checker_accepts_it() -> None:
    r = run_check(read_plant(str(MOTOR)))
    cert = to_json(r)  # certified, or inconclusive on exp_bound (see test_design_help_notes)
    assert json.loads(cert)["params"]["tau"] == "2533/10000"
    out = verify_bytes(cert.encode())
    assert out.status == "accepted", out.message


def test_tau_auto_gamma_no_larger_than_for_tau_1() -> None:
    doc = json.loads(MOTOR.read_text())
    auto = run_check(read_plant(doc))
    doc["design"]["tau"] = 1
    one = run_check(read_plant(doc))
    assert auto.constants["gamma"].upper < one.constants["gamma"].lower


def test_rule_falls_back_when_the_zoom_out_term_always_exceeds_M1() -> None:
    c = {"norm_A": 2.0, "M1": 1.5, "M2": 0.5, "Omega": 0.1, "M3": 1.0}
    t = tau_rule(1, c, M=10.0, mu0=1.0)  # M2 M mu0 / Omega = 50 > M1 already at tau = 0
    assert t == math.log(2) / 4
    assert tau_rule(1, {"norm_A": 0.0, "M1": 1, "M2": 1, "Omega": 0.5}, 1.0, 1.0) is None


def test_reader_accepts_tau_auto_in_any_case_hint() -> None:
    doc = json.loads(MOTOR.read_text())
    doc["design"]["tau"] = "Auto"
    try:
        read_plant(doc)
    except ValueError as exc:
        assert "/design/tau" in str(exc) and 'did you mean "auto"' in str(exc)
    else:
        raise AssertionError("'Auto' must be refused with a hint")
