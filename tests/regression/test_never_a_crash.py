"""Never a crash, never a crash read as a verdict.

Each plant below once ended in a traceback with exit 1 (read as "not certified") or produced a
certificate that ``certify verify`` called malformed.  Now ``certify check`` gives a verdict with
no traceback, the certificate it writes is accepted by the independent checker, and an internal
error of any kind exits 70 with one stderr line (docs/conventions.md, "Magnitudes"; README.md,
"Exit codes").
"""

from __future__ import annotations

import copy
import json
import warnings
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from certify.checker.verify import verify_bytes
from certify.cli.main import EXIT_INTERNAL, main

GOOD = Path(__file__).resolve().parents[2] / "examples" / "paper_theorem1_holds.json"


def _good() -> dict[str, Any]:
    doc: dict[str, Any] = json.loads(GOOD.read_text())
    return doc


def _scalar(A: str, K: str, D: str, tau: str) -> dict[str, Any]:
    """n = 1, B = 1, A + BK = -1: every hypothesis holds for a fine enough quantizer."""
    return {"format": "certify/plant@1", "name": "large |A|", "A": [[A]], "B": ["1"], "K": [K],
            "D": D, "quantizer": {"mode": "state", "type": "uniform", "M": "2", "Delta": "1e-40"},
            "design": {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                       "nu": "auto", "mu0": "1", "tau": tau},
            "initial": {"X0": ["1"], "u0": "1"}}


def _check(tmp_path: Path, capsys: pytest.CaptureFixture[str], doc: dict[str, Any]
           ) -> tuple[int, dict[str, Any], str]:
    path = tmp_path / "plant.json"
    path.write_text(json.dumps(doc))
    rc = main(["check", str(path), "--format", "json"])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and rc != EXIT_INTERNAL, err
    cert: dict[str, Any] = json.loads(out)
    assert cert["verdict"] == {0: "certified", 1: "not-certified", 3: "inconclusive"}[rc]
    outcome = verify_bytes(out.encode())
    assert (outcome.status, outcome.item) == ("accepted", ""), outcome.message
    return rc, cert, err


@pytest.mark.parametrize("A, K, D, tau", [
    ("1e6", "-1000001", "1e-6", "1e5"),  # Mbar2 ~ e^(2 |A| tau) = e^(2e11)
    ("1e12", "-1000000000001", "1e-12", "1/2"),  # e^(1e12)
])
def test_constants_beyond_2_to_65536_are_reported_not_crashed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], A: str, K: str, D: str,
        tau: str) -> None:
    rc, cert, _ = _check(tmp_path, capsys, _scalar(A, K, D, tau))
    # every hypothesis holds, but gamma (~10^(10^10)) cannot be stated: never "certified"
    assert rc == 3
    assert all(c["verdict"] == "true" for c in cert["checks"])
    for name in ("Mbar2", "gamma", "bound_coefficient"):
        rec = cert["constants"][name]
        assert rec["lower"] is None and "above 2^65536" in rec["reason"], rec
    # the rest of the bound is still recorded exactly
    assert cert["constants"]["Mbar3"]["lower"] is not None


