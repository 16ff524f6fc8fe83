"""Frozen value records: the behaviour of ``@dataclass(frozen=True)`` without its start-up cost.

``@dataclass`` compiles five or six methods per class with ``exec`` (~1 ms each class on
CPython 3.11); the ~30 records on the path of ``certify check`` cost ~30 ms of a ~250 ms
process.  A :class:`Record` subclass gets the same behaviour from methods written once here:

- ``__init__`` with the fields in order as positional or keyword arguments, defaults from the
  class body or :func:`field` (``default``, ``default_factory``), ``TypeError`` for a missing,
  repeated or unknown argument, then ``__post_init__`` if the class has one;
- ``__eq__`` (same class and equal compared fields), ``__hash__`` (of the compared fields, the
  same value a frozen dataclass has), ``__repr__`` (``Name(a=1, b=2)``, ``field(repr=False)``
  left out), ``__match_args__``;
- assignment and deletion raise :class:`dataclasses.FrozenInstanceError`;
- ``dataclasses.fields``, ``replace``, ``asdict`` and ``is_dataclass`` work: the
  ``__dataclass_fields__`` they read is built on first use (a throwaway dataclass with the same
  fields), so only code that asks pays for it.  certify itself uses :func:`replace`;
- ``inspect.signature`` (and so ``help``) shows the fields as the constructor's parameters.

Type checkers see a frozen dataclass (PEP 681 ``dataclass_transform``), so ``mypy --strict``
checks constructor calls and rejects assignments as for ``@dataclass(frozen=True)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar, TypeVar, dataclass_transform, overload

__all__ = ["Record", "field", "replace"]

_T = TypeVar("_T")
_R = TypeVar("_R", bound="Record")


class _Missing:
    __slots__ = ()

    def __repr__(self) -> str:
        return "MISSING"


_MISSING: Any = _Missing()


class Field:
    """What :func:`field` records for one field of a :class:`Record`."""

    __slots__ = ("default", "default_factory", "compare", "repr")

    def __init__(self, default: Any, default_factory: Any, compare: bool, repr: bool) -> None:
        self.default, self.default_factory = default, default_factory
        self.compare, self.repr = compare, repr


@overload
def field(*, default: _T, compare: bool = True, repr: bool = True) -> _T: ...
@overload
def field(*, default_factory: Callable[[], _T], compare: bool = True, repr: bool = True) -> _T: ...
@overload
def field(*, compare: bool = True, repr: bool = True) -> Any: ...
def field(*, default: Any = _MISSING, default_factory: Any = _MISSING, compare: bool = True,
          repr: bool = True) -> Any:
    """A field's options, as ``dataclasses.field`` takes them (the subset certify uses)."""
    if default is not _MISSING and default_factory is not _MISSING:
        raise ValueError("cannot specify both default and default_factory")
    return Field(default, default_factory, compare, repr)


def _is_classvar(annotation: object) -> bool:
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    return isinstance(text, str) and text.replace("typing.", "").startswith("ClassVar")


class _DataclassFields:
    """``__dataclass_fields__`` of a Record class, built on first access and then cached."""

    def __get__(self, obj: object, owner: type[Record]) -> dict[str, Any]:
        import dataclasses

        specs = [(name, owner.__record_types__[name], dataclasses.field(
            compare=f.compare, repr=f.repr,
            **({"default": f.default} if f.default is not _MISSING else {}),
            **({"default_factory": f.default_factory}
               if f.default_factory is not _MISSING else {})))
            for name, f in owner.__record_fields__.items()]
        fields: dict[str, Any] = dataclasses.make_dataclass(
            owner.__name__, specs, frozen=True).__dataclass_fields__  # type: ignore[attr-defined]
        type.__setattr__(owner, "__dataclass_fields__", fields)
        return fields


class _Signature:
    """``__signature__`` of a Record class (what ``inspect.signature`` and ``help`` show): the
    fields as keyword-or-positional parameters, built on first access."""

    def __get__(self, obj: object, owner: type[Record]) -> Any:
        if obj is not None:
            raise AttributeError("__signature__")
        import inspect

        def default(f: Field) -> Any:
            if f.default is not _MISSING:
                return f.default
            return inspect.Parameter.empty if f.default_factory is _MISSING else _FACTORY

        return inspect.Signature([inspect.Parameter(
            name, inspect.Parameter.POSITIONAL_OR_KEYWORD, default=default(f),
            annotation=owner.__record_types__[name])
            for name, f in owner.__record_fields__.items()], return_annotation=None)


