"""Generator vs checker: every certificate the writer produces is accepted; corruptions are not.

Plants: every examples/*.json plus a few generated ones (n = 1, 2, 3; state and input mode;
certified and not).  Corruptions: every numeric field of the constants and margins
nudged by one unit in its last written digit in the unsafe direction, parameters changed, a hint
matrix that is not positive definite, a norm hint below the norm, a changed plant with the old
hash, a dropped hypothesis, a wrong theorem number, a flipped verdict, a truncated file.
"""

from __future__ import annotations

import copy
import functools
import glob
import json
import re
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from certify.certificate.writer import to_json
from certify.check import run_check
from certify.checker.verify import verify_bytes
from certify.spec.reader import parse_plant_bytes, read_plant

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(glob.glob(str(ROOT / "examples" / "*.json")))


def _plant(name: str, A: Any, B: Any, K: Any, D: Any, mode: str, Delta: str, design: dict[str, Any],
           X0: Any, u0: Any) -> bytes:
    doc = {"format": "certify/plant@1", "name": name, "A": A, "B": B, "K": K, "D": D,
           "quantizer": {"mode": mode, "type": "uniform", "M": 2, "Delta": Delta},
           "design": {"mu0": 1, "tau": 1, **design}, "initial": {"X0": X0, "u0": u0}}
    return json.dumps(doc).encode()


_FIXED = {"lambda": 40, "sigma": "1/2", "M_sigma": 2, "epsilon": "1/10", "nu": "1/10"}
#: generated plants: A in companion form with B = e_n, so K places the closed-loop poles
GENERATED = {
    "n2_certified": _plant("paper plant, small step", [[-1, 1], [0, 1]], [0, 1], [0, -3], 1,
                           "state", "1e-9", _FIXED, [10, 0], 10),
    "n2_coarse": _plant("paper plant, coarse step", [[-1, 1], [0, 1]], [0, 1], [0, -3], 1,
                        "state", "0.02", _FIXED, [10, 0], 10),
    "n1_input": _plant("scalar, input quantization", [[1]], [1], [-3], "1/2", "input", "1e-8",
                       {**_FIXED, "lambda": 20, "M_sigma": "3/2"}, [1], {"x": [0, "1/2"],
                                                                          "u": [1, -2]}),
    "n3_state": _plant("triple chain", [[0, 1, 0], [0, 0, 1], [1, 0, 0]], [0, 0, 1],
                       [-7, -11, -6], "1/4", "state", "1e-12",
                       {"lambda": 200, "sigma": "1/2", "M_sigma": 20, "epsilon": "1/10",
                        "nu": "1/10"}, [1, 0, 0], 0),
    # A + BK + sigma I = [[-1/2, 1], [-1, -3/2]]: F + F^T <= 0, so S = 1 exactly at t = 0 and
    # M_sigma = 1 is proved only by the dissipative evidence (no partition can reach it)
    "n2_dissipative": _plant("dissipative closed loop, M_sigma = 1", [[-1, 1], [0, 1]], [0, 1],
                             [-1, -3], 1, "state", "1e-9", {**_FIXED, "M_sigma": 1}, [10, 0],
                             10),
    # an expression u0: sup |u0| is re-derived on the hinted pieces (hints/u0_sup)
    "n2_expr_u0": _plant("paper plant, expression u0", [[-1, 1], [0, 1]], [0, 1], [0, -3], 1,
                         "state", "1e-9", _FIXED, [10, 0], "10*cos(3*x - 1) + sin(x)^2 - x/2"),
    # A + BK has eigenvalues -1 +- 2i and sigma = 1: e^{Gt} rotates for ever (no tail), so
    # exp_bound rests on one Lyapunov matrix for all t (hints/exp_bound/upper/lyapunov)
    "n2_oscillatory": _plant("shifted loop on the imaginary axis", [[0, 1], [0, 0]], [0, 1],
                             [-5, -2], "1/10", "state", "1e-12",
                             {**_FIXED, "lambda": 400, "sigma": 1, "M_sigma": 5}, [1, 0], 0),
    # all "auto": sigma = 19/40 leaves A + BK + sigma I a slow mode (-1/40) under a non-normal
    # coupling; the checker's product of 500 steps amplified its radius ~1e70 (it re-anchors)
    "n2_slow_mode": _plant("slow mode after the shift", [[0, 1], [0, 0]], [0, 1],
                           ["-1/2", "-3/2"], "1/10", "state", "1e-12",
                           {"lambda": "auto", "sigma": "auto", "M_sigma": "auto",
                            "epsilon": "auto", "nu": "auto"}, [0, 0], 1),
    # sigma at the decay rate 2: A + BK + sigma I has the simple eigenvalue 0, so S = |Pi| is
    # approached only as t -> oo; auto leaves 1e-5 of headroom, which the checker's partition
    # reaches in ~15 000 steps (1e-8 would need millions)
    "n2_asymptotic": _plant("sup approached as t -> oo", [[0, 1], ["5/3", 2]], [0, 1],
                            ["-20/3", "-13/2"], "1/2", "input", "1e-12",
                            {**_FIXED, "lambda": 200, "sigma": 2, "M_sigma": "auto"},
                            [1, "-5/4"], "sqrt(1 + x^2)"),
    "n2_auto": _plant("paper plant, auto", [[-1, 1], [0, 1]], [0, 1], [0, -3], 1, "state",
                      "1e-9", {"lambda": "auto", "sigma": 1, "M_sigma": "auto",
                               "epsilon": "auto", "nu": "auto"}, [10, 0], 10),
}


