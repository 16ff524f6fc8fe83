"""certify.check / certify.Plant / certify.simulate: from a path, a dict, numpy arrays,
Fractions and strings; wrong types refused at the boundary with a clear message."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import certify

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper_theorem1_holds.json"
QUANT = {"mode": "state", "type": "uniform", "M": 2, "Delta": "1e-9"}
DESIGN = {"lambda": 265, "sigma": 1, "M_sigma": "3/2", "epsilon": 1, "nu": 1}
INITIAL = {"X0": [10, 0], "u0": 10}


def test_check_from_a_path_a_dict_and_a_plant_agree() -> None:
    by_path = certify.check(str(PAPER), advice=False)
    by_pathlike = certify.check(PAPER, advice=False)
    by_dict = certify.check(json.loads(PAPER.read_text()), advice=False)
    plant = certify.Plant(A=np.array([[-1, 1], [0, 1]]), B=np.array([0.0, 1.0]),
                          K=np.array([[0, -3]]), D=Fraction(1), quantizer=QUANT,
                          design=DESIGN, initial=INITIAL)
    by_plant = certify.check(plant, advice=False)
    for r in (by_path, by_pathlike, by_dict, by_plant):
        assert r.verdict is certify.Verdict.CERTIFIED
        assert r.params == by_path.params
        assert r.constants["gamma"] == by_path.constants["gamma"]


def test_numbers_stay_exact_from_python_values() -> None:
    p = certify.Plant(A=[[-1, "1/3"], [0, 1]], B=[0, 1], K=[0, -3], D=0.1,
                      quantizer=QUANT, initial={"X0": [np.float64(0.5), 0], "u0": 0})
    assert p.spec.A[0][1] == Fraction(1, 3)
    tenth = Fraction(1, 10)
    assert tenth == p.spec.D  # the float 0.1 by its decimal text, as in a file
    assert p.spec.initial.X0[0] == Fraction(1, 2)


@pytest.mark.parametrize("field,value,pointer", [
    ("A", "not a matrix", "/A"),
    ("B", [0, object()], "/B/1"),
    ("K", [0, float("nan")], "/K/1"),
    ("D", -1, "/D"),
    ("D", True, "/D"),
])
def test_wrong_values_are_refused_naming_the_field(field: str, value: object,
                                                   pointer: str) -> None:
    kw = {"A": [[-1, 1], [0, 1]], "B": [0, 1], "K": [0, -3], "D": 1, "quantizer": QUANT,
          "initial": INITIAL}
    kw[field] = value
    with pytest.raises(certify.SpecError) as exc:
        certify.Plant(**kw)  # type: ignore[arg-type]
    assert exc.value.pointer == pointer
    assert str(exc.value).startswith(f"certify.Plant: {pointer} = ")


@pytest.mark.parametrize("bad", [42, None, 3.5, ["examples/x.json"]])
def test_check_refuses_other_types_at_the_boundary(bad: object) -> None:
    with pytest.raises(TypeError, match=r"^check: plant must be a path .* not "):
        certify.check(bad)


def test_check_refuses_a_bad_max_prec() -> None:
    with pytest.raises(TypeError):
        certify.check(str(PAPER), max_prec="64")  # type: ignore[arg-type]
    with pytest.raises(certify.SpecError):
        certify.check(str(PAPER), max_prec=8)


def test_from_statespace_duck_typed_and_sign_convention() -> None:
    class SS:
        A = np.array([[-1.0, 1.0], [0.0, 1.0]])
        B = np.array([[0.0], [1.0]])
        C = np.eye(2)
        D = np.zeros((2, 1))  # the feedthrough: never taken as the delay
        dt = 0

    p = certify.Plant.from_statespace(SS(), K=[0, -3], D=1, quantizer=QUANT, design=DESIGN,
                                      initial=INITIAL)
    assert p.spec.D == 1 and p.spec.B == (0, 1)
    assert certify.check(p, advice=False).verdict is certify.Verdict.CERTIFIED

    class Discrete(SS):
        dt = 0.1

    with pytest.raises(TypeError, match="continuous-time"):
        certify.Plant.from_statespace(Discrete(), K=[0, -3], D=1, quantizer=QUANT,
                                      initial=INITIAL)


def test_from_statespace_with_python_control() -> None:
    control = pytest.importorskip("control")  # the optional extra certify[control]
    sys = control.ss([[-1, 1], [0, 1]], [[0], [1]], np.eye(2), np.zeros((2, 1)))
    K_lqr, _, _ = control.lqr(sys, np.eye(2), np.eye(1))  # u = -K x
    p = certify.Plant.from_statespace(sys, K=-np.asarray(K_lqr), D="1/10", quantizer=QUANT,
                                      initial={"X0": [1, 0], "u0": 0})
    r = certify.check(p, advice=False)
    assert r.check("hurwitz").verdict is certify.Truth.TRUE
    tf = control.tf([1], [1, 0, 0])  # a double integrator as a transfer function
    q = certify.Plant.from_statespace(tf, K=[-1, -1], D="1/10",
                                      quantizer={"mode": "input", "type": "uniform", "M": 1,
                                                 "Delta": "1e-6"},
                                      initial={"X0": [1, 0], "u0": 0})
    assert q.n == 2


def test_simulate_api_validates_and_runs() -> None:
    run = certify.simulate(str(PAPER), law="unquantized", horizon=2.0)
    assert run.summary["horizon"] == pytest.approx(2.0, abs=0.02)
    assert run.summary["law"] == "unquantized" and run.trajectories is not None
    with pytest.raises(TypeError, match="law must be one of"):
        certify.simulate(str(PAPER), law=object())  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="horizon must be a number"):
        certify.simulate(str(PAPER), horizon="10")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="needs mu"):
        certify.simulate(str(PAPER), law="fixed")


def test_low_level_simulate_refuses_a_lawinfo_and_missing_event_rhs() -> None:
    from certify.laws.registry import LAWS, Law
    from certify.simulate.constants import from_theorem
    from certify.simulate.discretize import float_plant
    from certify.simulate.run import simulate

    plant = certify.read_plant(str(PAPER))
    fp = float_plant(plant)
    X0 = np.array([[1.0, 0.0]])
    u0 = np.zeros((1, 11))
    with pytest.raises(TypeError, match="law must be a certify.laws.registry.Law"):
        simulate([fp], LAWS[0], N=10, horizon=0.1, X0=X0, u0_nodes=u0)  # type: ignore[arg-type]
    c = from_theorem(plant)
    with pytest.raises(ValueError, match="needs event_rhs"):
        simulate([fp], Law.SWITCHED_STATE, N=10, horizon=0.1, X0=X0, u0_nodes=u0,
                 constants=[c], mu0=[1.0], tau=[1.0])


def test_advice_is_computed_only_when_asked(monkeypatch: pytest.MonkeyPatch) -> None:
    """The default (advice=False) never runs the lever searches, even for a design the text
    output would advise on (dc_motor_lqr fires practicality notes); advice=True does."""
    import certify.advice

    calls: list[object] = []
    real = certify.advice.lever_advice

    def counting(result: certify.CheckResult) -> list[str]:
        calls.append(result)
        return list(real(result))

    monkeypatch.setattr(certify.advice, "lever_advice", counting)
    path = str(ROOT / "examples" / "dc_motor_lqr.json")
    r = certify.check(path)
    assert r.practical and r.advice == () and calls == []
    asked = certify.check(path, advice=True)
    assert len(calls) == 1 and asked.advice