class _Factory:
    __slots__ = ()

    def __repr__(self) -> str:
        return "<factory>"  # as dataclasses show a default_factory


_FACTORY = _Factory()


@dataclass_transform(frozen_default=True, field_specifiers=(field,))
class Record:
    """Base of the frozen records (see the module docstring)."""

    __slots__ = ()
    __record_fields__: ClassVar[dict[str, Field]] = {}
    __record_types__: ClassVar[dict[str, object]] = {}
    __record_names__: ClassVar[tuple[str, ...]] = ()
    __record_compare__: ClassVar[tuple[str, ...]] = ()
    __record_repr__: ClassVar[tuple[str, ...]] = ()
    __dataclass_fields__: ClassVar[Any] = _DataclassFields()
    __signature__: ClassVar[Any] = _Signature()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        fields = dict(cls.__record_fields__)
        types = dict(cls.__record_types__)
        for name, annotation in cls.__dict__.get("__annotations__", {}).items():
            if _is_classvar(annotation):
                continue
            value = cls.__dict__.get(name, _MISSING)
            f = value if isinstance(value, Field) else Field(value, _MISSING, True, True)
            fields[name], types[name] = f, annotation
            if f.default is _MISSING:
                if name in cls.__dict__:
                    type.__delattr__(cls, name)
            else:
                type.__setattr__(cls, name, f.default)  # the class attribute is the default
        seen_default = False
        for name, f in fields.items():
            has = f.default is not _MISSING or f.default_factory is not _MISSING
            if seen_default and not has:
                raise TypeError(f"non-default argument {name!r} follows default argument")
            seen_default = seen_default or has
        cls.__record_fields__, cls.__record_types__ = fields, types
        cls.__record_names__ = tuple(fields)
        cls.__record_compare__ = tuple(n for n, f in fields.items() if f.compare)
        cls.__record_repr__ = tuple(n for n, f in fields.items() if f.repr)
        type.__setattr__(cls, "__match_args__", cls.__record_names__)

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        cls = type(self)
        names = cls.__record_names__
        if len(args) > len(names):
            raise TypeError(f"{cls.__name__}() takes {len(names)} arguments but {len(args)} "
                            "were given")
        d = self.__dict__
        for name, value in zip(names, args, strict=False):
            if name in kwargs:
                raise TypeError(f"{cls.__name__}() got multiple values for argument {name!r}")
            d[name] = value
        for name in names[len(args):]:
            if name in kwargs:
                d[name] = kwargs.pop(name)
                continue
            f = cls.__record_fields__[name]
            if f.default is not _MISSING:
                d[name] = f.default
            elif f.default_factory is not _MISSING:
                d[name] = f.default_factory()
            else:
                raise TypeError(f"{cls.__name__}() missing required argument: {name!r}")
        if kwargs:
            raise TypeError(f"{cls.__name__}() got an unexpected keyword argument "
                            f"{next(iter(kwargs))!r}")
        post = getattr(self, "__post_init__", None)
        if post is not None:
            post()

    def __setattr__(self, name: str, value: object) -> None:
        from dataclasses import FrozenInstanceError

        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        from dataclasses import FrozenInstanceError

        raise FrozenInstanceError(f"cannot delete field {name!r}")

    def __record_key__(self) -> tuple[object, ...]:
        d = self.__dict__
        return tuple(d[n] for n in type(self).__record_compare__)

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self.__record_key__() == other.__record_key__()

    def __hash__(self) -> int:
        return hash(self.__record_key__())

    def __repr__(self) -> str:
        d = self.__dict__
        inner = ", ".join(f"{n}={d[n]!r}" for n in type(self).__record_repr__)
        return f"{type(self).__qualname__}({inner})"


def replace(obj: _R, /, **changes: Any) -> _R:
    """A copy of ``obj`` with some fields changed (``dataclasses.replace`` for a Record)."""
    d = obj.__dict__
    values = {n: d[n] for n in type(obj).__record_names__}
    unknown = set(changes) - set(values)
    if unknown:
        raise TypeError(f"{type(obj).__name__} has no field {sorted(unknown)[0]!r}")
    values.update(changes)
    return type(obj)(**values)
