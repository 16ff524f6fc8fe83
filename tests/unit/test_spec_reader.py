"""The plant reader (certify.spec.reader): exact values, right pointers, refused paths."""

from __future__ import annotations

import copy
import errno
import hashlib
import json
import os
import subprocess
import sys
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from certify.errors import SpecError
from certify.spec import reader as reader_mod
from certify.spec.exprtree import Expr
from certify.spec.plant import U0Constant, U0Expression, U0Samples
from certify.spec.reader import parse_plant_bytes, read_plant

BASE: dict[str, Any] = {
    "format": "certify/plant@1",
    "name": "unit",
    "A": [[-1, 1], [0, 1]],
    "B": [0, 1],
    "K": [0, -3],
    "D": 1,
    "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1/50"},
    "design": {"lambda": 12, "sigma": 1, "M_sigma": "auto", "mu0": 1, "tau": 1},
    "initial": {"X0": [10, 0], "u0": 10},
    "simulation": {"horizon": 20, "dt": "0.01"},
}


def raw(text: str) -> str:
    """A placeholder replaced by ``text`` verbatim in the JSON (for literals json can't make)."""
    return f"@@RAW{text}@@"


def doc(mutate: Callable[[dict[str, Any]], None] | None = None) -> bytes:
    d = copy.deepcopy(BASE)
    if mutate is not None:
        mutate(d)
    text = json.dumps(d)
    while "\"@@RAW" in text:
        i = text.index("\"@@RAW")
        j = text.index("@@\"", i + 6)
        text = text[:i] + json.loads(text[i:j + 3])[5:-2] + text[j + 3:]
    return text.encode("utf-8")


def assert_refused(data: bytes, pointer: str, fragment: str = "") -> SpecError:
    with pytest.raises(SpecError) as info:
        parse_plant_bytes(data, "plant.json")
    e = info.value
    assert e.pointer == pointer, str(e)
    assert fragment in str(e), str(e)
    assert "\n" not in str(e) and str(e).isprintable()
    return e


def test_base_document() -> None:
    data = doc()
    p = parse_plant_bytes(data, "plant.json")
    a_mat = p.A
    assert a_mat == ((Fraction(-1), Fraction(1)), (Fraction(0), Fraction(1)))
    assert p.quantizer.Delta == Fraction(1, 50)
    assert p.simulation.dt == Fraction(1, 100)
    assert p.sha256 == hashlib.sha256(data).hexdigest()
    assert p.document["name"] == "unit"


@pytest.mark.parametrize(("literal", "value"), [
    ("5e-1", Fraction(1, 2)), ("0.1", Fraction(1, 10)), ("1E2", Fraction(100)),
    ("2.50e-3", Fraction(1, 400)), ("-0.0", Fraction(0)), ("12345678901234567890123", None),
])
def test_json_numbers_are_exact(literal: str, value: Fraction | None) -> None:
    p = parse_plant_bytes(doc(lambda d: d["initial"].__setitem__("X0", [raw(literal), 0])),
                          "p.json")
    assert p.initial.X0[0] == (value if value is not None else Fraction(int(literal)))


@pytest.mark.parametrize(("u0", "kind"), [
    (raw("10"), U0Constant), ("1/3", U0Constant), ("2.5e0", U0Constant), (" -4 ", U0Constant),
    ("x^2 - 1", U0Expression), ("10*exp(-x)", U0Expression),
    ({"x": [0, 1], "u": [1, -2]}, U0Samples),
])
def test_u0_kinds(u0: Any, kind: type) -> None:
    p = parse_plant_bytes(doc(lambda d: d["initial"].__setitem__("u0", u0)), "p.json")
    assert isinstance(p.initial.u0, kind)
    if isinstance(p.initial.u0, U0Expression):
        assert isinstance(p.initial.u0.tree, Expr)
    if u0 == "1/3":
        assert p.initial.u0 == U0Constant(Fraction(1, 3))


@pytest.mark.parametrize(("mutate", "pointer", "fragment"), [
    (lambda d: d.__setitem__("D", True), "/D", "a number"),
    (lambda d: d.__setitem__("D", False), "/D", "a number"),
    (lambda d: d["A"][0].__setitem__(1, True), "/A/0/1", "a number"),
    (lambda d: d.__setitem__("D", raw("NaN")), "/D", "a finite number"),
    (lambda d: d["A"][1].__setitem__(0, raw("-Infinity")), "/A/1/0", "a finite number"),
    (lambda d: d["initial"].__setitem__("u0", raw("Infinity")), "/initial/u0", "finite"),
    (lambda d: d.__setitem__("D", raw("1e999999")), "/D", "exponent"),
    (lambda d: d.__setitem__("D", "1e999999"), "/D", "exponent"),
    (lambda d: d["initial"].__setitem__("u0", True), "/initial/u0", "a number"),
    (lambda d: d["initial"].__setitem__("u0", "log(x)"), "/initial/u0", "bounded"),
    (lambda d: d.__setitem__("a/b~c", 1), "/a~1b~0c", "a known key"),
    (lambda d: d.__setitem__("simulation", None), "/simulation", "an object"),
    (lambda d: d["design"].__setitem__("sigma", "Auto"), "/design/sigma", "did you mean \"auto\""),
    (lambda d: d["quantizer"].__setitem__("M_hat", 3), "/quantizer/M_hat", "M_hat must be < M"),
])
def test_pointers(mutate: Callable[[dict[str, Any]], None], pointer: str,
                  fragment: str) -> None:
    assert_refused(doc(mutate), pointer, fragment)


