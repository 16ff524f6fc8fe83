"""Structure-aware fuzzing of the plant reader: the only exception that may escape is SpecError.

Valid documents are mutated (wrong types, extra and missing keys, renamed keys, deep nesting,
huge and non-finite numbers, odd unicode, expression strings) and then possibly corrupted at the
byte level.  Short and deterministic in the ``ci`` profile, long in ``soak``
(``HYPOTHESIS_PROFILE=soak``): example counts scale with the profile's ``max_examples``.
"""

from __future__ import annotations

import copy
import json
from fractions import Fraction
from typing import Any

from flint import arb, ctx, fmpq
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from certify.errors import SpecError
from certify.spec.expr import enclose_at, enclose_sup_abs, parse_u0
from certify.spec.plant import Plant
from certify.spec.reader import parse_plant_bytes
from tests.reference.profile import examples

BASES: list[dict[str, Any]] = [
    {
        "format": "certify/plant@1",
        "name": "fuzz",
        "A": [[-1, 1], [0, 1]],
        "B": [0, 1],
        "K": [0, -3],
        "D": 1,
        "quantizer": {"mode": "state", "type": "uniform", "M": 2, "Delta": "1/50",
                      "floor": "standard"},
        "design": {"lambda": 12, "sigma": 1, "M_sigma": "auto", "epsilon": "auto",
                   "nu": "auto", "mu0": 1, "tau": 1},
        "initial": {"X0": [10, 0], "u0": "10*exp(-x)"},
        "simulation": {"horizon": 20, "dt": "0.01",
                       "overrides": {"Mbar": "0.6", "Mbar1": 2, "Omega": "0.63", "T": 2}},
    },
    {
        "format": "certify/plant@1",
        "A": [[0]],
        "B": [[1]],
        "K": [[-2]],
        "D": "1/3",
        "quantizer": {"mode": "input", "type": "abstract", "M": 5, "Delta": "0.1",
                      "M_hat": 4},
        "design": {"mu0": "2", "tau": "1/2"},
        "initial": {"X0": [1], "u0": {"x": [0, "1/6", "1/3"], "u": [0, 1, "-1/2"]}},
    },
]

ODD_TEXT = st.text(alphabet=st.characters(codec="utf-8", exclude_categories=["Cs"]),
                   max_size=30) | st.sampled_from([
                       "\u202e", "\x00", "\ufeff", "\u200b", "é", "𝑥", "x\u0301", "\n",
                       "auto", "1/0", "NaN", "inf", "-0", "1e999999", "0x10", "١", "1_0",
                       "x^x", "log(x)", "__import__('os')", "sin(x)/x", "(" * 80,
                   ])
NUMBER_TEXT = st.sampled_from([
    "1e999999", "-1e-999999", "1e400", "1e401", "9" * 2500, "0.5", "-0", "1E+2", "NaN",
    "Infinity", "-Infinity", "1.0e-3", "123456789" * 50, "1e9999999999",
]) | st.integers(-10**30, 10**30).map(str)
RAW = "@@RAW:"

json_leaf = (st.none() | st.booleans() | st.integers(-10**6, 10**6) | ODD_TEXT
             | NUMBER_TEXT.map(lambda t: RAW + t))
json_value = st.recursive(
    json_leaf,
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(ODD_TEXT, kids, max_size=4),
    max_leaves=12,
)


def _paths(v: Any, p: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [p]
    if isinstance(v, dict):
        for k, x in v.items():
            out += _paths(x, (*p, k))
    elif isinstance(v, list):
        for i, x in enumerate(v):
            out += _paths(x, (*p, i))
    return out


def _get(v: Any, p: tuple[Any, ...]) -> Any:
    for k in p:
        v = v[k]
    return v


@st.composite
def mutated(draw: st.DrawFn) -> dict[str, Any]:
    d = copy.deepcopy(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 4))):
        paths = _paths(d)
        p = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["replace", "add", "delete", "rename", "nest", "number",
                                   "expr"]))
        if p == () and op in ("replace", "delete", "rename"):
            op = "add"
        parent = _get(d, p[:-1]) if p else None
        if op == "replace":
            parent[p[-1]] = draw(json_value)
        elif op == "number":
            if p:
                parent[p[-1]] = RAW + draw(NUMBER_TEXT)
        elif op == "expr":
            if p:
                parent[p[-1]] = draw(expression_text)
        elif op == "nest":
            depth = draw(st.integers(1, 80))
            v: Any = draw(json_leaf)
            for _ in range(depth):
                v = [v] if draw(st.booleans()) else {"k": v}
            if p:
                parent[p[-1]] = v
        else:
            target = _get(d, p)
            if op == "add" and isinstance(target, dict):
                target[draw(ODD_TEXT)] = draw(json_value)
            elif op == "delete" and isinstance(parent, (dict, list)):
                del parent[p[-1]]
            elif op == "rename" and isinstance(parent, dict):
                parent[p[-1] + draw(st.sampled_from(["_", "s", " ", "\u00e9"]))] = parent.pop(
                    p[-1])
    return d