@functools.cache
def certificate(key: str) -> str:
    plant = parse_plant_bytes(GENERATED[key], f"<{key}>") if key in GENERATED else read_plant(key)
    return to_json(run_check(plant))


def _status(text: str) -> tuple[str, str]:
    o = verify_bytes(text.encode())
    return o.status, o.item


@pytest.mark.parametrize("key", EXAMPLES + sorted(GENERATED))
def test_generator_certificates_are_accepted(key: str) -> None:
    text = certificate(key)
    assert _status(text) == ("accepted", "")
    assert certificate(key) == text  # cached; determinism is tested below on fresh runs


def test_certificate_is_deterministic() -> None:
    plant = parse_plant_bytes(GENERATED["n2_coarse"], "<n2_coarse>")
    assert to_json(run_check(plant)) == to_json(run_check(plant))


def test_paper_example_records_the_failure_at_t0() -> None:
    cert = json.loads(certificate(str(ROOT / "examples" / "paper_as_printed.json")))
    exp = next(c for c in cert["checks"] if c["id"] == "exp_bound")
    assert exp["verdict"] == "false" and cert["verdict"] == "not-certified"
    assert Fraction(exp["margin"]["upper"]) < 0  # M_sigma - sup |e^{Gt}| < 0


# ------------------------------------------------------------------------------ corruptions

_SCI = re.compile(r"(-?)([0-9])(?:\.([0-9]+))?e(-?[0-9]+)")


def nudge(text: str, up: bool) -> str:
    """One unit in the last written digit, up or down (exact, as "Ne-K")."""
    if text == "0":
        return "1e0" if up else "-1e0"
    m = _SCI.fullmatch(text)
    assert m, text
    digits = m[2] + (m[3] or "")
    n = int(digits) * (-1 if m[1] else 1)
    return f"{n + (1 if up else -1)}e{int(m[4]) - (len(digits) - 1)}"


def _numeric_fields(cert: dict[str, Any]) -> list[tuple[str, list[Any], str]]:
    """(name, path to the interval, endpoint) for every enclosure endpoint."""
    out = []
    for k, v in cert["constants"].items():
        if v["lower"] is not None:
            out += [(f"constants/{k}", ["constants", k], e) for e in ("lower", "upper")]
    for i, c in enumerate(cert["checks"]):
        if c["margin"] is not None:
            out += [(f"checks/{c['id']}/margin", ["checks", i, "margin"], e)
                    for e in ("lower", "upper")]
    return out


# n2_certified and n1_input carry the dissipative exp_bound evidence, n3_state a partition
CORRUPTED = ["n2_certified", "n1_input", "n3_state", "n2_expr_u0",
             str(ROOT / "examples" / "paper_as_printed.json")]


@pytest.mark.parametrize("key", CORRUPTED)
def test_every_numeric_field_nudged_unsafely_is_rejected(key: str) -> None:
    cert = json.loads(certificate(key))
    fields = _numeric_fields(cert)
    assert len(fields) > 40
    missed = []
    for name, path, end in fields:
        bad = copy.deepcopy(cert)
        node = bad
        for p in path:
            node = node[p]
        node[end] = nudge(node[end], up=(end == "lower"))
        status, item = _status(json.dumps(bad))
        if status != "rejected" or not item.startswith(name):
            missed.append((name, end, node[end], status, item))
    assert missed == []


