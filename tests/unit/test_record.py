"""certify.record.Record behaves as ``@dataclass(frozen=True)`` does: every Record on the check
path is compared with a dataclass twin built from the same fields."""

from __future__ import annotations

import copy
import dataclasses
import importlib
import inspect
import pickle
from typing import Any

import pytest

from certify.record import Record, field, replace

#: the modules whose records ``certify check`` builds (all of them are imported by it)
MODULES = ("certify.spec.plant", "certify.evidence", "certify.result", "certify.check",
           "certify.constants.enclose", "certify.constants.exp_bound",
           "certify.constants.formulas", "certify.constants.registry",
           "certify.design_help.note", "certify.hypotheses.conditions",
           "certify.hypotheses.structural", "certify.quantizers.pair",
           "certify.constants.expb_lyapunov", "certify.constants.expb_spectrum",
           "certify.constants.expb_sweep")


def _records() -> list[type[Record]]:
    out = []
    for name in MODULES:
        mod = importlib.import_module(name)
        out += [v for v in vars(mod).values() if isinstance(v, type) and issubclass(v, Record)
                and v is not Record and v.__module__ == name]
    return out


RECORDS = _records()


def _twin(cls: type[Record]) -> Any:
    """The frozen dataclass with the same fields, defaults and compare/repr flags."""
    specs = [(f.name, f.type, f) for f in dataclasses.fields(cls)]  # type: ignore[arg-type]
    twin = dataclasses.make_dataclass(cls.__name__, [(n, t, dataclasses.field(
        compare=f.compare, repr=f.repr, default=f.default, default_factory=f.default_factory))
        for n, t, f in specs], frozen=True)
    twin.__qualname__ = cls.__qualname__
    return twin


def _values(cls: type[Record], offset: int = 0) -> dict[str, Any]:
    return {f.name: (i + offset, f"v{i}") for i, f in enumerate(dataclasses.fields(cls))}  # type: ignore[arg-type]


def test_the_check_path_has_records() -> None:
    names = {c.__name__ for c in RECORDS}
    assert {"Plant", "CheckResult", "CheckItem", "Enclosure", "ExpBoundEvidence"} <= names
    assert len(RECORDS) >= 30


@pytest.mark.parametrize("cls", RECORDS, ids=lambda c: c.__qualname__)
def test_record_matches_its_dataclass_twin(cls: type[Record]) -> None:
    twin = _twin(cls)
    kw = _values(cls)
    r, t = cls(**kw), twin(**kw)
    assert repr(r) == repr(t)
    assert hash(r) == hash(t)
    assert r == cls(**kw)
    assert (r != cls(**kw)) is False  # __ne__ from __eq__
    assert (r == cls(**_values(cls, 1))) == (t == twin(**_values(cls, 1)))
    assert r != t  # another class: never equal, like two dataclasses
    assert cls.__match_args__ == twin.__match_args__
    assert str(inspect.signature(cls)) == str(inspect.signature(twin))
    assert [f.name for f in dataclasses.fields(r)] == list(kw)  # type: ignore[arg-type]
    assert dataclasses.asdict(r) == dataclasses.asdict(t)  # type: ignore[call-overload]
    assert dataclasses.is_dataclass(r)
    positional = cls(*kw.values())
    assert positional == r
    assert pickle.loads(pickle.dumps(r)) == r
    assert copy.deepcopy(r) == r
    first = next(iter(kw), "no_field")  # DissipativeProof has none
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(r, first, 0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        delattr(r, first)
    if kw:
        changed = replace(r, **{first: "new"})
        assert getattr(changed, first) == "new" and getattr(r, first) == kw[first]
        assert dataclasses.replace(r, **{first: "new"}) == changed  # type: ignore[type-var]


class _Point(Record):
    """A record with defaults, a factory and a field left out of eq and repr."""

    x: int
    y: int = 2
    tags: tuple[str, ...] = field(default_factory=tuple)
    note: object = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.x < 0:
            raise ValueError("x < 0")


def test_defaults_factory_compare_repr_and_post_init() -> None:
    p = _Point(1)
    assert (p.x, p.y, p.tags, p.note) == (1, 2, (), None)
    assert repr(p) == "_Point(x=1, y=2, tags=())"
    assert _Point(1, note="a") == _Point(1, note="b")
    assert hash(_Point(1, note="a")) == hash(_Point(1, note="b")) == hash((1, 2, ()))
    assert _Point(1) != _Point(1, 3)
    with pytest.raises(ValueError, match="x < 0"):
        _Point(-1)
    match p:
        case _Point(a, b):
            assert (a, b) == (1, 2)
        case _:
            pytest.fail("no match")


@pytest.mark.parametrize("call, message", [
    (lambda: _Point(), "missing required argument: 'x'"),
    (lambda: _Point(1, x=1), "multiple values for argument 'x'"),
    (lambda: _Point(1, z=1), "unexpected keyword argument 'z'"),
    (lambda: _Point(1, 2, (), None, 5), "takes 4 arguments but 5 were given"),
    (lambda: replace(_Point(1), z=1), "no field 'z'"),
])
def test_bad_arguments_raise_type_error(call: Any, message: str) -> None:
    with pytest.raises(TypeError, match=message):
        call()


def test_a_field_without_default_after_one_with_default_is_an_error() -> None:
    with pytest.raises(TypeError, match="non-default argument 'b'"):
        class _Bad(Record):
            a: int = 1
            b: int


def test_class_variables_are_not_fields() -> None:
    from typing import ClassVar

    class _C(Record):
        kind: ClassVar[str] = "c"
        a: int

    assert _C.__match_args__ == ("a",) and _C(1).kind == "c"


def test_field_takes_one_default() -> None:
    with pytest.raises(ValueError):
        field(default=1, default_factory=list)