def test_an_entry_of_1e399(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = _good()
    doc["initial"]["X0"] = ["1e399", 0]
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 0
    # |X0| + |u0| = 1e399 + 10 exactly; the checker re-derives it exactly, not rounded
    assert Fraction(cert["constants"]["norm_initial"]["lower"]) <= 10**399 + 10


def test_decimal_exponents_above_400_are_read_back(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = _good()
    doc["design"]["tau"] = 400  # Mbar2 ~ 1.7e564
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 0 and cert["constants"]["Mbar2"]["lower"].endswith("e564")


def test_a_threshold_far_below_1e_400_and_a_long_rational(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = _good()
    doc["D"], doc["design"]["nu"], doc["design"]["lambda"] = "300", "1/100", "1e140"
    doc["quantizer"]["Delta"] = "1/1" + "0" * 1000  # a 1003-character exact rational
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 0
    assert cert["constants"]["threshold"]["upper"].endswith("e-917")


@pytest.mark.parametrize("u0", ["x - x", 0])
def test_zero_initial_condition(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                u0: object) -> None:
    doc = _good()
    doc["initial"] = {"X0": [0, 0], "u0": u0}
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 0
    # a norm is >= 0: the enclosure of sup |u0| is clamped there (no NaN from N0^p)
    assert Fraction(cert["constants"]["norm_initial"]["lower"]) == 0
    bound = cert["constants"]["bound_paper_t0"]  # gamma N0^p = 0: finite and containing 0
    assert Fraction(bound["lower"]) <= 0 <= Fraction(bound["upper"])


@pytest.mark.parametrize("exc", [MemoryError(), OverflowError("integer too large"),
                                 RuntimeError("a\nmulti-line\nmessage"),
                                 ValueError("\x1b[31mred\x00 \u2028 " + "x" * 10_000)])
def test_an_internal_error_exits_70_with_one_line(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        exc: Exception) -> None:
    import importlib

    # the module (the attribute certify.check is the public function of the same name)
    check_module = importlib.import_module("certify.check")

    def boom(*args: object, **kwargs: object) -> None:
        raise copy.copy(exc)

    monkeypatch.setattr(check_module, "run_check", boom)
    rc = main(["check", str(GOOD)])
    out, err = capsys.readouterr()
    assert rc == EXIT_INTERNAL == 70
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert type(exc).__name__ in err and "bug" in err
    assert err[:-1].isprintable() and len(err) < 500  # escaped and bounded


def test_an_internal_error_in_verify_is_not_rejected(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    """``verify`` exits 1 for "rejected": an internal error there must not look like one."""
    import certify.checker.verify

    def boom(data: bytes) -> None:
        raise MemoryError

    monkeypatch.setattr(certify.checker.verify, "verify_bytes", boom)  # looked up when run
    cert = tmp_path / "c.json"
    cert.write_text("{}")
    rc = main(["verify", str(cert)])
    assert rc == 70 and "internal error" in capsys.readouterr().err


def test_an_entry_of_1e399_in_A_is_a_verdict(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """F = A + BK + sigma I has an entry beyond float range: the sweep's float steering gives
    up, and a witness at a tiny t (where the checker's exact e^{Ft} is cheap) refutes
    M_sigma = 3/2: not certified, and the certificate verifies."""
    doc = _good()
    doc["A"] = [["-1", "1e399"], [0, 1]]
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 1
    exp = next(c for c in cert["checks"] if c["id"] == "exp_bound")
    assert exp["verdict"] == "false" and "beyond float range" in exp["detail"]
    assert cert["hints"]["exp_bound"]["lower"]["t"] != "0"  # a real witness, not t = 0
    path = tmp_path / "plant.json"
    assert main(["check", str(path)]) == 1  # the text path says the same
    assert "Traceback" not in capsys.readouterr().err


def test_the_float_estimate_of_a_huge_F_gives_up() -> None:
    from certify.constants.exp_bound import ExpSupKind, enclose_exp_sup, estimate_exp_sup

    Acl = ((Fraction(-1), Fraction(10) ** 399), (Fraction(0), Fraction(-2)))
    assert estimate_exp_sup(Acl, Fraction(1)) == float("inf")
    sup = enclose_exp_sup(Acl, Fraction(1))
    assert sup.kind is ExpSupKind.UNRESOLVED and sup.upper is None
    assert "beyond float range" in sup.reason
    # |e^{Ft}| >= |(e^{Ft})_12| = 1e399 (1 - e^{-t}) ~ 1e399 t: the lower bound is real
    assert sup.lower > 2 and sup.witness_t is not None
    assert sup.lower <= 2 + Fraction(10) ** 399 * sup.witness_t  # Frobenius of e^{Ft}


@pytest.mark.parametrize("path, value", [
    (("D",), "710"),  # e^D overflows a float
    (("design", "sigma"), "1e-399"),  # below the smallest float
    (("design", "M_sigma"), "1e399"),  # above the largest float
    (("quantizer", "M"), "1e-400"),
])
def test_float_overflow_in_the_advice_is_never_a_verdict(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], path: tuple[str, ...],
        value: str) -> None:
    """Whatever the advice (float estimates) does with such values: a verdict the checker
    accepts, or exit 70 with one line; never a traceback, never 0/1/3 from a crash."""
    doc = _good()
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    plant = tmp_path / "plant.json"
    plant.write_text(json.dumps(doc))
    rc = main(["check", str(plant), "--format", "json"])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    if rc == EXIT_INTERNAL:
        assert out == "" and err.count("\n") == 1 and "internal error" in err
    else:
        assert rc in (0, 1, 3)
        assert verify_bytes(out.encode()).status == "accepted"


def test_an_internal_error_leaves_no_output_directory(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    import certify.render.markdown

    def boom(*args: object, **kwargs: object) -> str:
        raise RecursionError("deep")

    monkeypatch.setattr(certify.render.markdown, "render_markdown", boom)  # looked up when run
    out_dir = tmp_path / "results"
    rc = main(["check", str(GOOD), "--out", str(out_dir)])
    captured = capsys.readouterr()
    assert rc == 70 and "RecursionError" in captured.err and captured.out == ""
    assert not out_dir.exists()


@pytest.mark.parametrize("eps", ["1e-400", "1e400"])
def test_an_extreme_epsilon_verifies(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                     eps: str) -> None:
    """delta = sigma eps / (1 + eps) (or min(nu, 1) / (1 + eps)) is recorded from its exact
    value, 1e-800 relative below the decimal 1e-400: the checker re-derives it exactly too
    (with 330-bit rounding its upper end would exceed the recorded one)."""
    doc = _good()
    doc["design"]["epsilon"] = eps
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert cert["constants"]["delta"]["upper"] == "1e-400"
    assert rc == (0 if eps == "1e-400" else 1)


def test_a_huge_nu_verifies(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """phi = (1 + eps)/(1 + lambda) e^(D (nu + 1)) with nu = 1e400: beyond the checker's exp
    (2^20), it refutes phi < 1 and small_gain2 from e^x >= e^(2^20); a certificate claiming
    either is rejected."""
    doc = _good()
    doc["design"]["nu"] = "1e400"
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 1
    verdicts = {c["id"]: c["verdict"] for c in cert["checks"]}
    assert verdicts["phi_lt_1"] == verdicts["small_gain2"] == "false"
    assert cert["constants"]["phi"]["lower"] is None  # not recorded: the checker re-derives
    for cid in ("phi_lt_1", "small_gain2"):
        bad = copy.deepcopy(cert)
        next(c for c in bad["checks"] if c["id"] == cid)["verdict"] = "true"
        outcome = verify_bytes(json.dumps(bad).encode())
        assert (outcome.status, outcome.item) == ("rejected", f"checks/{cid}"), outcome.message


@pytest.mark.parametrize("auto", [False, True])
def test_a_huge_delay_verifies(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                               auto: bool) -> None:
    """D = 1e399: e^D is beyond the checker's exp; small_gain (and phi < 1) are refuted from
    e^x >= e^(2^20), and the float steering of the auto design does not overflow."""
    doc = _good()
    doc["D"] = "1e399"
    if auto:
        doc["design"].update({k: "auto" for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu",
                                                   "tau")})
    rc, cert, _ = _check(tmp_path, capsys, doc)
    assert rc == 1
    verdicts = {c["id"]: c["verdict"] for c in cert["checks"]}
    assert verdicts["small_gain"] == verdicts["phi_lt_1"] == "false"
    bad = copy.deepcopy(cert)
    next(c for c in bad["checks"] if c["id"] == "small_gain")["verdict"] = "true"
    assert verify_bytes(json.dumps(bad).encode()).item == "checks/small_gain"


def test_an_entry_of_1e399_with_an_auto_design(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    """The design search's float inputs are +-inf, not an OverflowError."""
    doc = _good()
    doc["A"] = [["-1", "1e399"], [0, 1]]
    doc["design"].update({k: "auto" for k in ("lambda", "sigma", "M_sigma", "epsilon", "nu",
                                               "tau")})
    rc, _, _ = _check(tmp_path, capsys, doc)
    assert rc == 1


@pytest.mark.parametrize("K", ["-2000000", "2000000"])  # Hurwitz, and not
def test_a_closed_loop_beyond_the_checkers_exp(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str],
                                                K: str) -> None:
    """|A + BK| D = 2e6 > 2^20: M2 = 1/(|K| e^{|A+BK| D} max(1, D|B|) + 1) is below anything
    recorded; the checker bounds it above (e^x >= e^(2^20)), so it refutes Delta_P/M < threshold
    and Omega < 1 as check does, and rejects a certificate that claims either."""
    doc = _scalar("1", K, "1", "1")
    rc, cert, _ = _check(tmp_path, capsys, doc)  # verify accepts it
    assert rc == 1
    verdicts = {c["id"]: c["verdict"] for c in cert["checks"]}
    refuted = [cid for cid in ("delta_over_M", "Omega_lt_1") if verdicts[cid] == "false"]
    assert refuted == (["delta_over_M", "Omega_lt_1"] if K.startswith("-") else refuted)
    for cid in ("delta_over_M", "Omega_lt_1"):
        bad = copy.deepcopy(cert)
        next(c for c in bad["checks"] if c["id"] == cid)["verdict"] = "true"
        assert verify_bytes(json.dumps(bad).encode()).item == f"checks/{cid}"


def test_the_checkers_exp_lower_bound() -> None:
    from certify.checker.rational import MAX_EXP_ARG, exp_lower, exp_pt

    assert exp_lower(Fraction(3)) == exp_pt(Fraction(3))[0]
    big = exp_lower(Fraction(10) ** 400)
    assert big == exp_pt(MAX_EXP_ARG)[0] and big.numerator.bit_length() > 1_500_000
    assert exp_lower(-(Fraction(10) ** 400)) == 0


def test_a_huge_B_prints_no_float_warning(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """B = 1e300: the float estimates overflow to inf quietly (stderr stays empty)."""
    doc = _good()
    doc["B"] = [0, "1e300"]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # a numpy overflow warning fails
        rc, _, err = _check(tmp_path, capsys, doc)
    assert rc == 1 and err == ""