@pytest.mark.parametrize("key", CORRUPTED)
def test_changed_parameters_are_rejected(key: str) -> None:
    cert = json.loads(certificate(key))
    for k, v in cert["params"].items():
        bad = copy.deepcopy(cert)
        # M_hat enters no constant, only P3 (M_hat < Delta/2): a changed M_hat that keeps P3
        # true is a true certificate, so push it past Delta/2
        new = Fraction(cert["params"]["Delta"]) if k == "M_hat" else Fraction(v) * Fraction(1001,
                                                                                             1000)
        bad["params"][k] = str(new)
        status, item = _status(json.dumps(bad))
        assert status == "rejected", (k, status, item)


def _mutate(key: str, f: Any) -> tuple[str, str]:
    cert = json.loads(certificate(key))
    f(cert)
    return _status(json.dumps(cert))


def test_hint_matrix_not_positive_definite_is_rejected() -> None:
    def bad_p(c: dict[str, Any]) -> None:
        up = c["hints"]["exp_bound"]["upper"]
        up["P"] = [["1", "2", "0"], ["2", "1", "0"], ["0", "0", "1"]]  # indefinite

    assert _mutate("n3_state", bad_p) == ("rejected", "checks/exp_bound/margin")

    def bad_clo(c: dict[str, Any]) -> None:
        c["hints"]["exp_bound"]["upper"]["c_lo"] = "10"  # P - 10 I is not PSD

    assert _mutate("n3_state", bad_clo) == ("rejected", "checks/exp_bound/margin")


def test_dissipative_evidence() -> None:
    cert = json.loads(certificate("n2_dissipative"))
    exp = next(c for c in cert["checks"] if c["id"] == "exp_bound")
    assert cert["hints"]["exp_bound"]["upper"] == {"dissipative": True}
    assert exp["verdict"] == "true" and exp["margin"] == {"lower": "0", "upper": "0"}
    assert cert["verdict"] == "certified"

    def claim_dissipative(c: dict[str, Any]) -> None:
        c["hints"]["exp_bound"]["upper"] = {"dissipative": True}

    # the triple chain's companion-form F has F + F^T indefinite: the claim must not pass
    assert _mutate("n3_state", claim_dissipative) == ("rejected", "checks/exp_bound/margin")


def test_u0_sup_hint_corruptions_are_rejected() -> None:
    cert = json.loads(certificate("n2_expr_u0"))
    hint = cert["hints"]["u0_sup"]
    assert len(hint["breaks"]) > 2 and hint["breaks"][0] == "0" and hint["breaks"][-1] == "1"

    def coarse(c: dict[str, Any]) -> None:  # one piece: a valid but looser upper bound
        c["hints"]["u0_sup"]["breaks"] = ["0", "1"]

    def short(c: dict[str, Any]) -> None:  # the pieces stop before D
        c["hints"]["u0_sup"]["breaks"] = c["hints"]["u0_sup"]["breaks"][:-1]

    def elsewhere(c: dict[str, Any]) -> None:  # the witness point moved off the maximum
        c["hints"]["u0_sup"]["at"] = "1/2"

    for f in (coarse, short, elsewhere):
        assert _mutate("n2_expr_u0", f) == ("rejected", "constants/bound_coefficient"), f

    def missing(c: dict[str, Any]) -> None:
        del c["hints"]["u0_sup"]

    assert _mutate("n2_expr_u0", missing)[0] == "malformed"


def test_lyapunov_evidence() -> None:
    cert = json.loads(certificate("n2_oscillatory"))
    assert cert["verdict"] == "certified"
    assert set(cert["hints"]["exp_bound"]["upper"]) == {"lyapunov"}

    def loose(c: dict[str, Any]) -> None:  # c_hi / c_lo above M_sigma^2 - margin
        ly = c["hints"]["exp_bound"]["upper"]["lyapunov"]
        ly["c_hi"] = str(Fraction(ly["c_hi"]) * 2)

    def skew(c: dict[str, Any]) -> None:  # P not symmetric
        ly = c["hints"]["exp_bound"]["upper"]["lyapunov"]
        ly["P"][0][1] = str(Fraction(ly["P"][0][1]) + 1)

    def identity(c: dict[str, Any]) -> None:  # P = I: G^T + G is indefinite here
        c["hints"]["exp_bound"]["upper"]["lyapunov"].update(P=[["1", "0"], ["0", "1"]],
                                                             c_lo="1", c_hi="1")

    for f in (loose, skew, identity):
        assert _mutate("n2_oscillatory", f) == ("rejected", "checks/exp_bound/margin"), f


