"""Escaping of user-supplied text (plant names, file names) for each output format."""

from __future__ import annotations

import json

__all__ = ["text_safe", "md_safe", "tex_safe"]


def text_safe(s: str) -> str:
    """Printable in a terminal: control characters and quotes escaped (JSON string rules)."""
    return json.dumps(s, ensure_ascii=False)


_MD_SPECIAL = set("\\`*_{}[]()<>#+-.!|~$&")


def md_safe(s: str) -> str:
    """Inline Markdown: every punctuation with meaning is backslash-escaped, newlines removed."""
    out = []
    for ch in s:
        if ch in "\r\n\t" or ord(ch) < 32:
            out.append(" ")
        elif ch in _MD_SPECIAL:
            out.append("\\" + ch)
        else:
            out.append(ch)
    return "".join(out)


_TEX = {
    "\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#",
    "^": r"\textasciicircum{}", "_": r"\_", "~": r"\textasciitilde{}", "%": r"\%",
    "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}",
}


def tex_safe(s: str) -> str:
    """LaTeX text mode: specials replaced by their commands; non-ASCII dropped to '?'."""
    out = []
    for ch in s:
        if ch in _TEX:
            out.append(_TEX[ch])
        elif ord(ch) < 32:
            out.append(" ")
        elif ord(ch) > 126:
            out.append("?")
        else:
            out.append(ch)
    return "".join(out)
