"""Bytes to a JSON document, safely: the first half of reading a plant file.

Refuses, with a :class:`SpecError` naming the JSON pointer: files over the size limit, a
byte-order mark, invalid UTF-8, nesting deeper than the limit (on the raw text first, so the
JSON parser never recurses deeply), text that is not exactly one JSON document, duplicate keys,
the non-standard constants NaN / Infinity (kept as :class:`NonFinite` and rejected where they
sit), and strings with lone surrogates (they cannot be written as UTF-8).  Numbers are kept as
their literal text (:class:`NumberText`), never turned into floats.
"""

from __future__ import annotations

import json
from typing import Any

from certify.errors import SpecError
from certify.spec.limits import MAX_DEPTH, MAX_FILE_BYTES, MAX_RAW_DEPTH
from certify.spec.numbers import NonFinite, NumberText

__all__ = ["Obj", "MISSING", "load_document", "show", "ptr", "escape"]


class _Missing:
    """The value shown for a required key that is absent."""

    def __repr__(self) -> str:
        return "(missing)"


MISSING = _Missing()


class Obj(dict[str, Any]):
    """A JSON object that remembers keys it saw twice."""

    duplicates: list[str]


def _pairs_hook(pairs: list[tuple[str, Any]]) -> Obj:
    obj = Obj()
    obj.duplicates = []
    for k, v in pairs:
        if k in obj:
            obj.duplicates.append(k)
        obj[k] = v
    return obj


def escape(text: str) -> str:
    """``text`` with every non-printable character (controls, lone surrogates, line breaks)
    written as an escape, so a message stays one printable line."""
    if text.isprintable():
        return text
    out = []
    for ch in text:
        if ch.isprintable():
            out.append(ch)
        else:
            out.append(json.dumps(ch, ensure_ascii=True)[1:-1])
    return "".join(out)


def show(value: Any) -> str:
    """A short, escaped rendering of a JSON value for messages."""
    if isinstance(value, (NumberText, NonFinite)):
        text = str(value)
    elif value is MISSING:
        text = "(missing)"
    elif isinstance(value, str):
        text = json.dumps(value, ensure_ascii=True)
    elif isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, dict):
        text = "{...}"
    elif isinstance(value, list):
        text = f"[...] ({len(value)} items)"
    else:  # pragma: no cover - json produces nothing else
        text = type(value).__name__
    return text if len(text) <= 60 else text[:57] + "..."


def ptr(base: str, key: str | int) -> str:
    """The JSON pointer (RFC 6901) of ``key`` under ``base``."""
    k = str(key).replace("~", "~0").replace("/", "~1")
    return f"{base}/{k}"


def _raw_depth(text: str, source: str) -> None:
    depth = 0
    in_str = False
    esc = False
    for ch in text:
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_RAW_DEPTH:
                raise SpecError(source, "", f"nesting deeper than {MAX_RAW_DEPTH}",
                                f"JSON nested at most {MAX_DEPTH} levels deep")
        elif ch in "]}":
            depth -= 1


def _has_surrogate(s: str) -> bool:
    try:
        s.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _walk(doc: Any, source: str) -> None:
    """Check nesting depth and strings everywhere, iteratively, with exact pointers."""
    stack: list[tuple[Any, str, int]] = [(doc, "", 1)]
    while stack:
        v, p, d = stack.pop()
        if isinstance(v, (dict, list)) and d > MAX_DEPTH:
            raise SpecError(source, escape(p), show(v),
                            f"JSON nested at most {MAX_DEPTH} levels deep")
        if isinstance(v, dict):
            for k, x in v.items():
                kp = ptr(p, k)
                if _has_surrogate(k):
                    raise SpecError(source, escape(kp), show(k),
                                    "a key of valid Unicode text (no lone surrogates)")
                stack.append((x, kp, d + 1))
        elif isinstance(v, list):
            stack.extend((x, ptr(p, i), d + 1) for i, x in enumerate(v))
        elif isinstance(v, str) and _has_surrogate(v):
            raise SpecError(source, escape(p), show(v),
                            "valid Unicode text (no lone surrogates)")


def load_document(data: bytes, source: str) -> Any:
    """Parse the bytes of one JSON document under the limits; raise SpecError otherwise."""
    if len(data) > MAX_FILE_BYTES:
        raise SpecError(source, "", f"{len(data)} bytes",
                        f"a file of at most {MAX_FILE_BYTES} bytes")
    if data.startswith(b"\xef\xbb\xbf"):
        raise SpecError(source, "", "byte-order mark", "UTF-8 without a byte-order mark")
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise SpecError(source, "", "UTF-16 byte-order mark", "UTF-8 text")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SpecError(source, "", f"byte {exc.start} (0x{data[exc.start]:02x})",
                        "UTF-8 text") from None
    _raw_depth(text, source)
    try:
        doc = json.loads(text, object_pairs_hook=_pairs_hook, parse_float=NumberText,
                         parse_int=NumberText, parse_constant=NonFinite)
    except RecursionError:  # pragma: no cover - prevented by _raw_depth
        raise SpecError(source, "", "deep nesting",
                        f"JSON nested at most {MAX_DEPTH} levels deep") from None
    except ValueError as exc:
        msg = exc.args[0] if exc.args else str(exc)
        if isinstance(exc, json.JSONDecodeError) and exc.msg == "Extra data":
            raise SpecError(source, "", f"more text at line {exc.lineno} column {exc.colno}",
                            "exactly one JSON document") from None
        if isinstance(exc, json.JSONDecodeError):
            where = f"line {exc.lineno} column {exc.colno}"
            raise SpecError(source, "", f"not JSON at {where}",
                            f"valid JSON ({escape(exc.msg)})") from None
        raise SpecError(source, "", "not JSON", f"valid JSON ({escape(str(msg))})") from None
    _walk(doc, source)
    return doc
