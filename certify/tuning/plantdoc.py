"""Plant files as plain JSON documents: edit a field, write exact numbers, read back.

The one place where :mod:`certify.tuning` turns an edited document into a
:class:`~certify.spec.plant.Plant`: :func:`plant_from_document` validates it with the same reader
as ``certify check`` (so a tuned or swept plant is exactly what ``check`` would read).
"""

from __future__ import annotations

import copy
import json
from fractions import Fraction
from typing import Any

from certify.errors import SpecError
from certify.spec.numbers import NumberText
from certify.spec.plant import Plant
from certify.spec.reader import parse_plant_bytes

__all__ = ["plain_document", "plant_from_document", "exact_json", "get_pointer", "set_pointer",
           "document_bytes", "split_pointer"]


def plain_document(doc: Any) -> Any:
    """A JSON-serializable copy of a document as read: integer literals stay JSON integers,
    every other number becomes its exact decimal text as a string (read back exactly)."""
    if isinstance(doc, NumberText):
        text = str(doc)
        return int(text) if text.lstrip("-").isdigit() else text
    if isinstance(doc, dict):
        return {str(k): plain_document(v) for k, v in doc.items()}
    if isinstance(doc, list):
        return [plain_document(v) for v in doc]
    return doc


def exact_json(q: Fraction) -> int | str:
    """A Fraction as a plant-file number: an integer, or the exact string ``"p/q"``."""
    return q.numerator if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def _scalar(v: Any) -> bool:
    return not isinstance(v, (dict, list))


def _dump(v: Any, indent: str) -> str:
    """JSON with objects one key per line and lists of numbers (rows of A) on one line."""
    if isinstance(v, dict):
        if not v:
            return "{}"
        inner = indent + "  "
        items = [f"{inner}{json.dumps(k, ensure_ascii=False)}: {_dump(x, inner)}"
                 for k, x in v.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}"
    if isinstance(v, list) and all(_scalar(x) for x in v):
        return json.dumps(v, ensure_ascii=False, allow_nan=False)
    if isinstance(v, list):
        inner = indent + "  "
        return "[\n" + ",\n".join(inner + _dump(x, inner) for x in v) + "\n" + indent + "]"
    return json.dumps(v, ensure_ascii=False, allow_nan=False)


def document_bytes(doc: Any) -> bytes:
    """The deterministic text of a plant document, in its own key order (a plant file reads
    best that way), rows of numbers on one line."""
    return (_dump(doc, "") + "\n").encode("utf-8")


def plant_from_document(doc: Any, source: str) -> Plant:
    """Validate a plain document exactly as ``certify check`` reads a file (SpecError if bad)."""
    return parse_plant_bytes(document_bytes(doc), source)


def split_pointer(pointer: str) -> list[str]:
    """RFC 6901 JSON pointer -> reference tokens (``"/A/0/1"`` -> ``["A", "0", "1"]``)."""
    if not pointer.startswith("/"):
        raise SpecError("--param", "", pointer, "a JSON pointer such as /D or /A/0/1")
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer[1:].split("/")]


def _step(node: Any, token: str, pointer: str) -> Any:
    if isinstance(node, dict) and token in node:
        return node[token]
    if isinstance(node, list) and token.isdigit() and int(token) < len(node):
        return node[int(token)]
    raise SpecError("--param", "", pointer, "a pointer to an existing field of the plant file")


def get_pointer(doc: Any, pointer: str) -> Any:
    node = doc
    for token in split_pointer(pointer):
        node = _step(node, token, pointer)
    return node


def set_pointer(doc: Any, pointer: str, value: Any) -> Any:
    """A deep copy of ``doc`` with the field at ``pointer`` (which must exist) set to value."""
    tokens = split_pointer(pointer)
    out = copy.deepcopy(doc)
    node = out
    for token in tokens[:-1]:
        node = _step(node, token, pointer)
    last = tokens[-1]
    _step(node, last, pointer)  # must exist
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return out
