"""Every input limit (certify.spec.limits), at the limit and one past it, through the reader."""

from __future__ import annotations

import copy
import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from certify.errors import SpecError
from certify.spec import limits as lim
from certify.spec.reader import parse_plant_bytes, read_plant

BASE: dict[str, Any] = {
    "format": "certify/plant@1",
    "A": [[-1, 1], [0, 1]],
    "B": [0, 1],
    "K": [0, -3],
    "D": 1,
    "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1/50"},
    "design": {"mu0": 1, "tau": 1},
    "initial": {"X0": [10, 0], "u0": 10},
}


def with_(**changes: Any) -> dict[str, Any]:
    d = copy.deepcopy(BASE)
    for k, v in changes.items():
        d[k] = v
    return d


def parse(d: dict[str, Any] | bytes) -> Any:
    data = d if isinstance(d, bytes) else json.dumps(d).encode()
    return parse_plant_bytes(data, "plant.json")


def assert_refused(d: dict[str, Any] | bytes, pointer: str, fragment: str) -> None:
    with pytest.raises(SpecError) as info:
        parse(d)
    assert info.value.pointer == pointer, str(info.value)
    assert fragment in str(info.value), str(info.value)


def test_file_size(tmp_path: Path) -> None:
    body = json.dumps(BASE).encode()
    at = body[:-1] + b" " * (lim.MAX_FILE_BYTES - len(body)) + b"}"
    assert len(at) == lim.MAX_FILE_BYTES
    parse(at)
    assert_refused(at + b" ", "", f"at most {lim.MAX_FILE_BYTES} bytes")
    f = tmp_path / "p.json"
    f.write_bytes(at)
    read_plant(str(f))
    f.write_bytes(at + b" ")
    with pytest.raises(SpecError, match="at most"):
        read_plant(str(f))


def _nested(depth_below_name: int) -> dict[str, Any]:
    v: Any = 1
    for _ in range(depth_below_name):
        v = [v]
    return with_(name=v)


def test_nesting_depth() -> None:
    # The top-level object is depth 1, so "name" may hold MAX_DEPTH - 1 nested lists.
    assert_refused(_nested(lim.MAX_DEPTH - 1), "/name", "a string")  # past the depth check
    assert_refused(_nested(lim.MAX_DEPTH), "/name" + "/0" * (lim.MAX_DEPTH - 1), "nested at most")


def test_raw_nesting_is_refused_before_parsing() -> None:
    for n in (lim.MAX_RAW_DEPTH + 1, 100_000):
        assert_refused(b'{"name": ' + b"[" * n + b"]" * n + b"}", "", "nested at most")


def test_brackets_inside_strings_do_not_count() -> None:
    assert_refused(with_(name="[" * 100_000), "/name", "at most 200 characters")


def test_state_dimension() -> None:
    def plant(n: int) -> dict[str, Any]:
        A = [[-1 if i == j else 0 for j in range(n)] for i in range(n)]
        return with_(A=A, B=[1] * n, K=[0] * n, initial={"X0": [0] * n, "u0": 0})

    assert parse(plant(lim.MAX_DIMENSION)).n == lim.MAX_DIMENSION
    assert_refused(plant(lim.MAX_DIMENSION + 1), "/A", f"at most {lim.MAX_DIMENSION}")


def test_number_digits() -> None:
    at = "9" * lim.MAX_NUMBER_CHARS
    assert parse(with_(initial={"X0": [at, 0], "u0": 0})).initial.X0[0] == int(at)
    assert_refused(with_(initial={"X0": [at + "9", 0], "u0": 0}), "/initial/X0/0",
            f"at most {lim.MAX_NUMBER_CHARS} characters")


def test_number_exponent() -> None:
    def d(e: str) -> bytes:
        return json.dumps(with_(D=0)).replace('"D": 0', f'"D": 1e{e}').encode()

    assert parse(d(str(lim.MAX_EXPONENT))).D == 10**lim.MAX_EXPONENT
    small = parse(d(str(-lim.MAX_EXPONENT))).D
    assert small == Fraction(1, 10**lim.MAX_EXPONENT)
    assert_refused(d(str(lim.MAX_EXPONENT + 1)), "/D", "exponent")
    assert_refused(d("999999"), "/D", "exponent")
    assert_refused(d("9999999999"), "/D", "exponent")  # a 10-byte exponent: no arithmetic is tried


def test_samples() -> None:
    def s(n: int) -> dict[str, Any]:
        xs = [f"{i}/{n - 1}" for i in range(n)]
        return with_(initial={"X0": [0, 0], "u0": {"x": xs, "u": [0] * n}})

    parse(s(lim.MAX_SAMPLES))
    assert_refused(s(lim.MAX_SAMPLES + 1), "/initial/u0/x", f"at most {lim.MAX_SAMPLES}")


def test_name_length() -> None:
    parse(with_(name="n" * lim.MAX_NAME_CHARS))
    assert_refused(with_(name="n" * (lim.MAX_NAME_CHARS + 1)), "/name",
                   f"at most {lim.MAX_NAME_CHARS}")


def test_simulation_steps() -> None:
    n = lim.MAX_SIMULATION_STEPS
    parse(with_(simulation={"horizon": 10, "dt": f"10/{n}"}))
    assert_refused(with_(simulation={"horizon": 10, "dt": f"10/{n + 1}"}), "/simulation/dt",
            f"at most {n} time steps")


def test_expression_length_and_depth_through_the_reader() -> None:
    ok = "x" + " " * (lim.MAX_EXPR_CHARS - 1)
    parse(with_(initial={"X0": [0, 0], "u0": ok}))
    assert_refused(with_(initial={"X0": [0, 0], "u0": ok + " "}), "/initial/u0",
            f"at most {lim.MAX_EXPR_CHARS} characters")
    k = lim.MAX_EXPR_DEPTH
    parse(with_(initial={"X0": [0, 0], "u0": "(" * k + "x" + ")" * k}))
    assert_refused(with_(initial={"X0": [0, 0], "u0": "(" * (k + 1) + "x" + ")" * (k + 1)}),
            "/initial/u0", f"nesting at most {k}")


def test_precision_bits() -> None:
    assert lim.validate_precision_bits(lim.MAX_PRECISION_BITS) == lim.MAX_PRECISION_BITS
    assert lim.validate_precision_bits(lim.MIN_PRECISION_BITS) == lim.MIN_PRECISION_BITS
    for bad in (lim.MAX_PRECISION_BITS + 1, lim.MIN_PRECISION_BITS - 1, 0, -64):
        with pytest.raises(SpecError, match="a precision between"):
            lim.validate_precision_bits(bad)
    with pytest.raises(SpecError):
        lim.validate_precision_bits(True)


def test_limits_are_named_positive_ints() -> None:
    names = [n for n in lim.__all__ if n.startswith("MAX_") or n.startswith("MIN_")]
    assert len(names) >= 17
    for n in names:
        v = getattr(lim, n)
        assert isinstance(v, int) and not isinstance(v, bool) and v > 0, n
