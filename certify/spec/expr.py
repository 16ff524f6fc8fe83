"""u0 expressions: certify's own small grammar, never ``eval`` / ``sympify``.

Grammar (docs/plant-format.md, "initial")::

    expr    := term (("+" | "-") term)*
    term    := unary (("*" | "/") unary)*
    unary   := ("+" | "-") unary | power
    power   := primary (("^" | "**") exponent)?          -- -x^2 is -(x^2)
    exponent:= ["+" | "-"] INTEGER | "(" ["+" | "-"] INTEGER ")"
    primary := NUMBER | "x" | "pi" | "e" | FUNC "(" expr ("," expr)* ")" | "(" expr ")"
    FUNC    := sin cos tan exp log sqrt abs min max

Numbers are read exactly (:func:`certify.spec.numbers.parse_exact`).  Exponents are integer
literals only: ``x^x``, ``2^0.5`` and towers ``2^3^4`` are refused.  Length, depth, node count
and exponent size are bounded (:mod:`certify.spec.limits`).  After parsing, the expression is
shown defined and bounded on [0, D] by rigorous interval evaluation
(:func:`certify.spec.u0eval.validate`), so ``log(x)``, ``1/x`` or ``sqrt(x - 1)`` on [0, D]
are input errors.  Error messages escape the user's text; it is never evaluated.
"""

from __future__ import annotations

import difflib
import json
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Final

from certify.errors import SpecError
from certify.spec.exprtree import CONSTANTS, FUNCTIONS, VARIABLE, Expr, Node, evaluate_float
from certify.spec.limits import MAX_EXPR_CHARS, MAX_EXPR_DEPTH, MAX_EXPR_NODES, MAX_EXPR_POWER
from certify.spec.numbers import parse_exact
from certify.spec.u0eval import enclose_at, enclose_sup_abs, enclose_u0_sup, validate

__all__ = [
    "parse_u0",
    "Expr",
    "Node",
    "enclose_sup_abs",
    "enclose_at",
    "enclose_u0_sup",
    "evaluate_float",
]

_TOKEN: Final = re.compile(
    r"(?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op>\*\*|[-+*/^(),])"
    r"|(?P<space>[ \t]+)",
    re.ASCII,
)
_NAMES: Final = (VARIABLE, *CONSTANTS, *FUNCTIONS)


def _esc(text: str) -> str:
    """User text made safe to print: JSON-escaped (quotes, control and non-ASCII characters)."""
    return json.dumps(text, ensure_ascii=True)


@dataclass(frozen=True, slots=True)
class _Tok:
    kind: str  # num, name, op, end
    text: str
    col: int  # 1-based column