expression_text = st.text(alphabet="x0123456789.eE+-*/^(), pisnctaexplogqrbmd", max_size=40)


def serialize(d: Any, ensure_ascii: bool) -> bytes:
    text = json.dumps(d, ensure_ascii=ensure_ascii)
    # Raw literals (numbers json cannot write, NaN, Infinity) replace their placeholder string.
    while f'"{RAW}' in text:
        i = text.index(f'"{RAW}')
        j = text.index('"', i + 1)
        while text[j - 1] == "\\":
            j = text.index('"', j + 1)
        literal = json.loads(text[i:j + 1])[len(RAW):]
        text = text[:i] + literal + text[j + 1:]
    return text.encode("utf-8", "surrogatepass")


@st.composite
def corrupted(draw: st.DrawFn, data: bytes) -> bytes:
    b = bytearray(data)
    for _ in range(draw(st.integers(0, 3))):
        if not b:
            break
        i = draw(st.integers(0, len(b) - 1))
        op = draw(st.sampled_from(["flip", "insert", "delete", "truncate", "bom", "dup"]))
        if op == "flip":
            b[i] ^= 1 << draw(st.integers(0, 7))
        elif op == "insert":
            b[i:i] = draw(st.sampled_from([b"{", b"[", b'"', b"\\", b"\xff", b"\xc3", b"NaN",
                                           b"1e999999", b",", b"}", b"\x00", b"\xed\xa0\x80"]))
        elif op == "delete":
            del b[i]
        elif op == "truncate":
            del b[i:]
        elif op == "bom":
            b[0:0] = b"\xef\xbb\xbf"
        else:
            b += bytes(b)
    return bytes(b)


def check_reader(data: bytes) -> None:
    try:
        plant = parse_plant_bytes(data, "fuzz.json")
    except SpecError as e:
        msg = str(e)
        assert msg.startswith("fuzz.json: ")
        assert "\n" not in msg and "\r" not in msg and msg.isprintable(), repr(msg)
        assert e.pointer == "" or e.pointer.startswith("/")
        return
    assert isinstance(plant, Plant)
    assert all(isinstance(x, Fraction) for row in plant.A for x in row)
    assert plant.D > 0 and plant.n == len(plant.B) == len(plant.K) == len(plant.initial.X0)


@settings(max_examples=examples(150), suppress_health_check=[HealthCheck.too_slow,
                                                           HealthCheck.data_too_large])
@given(d=mutated(), ensure_ascii=st.booleans(), data=st.data())
def test_mutated_documents(d: dict[str, Any], ensure_ascii: bool, data: st.DataObject) -> None:
    raw = serialize(d, ensure_ascii)
    check_reader(raw)
    check_reader(data.draw(corrupted(raw)))


@settings(max_examples=examples(100))
@given(st.binary(max_size=200))
@example(b"\xef\xbb\xbf{}")
@example(b"[" * 100_000)
@example(b'{"a":1}{"a":1}')
@example(b'"\\ud800"')
def test_arbitrary_bytes(data: bytes) -> None:
    check_reader(data)


@settings(max_examples=examples(150), suppress_health_check=[HealthCheck.too_slow])
@given(text=expression_text | ODD_TEXT, D=st.sampled_from([Fraction(1), Fraction(1, 3),
                                                           Fraction(7, 2)]))
@example(text="1/(1e-6 + (x - 0.3)^2)", D=Fraction(1))
@example(text="sqrt(x*(1-x))", D=Fraction(1))
@example(text="tan(x)", D=Fraction(7, 2))
def test_expressions(text: str, D: Fraction) -> None:
    """Accepted expressions are bounded: |u0(x)| <= the rigorous sup at sample points."""
    try:
        e = parse_u0(text, "fuzz.json", "/initial/u0", D)
    except SpecError as err:
        assert "\n" not in str(err) and str(err).isprintable()
        return
    sup = enclose_sup_abs(e, D, 64, max_evals=200)
    assert sup.is_finite()
    with ctx.workprec(64):
        for k in range(5):
            x = D * k / 4
            v = enclose_at(e, arb(fmpq(x.numerator, x.denominator)))
            if v.is_finite():
                assert abs(v).lower() <= sup.upper(), (text, x, v, sup)