def test_a_proof_the_evidence_cannot_carry_is_undecided_everywhere(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # the sweep proves exp_bound; when no evidence the checker accepts reaches M_sigma (here: no
    # partition is found), the check itself leaves it undecided: one verdict, and it verifies
    from certify.constants import exp_bound_proof

    monkeypatch.setattr(exp_bound_proof, "partition_proof", lambda *a, **k: None)
    result = run_check(parse_plant_bytes(GENERATED["n3_state"], "<n3_state>"))
    exp = result.check("exp_bound")
    assert exp.verdict.value == "unknown" and "independent checker" in exp.detail
    assert result.verdict.value == "inconclusive" and result.verdict.exit_code == 3
    cert = json.loads(to_json(result))
    assert next(c for c in cert["checks"] if c["id"] == "exp_bound")["verdict"] == "unknown"
    assert cert["verdict"] == "inconclusive"
    assert _status(json.dumps(cert)) == ("accepted", "")


def test_certified_needs_every_constant() -> None:
    def blank(c: dict[str, Any]) -> None:
        c["constants"]["gamma"].update(lower=None, upper=None, mid=None, reason="test")

    assert _mutate("n2_certified", blank) == ("rejected", "verdict")

    def blank_inconclusive(c: dict[str, Any]) -> None:
        blank(c)
        c["verdict"] = "inconclusive"

    assert _mutate("n2_certified", blank_inconclusive) == ("accepted", "")


def test_norm_hint_below_the_norm_is_rejected() -> None:
    def low(c: dict[str, Any]) -> None:
        c["hints"]["norm_A"]["upper"] = "1.6"  # |A| = 1.618...

    assert _mutate("n2_certified", low) == ("rejected", "hints/norm_A")


def test_changed_plant_with_old_hash_is_rejected() -> None:
    def change(c: dict[str, Any]) -> None:
        c["plant"]["text"] = c["plant"]["text"].replace('"M": 2', '"M": 3')

    cert = json.loads(certificate("n2_certified"))
    assert '"M": 2' in cert["plant"]["text"]
    assert _mutate("n2_certified", change) == ("rejected", "plant/sha256")


def test_dropped_hypothesis_is_rejected() -> None:
    for cid in ("small_gain", "exp_bound", "delta_over_M"):
        def drop(c: dict[str, Any], cid: str = cid) -> None:
            c["checks"] = [x for x in c["checks"] if x["id"] != cid]

        assert _mutate("n2_certified", drop) == ("rejected", f"checks/{cid}")


def test_wrong_theorem_number_is_rejected() -> None:
    def two(c: dict[str, Any]) -> None:
        c["theorem"] = 2

    assert _mutate("n2_certified", two) == ("rejected", "theorem")


def test_unsupported_verdicts_are_rejected() -> None:
    def certified(c: dict[str, Any]) -> None:
        c["verdict"] = "certified"

    paper = str(ROOT / "examples" / "paper_as_printed.json")
    assert _mutate(paper, certified) == ("rejected", "verdict")

    def flip(c: dict[str, Any]) -> None:
        for x in c["checks"]:
            if x["verdict"] == "false":
                x["verdict"] = "true"
        c["verdict"] = "certified"

    status, item = _mutate(paper, flip)
    assert status == "rejected" and item.startswith("checks/")


def test_truncated_file_is_malformed() -> None:
    text = certificate("n2_certified")
    for cut in (0, 1, len(text) // 2, len(text) - 3):
        assert _status(text[:cut])[0] == "malformed"


def test_not_certified_claim_is_accepted_when_it_checks_out() -> None:
    # the coarse step fails delta_over_M; the certificate says so and the checker agrees
    cert = json.loads(certificate("n2_coarse"))
    assert cert["verdict"] == "not-certified"
    assert _status(json.dumps(cert)) == ("accepted", "")