def test_control_characters_in_keys_are_escaped() -> None:
    e = assert_refused(doc(lambda d: d.__setitem__("bad\nkey\x1b", 1)), "/bad\\nkey\\u001b",
                       "known key")
    assert "\x1b" not in str(e)


def test_lone_surrogate_refused_with_pointer() -> None:
    data = doc(lambda d: d.__setitem__("name", raw('"a\\ud800b"')))
    assert_refused(data, "/name", "lone surrogates")


def test_duplicate_key_pointer() -> None:
    data = doc().replace(b'"D": 1', b'"D": 1, "D": 2')
    assert_refused(data, "/D", "appears twice")


def test_steps_pointer_without_dt() -> None:
    assert_refused(doc(lambda d: d.__setitem__("simulation", {"horizon": 10**6})),
            "/simulation/horizon", "time steps")
    # Without a section, check needs no simulation: a tiny D is accepted, and ``steps`` lets
    # a simulating command apply the limit itself.
    p = parse_plant_bytes(doc(lambda d: (d.pop("simulation"), d.__setitem__("D", "1e-6"))),
                          "p.json")
    assert p.simulation.defaulted and p.simulation.steps == 2 * 10**9


# -- paths ---------------------------------------------------------------------------------------

def test_read_plant_file_and_symlink(tmp_path: Path) -> None:
    f = tmp_path / "p.json"
    f.write_bytes(doc())
    (tmp_path / "link.json").symlink_to(f)
    assert read_plant(str(tmp_path / "link.json")).A == read_plant(str(f)).A


@pytest.mark.parametrize("kind", ["directory", "device", "missing"])
def test_refused_paths(tmp_path: Path, kind: str) -> None:
    path = {"directory": str(tmp_path), "device": "/dev/null",
            "missing": str(tmp_path / "nope.json")}[kind]
    with pytest.raises(SpecError) as info:
        read_plant(path)
    assert info.value.pointer == ""
    assert {"directory": "directory", "device": "device", "missing": "No such file"}[kind] \
        in str(info.value)


def test_fifo_is_refused_at_once(tmp_path: Path) -> None:
    fifo = tmp_path / "p.json"
    os.mkfifo(fifo)
    # In a child with a timeout, so a regression (blocking open) fails instead of hanging.
    code = ("import sys\nfrom certify.spec.reader import read_plant\nfrom certify.errors import "
            "SpecError\ntry:\n    read_plant(sys.argv[1])\nexcept SpecError as e:\n    print(e)")
    r = subprocess.run([sys.executable, "-c", code, str(fifo)], capture_output=True, text=True,
                       timeout=60)
    assert "a FIFO" in r.stdout and r.returncode == 0


def test_unreadable_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    f = tmp_path / "p.json"
    f.write_bytes(doc())

    def denied(*a: object, **k: object) -> int:
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(reader_mod.os, "open", denied)
    with pytest.raises(SpecError, match="Permission denied"):
        read_plant(str(f))


def test_read_error_midway(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    f = tmp_path / "p.json"
    f.write_bytes(doc())

    def eio(*a: object) -> bytes:
        raise OSError(errno.EIO, os.strerror(errno.EIO))

    monkeypatch.setattr(reader_mod.os, "read", eio)
    with pytest.raises(SpecError, match="Input/output error"):
        read_plant(str(f))


def test_odd_path_is_escaped(tmp_path: Path) -> None:
    with pytest.raises(SpecError) as info:
        read_plant(str(tmp_path / "new\nline\x1b.json"))
    assert "\n" not in str(info.value) and "\x1b" not in str(info.value)


@pytest.mark.parametrize("pointer,value,hint", [
    ("/quantizer/mode", "State", "state"), ("/quantizer/type", "unifrom", "uniform"),
    ("/quantizer/floor", "PAPER", "paper"), ("/design/lambda", "AUTO", "auto"),
    ("/design/tau", " auto", "auto"),
])
def test_did_you_mean_for_enum_values_in_any_case(pointer: str, value: str, hint: str) -> None:
    from certify.spec.reader import read_plant

    d = json.loads(Path("examples/paper_theorem1_holds.json").read_text())
    section, key = pointer.strip("/").split("/")
    d[section][key] = value
    with pytest.raises(SpecError) as exc:
        read_plant(d)
    assert exc.value.pointer == pointer and f'did you mean "{hint}"?' in str(exc.value)


def test_huge_horizon_is_blamed_on_the_horizon_tiny_dt_on_dt() -> None:
    from certify.spec.reader import read_plant

    d = json.loads(Path("examples/paper_theorem1_holds.json").read_text())
    d["simulation"] = {"horizon": "1e9", "dt": "0.01"}
    with pytest.raises(SpecError) as exc:
        read_plant(d)
    assert exc.value.pointer == "/simulation/horizon"
    d["simulation"] = {"horizon": 60, "dt": "1e-9"}
    with pytest.raises(SpecError) as exc:
        read_plant(d)
    assert exc.value.pointer == "/simulation/dt"


def test_read_plant_from_a_dict_matches_the_file() -> None:
    from certify.spec.reader import read_plant

    f = read_plant("examples/paper_theorem1_holds.json")
    d = read_plant(json.loads(Path("examples/paper_theorem1_holds.json").read_text()))
    assert (d.A, d.B, d.K, d.D, d.quantizer, d.design, d.initial) == (
        f.A, f.B, f.K, f.D, f.quantizer, f.design, f.initial)
    assert d.source == "<dict>"