class _Parser:
    def __init__(self, text: str, source: str, pointer: str) -> None:
        self.text = text
        self.source = source
        self.pointer = pointer
        self.toks = self._lex()
        self.i = 0
        self.depth = -1  # the top level is depth 0; each "(", call or sign adds one
        self.nodes = 0

    def fail(self, why: str) -> SpecError:
        shown = _esc(self.text)
        if len(shown) > 60:
            shown = shown[:57] + "..."
        return SpecError(self.source, self.pointer, shown, f"an expression in x: {why}")

    def _lex(self) -> list[_Tok]:
        toks: list[_Tok] = []
        pos = 0
        t = self.text
        while pos < len(t):
            m = _TOKEN.match(t, pos)
            if m is None:
                ch = t[pos]
                if ch == ".":
                    raise self.fail(f"'.' at column {pos + 1}: attribute access is not allowed")
                raise self.fail(f"unexpected character {_esc(ch)} at column {pos + 1}")
            kind = m.lastgroup or ""
            if kind != "space":
                toks.append(_Tok(kind, m.group(), pos + 1))
            pos = m.end()
        toks.append(_Tok("end", "", len(t) + 1))
        return toks

    # -- helpers -------------------------------------------------------------------------------
    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def take(self) -> _Tok:
        t = self.toks[self.i]
        self.i += 1
        return t

    def expect(self, text: str) -> None:
        t = self.take()
        if t.text != text:
            raise self.fail(f"expected {_esc(text)} at column {t.col}, found {self.show(t)}")

    @staticmethod
    def show(t: _Tok) -> str:
        return "the end" if t.kind == "end" else _esc(t.text)

    def node(self, op: str, *args: Node, value: Fraction | None = None, power: int = 0,
             func: str = "") -> Node:
        self.nodes += 1
        if self.nodes > MAX_EXPR_NODES:
            raise self.fail(f"at most {MAX_EXPR_NODES} operations and operands")
        height = 1 + max((a.height for a in args), default=-1)
        if height > MAX_EXPR_DEPTH:
            raise self.fail(f"nesting at most {MAX_EXPR_DEPTH} levels deep "
                            f"(column {self.tok.col})")
        return Node(op, args, value, power, func, height)

    def enter(self) -> None:
        self.depth += 1
        if self.depth > MAX_EXPR_DEPTH:
            raise self.fail(f"nesting at most {MAX_EXPR_DEPTH} levels deep "
                            f"(column {self.tok.col})")

    # -- grammar -------------------------------------------------------------------------------
    def parse(self) -> Node:
        root = self.expr()
        t = self.tok
        if t.kind != "end":
            if t.kind == "op" and t.text == ")":
                raise self.fail(f"unbalanced ')' at column {t.col}")
            raise self.fail(f"an operator before {self.show(t)} at column {t.col} "
                            "(write 2*x, not 2x)")
        return root

    def expr(self) -> Node:
        self.enter()
        left = self.term()
        while self.tok.text in ("+", "-") and self.tok.kind == "op":
            op = self.take().text
            left = self.node(op, left, self.term())
        self.depth -= 1
        return left

    def term(self) -> Node:
        left = self.unary()
        while self.tok.text in ("*", "/") and self.tok.kind == "op":
            op = self.take().text
            left = self.node(op, left, self.unary())
        return left

    def unary(self) -> Node:
        if self.tok.kind == "op" and self.tok.text in ("+", "-"):
            sign = self.take().text
            self.enter()
            inner = self.unary()
            self.depth -= 1
            return self.node("neg", inner) if sign == "-" else inner
        return self.power()

    def power(self) -> Node:
        base = self.primary()
        if self.tok.kind == "op" and self.tok.text in ("^", "**"):
            self.take()
            n = self.exponent()
            if self.tok.kind == "op" and self.tok.text in ("^", "**"):
                raise self.fail(f"no exponent towers (a^b^c) at column {self.tok.col}; "
                                "write (a^b)^c with integer exponents")
            return self.node("pow", base, power=n)
        return base

    def exponent(self) -> int:
        paren = self.tok.text == "(" and self.tok.kind == "op"
        if paren:
            self.take()
        sign = 1
        if self.tok.kind == "op" and self.tok.text in ("+", "-"):
            sign = -1 if self.take().text == "-" else 1
        t = self.take()
        if t.kind != "num" or not t.text.isdigit():
            raise self.fail(f"an integer exponent at column {t.col} (found {self.show(t)}); "
                            "only x^n with an integer n is allowed")
        if len(t.text) > 4 or int(t.text) > MAX_EXPR_POWER:
            raise self.fail(f"an exponent of magnitude at most {MAX_EXPR_POWER} at column {t.col}")
        if paren and not (self.tok.kind == "op" and self.tok.text == ")"):
            raise self.fail(f"an integer exponent at column {t.col}; only x^n with an integer "
                            "n is allowed")
        if paren:
            self.take()
        return sign * int(t.text)

    def primary(self) -> Node:
        t = self.take()
        if t.kind == "num":
            text = t.text
            if "." in text:
                mant, _, rest = text.partition(".")
                text = (mant or "0") + "." + (rest if rest[:1].isdigit() else "0" + rest)
            q = parse_exact(text)
            if isinstance(q, str):
                raise self.fail(f"{q} at column {t.col}")
            return self.node("num", value=q)
        if t.kind == "name":
            return self.name(t)
        if t.kind == "op" and t.text == "(":
            inner = self.expr()
            self.expect(")")
            return inner
        raise self.fail(f"a number, x, a constant or a function at column {t.col}, "
                        f"found {self.show(t)}")

    def name(self, t: _Tok) -> Node:
        called = self.tok.kind == "op" and self.tok.text == "("
        if t.text in FUNCTIONS:
            if not called:
                raise self.fail(f"{t.text} is a function: write {t.text}(...) "
                                f"(column {t.col})")
            return self.call(t)
        if called:
            raise self.fail(f"{_esc(t.text)} at column {t.col} is not an allowed function "
                            f"(allowed: {', '.join(FUNCTIONS)})")
        if t.text == VARIABLE:
            return self.node("x")
        if t.text in CONSTANTS:
            return self.node(t.text)
        hint = ([t.text.lower()] if t.text.lower() in _NAMES else
                difflib.get_close_matches(t.text, _NAMES, n=1))
        more = f"; did you mean {hint[0]!r}?" if hint else ""
        raise self.fail(f"unknown name {_esc(t.text)} at column {t.col} (allowed: x, pi, e "
                        f"and the functions {', '.join(FUNCTIONS)}){more}")

    def call(self, t: _Tok) -> Node:
        self.take()  # "(": the argument's expr() counts the level
        args = [self.expr()]
        while self.tok.kind == "op" and self.tok.text == ",":
            self.take()
            args.append(self.expr())
        self.expect(")")
        arity = FUNCTIONS[t.text]
        if arity is None and len(args) < 2:
            raise self.fail(f"{t.text} takes two or more arguments (column {t.col})")
        if arity is not None and len(args) != arity:
            raise self.fail(f"{t.text} takes {arity} argument (column {t.col})")
        return self.node("call", *args, func=t.text)


def parse_u0(text: str, source: str, pointer: str, D: Fraction) -> Expr:
    """Parse ``text`` as an expression in x and show it defined and bounded on [0, D].

    Raises :class:`SpecError` naming ``pointer`` when ``text`` is not in the grammar, exceeds a
    limit, or is undefined or unbounded somewhere on [0, D].
    """
    if len(text) > MAX_EXPR_CHARS:
        shown = _esc(text[:50]) + "..."
        raise SpecError(source, pointer, shown,
                        f"an expression of at most {MAX_EXPR_CHARS} characters (got {len(text)})")
    p = _Parser(text, source, pointer)
    if p.tok.kind == "end":
        raise p.fail("an empty expression")
    expr = Expr(p.parse(), text, source, pointer)
    validate(expr, D)
    return expr
