"""A plant given as Python values (a dict of lists, numbers, Fractions, numpy arrays) to the
JSON text of a ``certify/plant@1`` file, so that it is validated exactly like a file.

Numbers keep their exact value: an int or a Fraction exactly, a float by its shortest decimal
text (``0.1`` reads as 1/10, like the JSON literal ``0.1`` in a file), a Decimal by its text.
NaN and infinities become the JSON constants the reader refuses with their pointer.  Any other
type is refused here, with the field's JSON pointer, before any numerics.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from decimal import Decimal
from fractions import Fraction
from typing import Any

from certify.errors import SpecError
from certify.spec.jsonload import escape, ptr

__all__ = ["to_json_text"]

_EXPECTED = ("a JSON value: number (int, float, Fraction, Decimal, numpy number), string, "
             "list / tuple / numpy array, or dict with string keys")


def _number(v: Any) -> str | None:
    """JSON text of a number-like value, None when ``v`` is not one."""
    if isinstance(v, bool):
        return "true" if v else "false"  # refused later as "not a number", with its pointer
    if isinstance(v, int):
        return str(v)
    if isinstance(v, Fraction):
        return json.dumps(f"{v.numerator}/{v.denominator}")
    if isinstance(v, Decimal):
        return str(v) if v.is_finite() else ("NaN" if v.is_nan() else
                                             ("Infinity" if v > 0 else "-Infinity"))
    if isinstance(v, float):
        if math.isfinite(v):
            return repr(float(v))  # numpy 2 float64 subclasses float, with its own repr
        return "NaN" if math.isnan(v) else ("Infinity" if v > 0 else "-Infinity")
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        return None
    if isinstance(v, np.bool_):
        return "true" if bool(v) else "false"
    if isinstance(v, np.integer):
        return str(int(v))
    if isinstance(v, np.floating):
        return _number(float(v))
    return None


def _dump(v: Any, p: str, source: str, depth: int) -> str:
    if depth > 64:
        raise SpecError(source, escape(p), "(deep nesting)", "JSON nested at most 8 levels deep")
    num = _number(v)
    if num is not None:
        return num
    if v is None:
        return "null"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=True)
    if isinstance(v, Mapping):
        parts = []
        for k, x in v.items():
            if not isinstance(k, str):
                raise SpecError(source, escape(ptr(p, str(k))), repr(k)[:60],
                                "a string key")
            value = _dump(x, ptr(p, k), source, depth + 1)
            parts.append(f"{json.dumps(k, ensure_ascii=True)}: {value}")
        return "{" + ", ".join(parts) + "}"
    if hasattr(v, "tolist") and not isinstance(v, (list, tuple)):  # numpy arrays
        return _dump(v.tolist(), p, source, depth)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_dump(x, ptr(p, i), source, depth + 1)
                               for i, x in enumerate(v)) + "]"
    raise SpecError(source, escape(p) if p else "", f"a {type(v).__name__}", _EXPECTED)


def to_json_text(doc: Mapping[str, Any], source: str) -> str:
    """The JSON text of ``doc``; SpecError names the pointer of a value of the wrong type."""
    return _dump(doc, "", source, 0)
