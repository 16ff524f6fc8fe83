"""u0 expressions: the grammar, its limits and its refusals (certify.spec.expr)."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
from flint import arb, ctx, fmpq

from certify.errors import SpecError
from certify.spec.expr import enclose_at, parse_u0
from certify.spec.limits import (
    MAX_EXPR_CHARS,
    MAX_EXPR_DEPTH,
    MAX_EXPR_NODES,
    MAX_EXPR_POWER,
)

SRC, PTR, D = "plant.json", "/initial/u0", Fraction(1)


def parse(text: str, D: Fraction = D):  # noqa: ANN201 - test helper
    return parse_u0(text, SRC, PTR, D)


def assert_refused(text: str, D: Fraction = D) -> SpecError:
    with pytest.raises(SpecError) as info:
        parse(text, D)
    e = info.value
    assert e.source == SRC and e.pointer == PTR
    msg = str(e)
    assert msg.startswith(f"{SRC}: {PTR} = ")
    assert "\n" not in msg and "\r" not in msg and msg.isprintable()
    return e


def value_at(text: str, x: str) -> arb:
    with ctx.workprec(200):
        q = Fraction(x)
        return enclose_at(parse(text), arb(fmpq(q.numerator, q.denominator)))


mpmath.mp.dps = 130  # reference values, 110 digits shown

# (expression, x, 60-digit reference)
VALUES = [
    ("-x^2", "2", -4),
    ("2^-1", "0", mpmath.mpf(1) / 2),
    ("2**3", "0", 8),
    ("1-2-3", "0", -4),
    ("8/2/2", "0", 2),
    ("2*3^2", "0", 18),
    ("(2*3)^2", "0", 36),
    ("--x", "3", 3),
    ("+x", "3", 3),
    ("(x + 1)^(-1)", "3", mpmath.mpf(1) / 4),
    ("x ** (+2)", "3", 9),
    ("1.5e1 + .5 + 1. + 2E-1", "0", mpmath.mpf("16.7")),
    ("0.1", "0", mpmath.mpf(1) / 10),  # exact 1/10, not the double
    ("e", "0", mpmath.e),
    ("pi*x", "2", 2 * mpmath.pi),
    ("min(1, 2, x)", "0.5", mpmath.mpf(1) / 2),
    ("max(x, 1 - x)", "0.25", mpmath.mpf(3) / 4),
    ("abs(x - 3)", "1", 2),
    ("sin(x) + cos(x)", "0.5", mpmath.sin(0.5) + mpmath.cos(mpmath.mpf(1) / 2)),
    ("tan(x)", "1", mpmath.tan(1)),
    ("exp(-x) * log(1 + x)", "2", mpmath.exp(-2) * mpmath.log(3)),
    ("sqrt(x)", "2", mpmath.sqrt(2)),
    ("\tx *\t2 ", "3", 6),
    ("10*exp(-x^2/2)", "1", 10 * mpmath.exp(mpmath.mpf(-1) / 2)),
]


@pytest.mark.parametrize(("text", "x", "ref"), VALUES)
def test_values_are_enclosed(text: str, x: str, ref: object) -> None:
    v = value_at(text, x)
    r = mpmath.mpf(ref)  # type: ignore[arg-type]
    with ctx.workprec(400):
        ref = arb(mpmath.nstr(r, 110))
    assert v.contains(ref), (text, v, r)
    with ctx.workprec(200):
        assert v.rad() < arb("1e-40")  # 200 bits: the enclosure is also tight


def test_sin_value_uses_half_not_a_double() -> None:
    # 0.5 is dyadic; the point of this check is sin(0.1) with 0.1 read as 1/10 exactly.
    v = value_at("sin(x)", "1/10")
    with ctx.workprec(400):
        assert v.contains(arb(mpmath.nstr(mpmath.sin(mpmath.mpf(1) / 10), 110)))


@pytest.mark.parametrize(("text", "fragment"), [
    ("y + 1", 'unknown name "y"'),
    ("sinx", "unknown name"),
    ("exq(x)", "not an allowed function"),
    ("X", "did you mean 'x'"),
    ("__import__('os')", "unexpected character"),
    ("__import__(x)", "not an allowed function"),
    ("open(x)", "not an allowed function"),
    ("x(2)", "not an allowed function"),
    ("x.real", "attribute access"),
    ("(1).__class__", "attribute access"),
    ("sin.x", "attribute access"),
    ("2^3^4", "no exponent towers"),
    ("x**2**2", "no exponent towers"),
    ("x^x", "integer exponent"),
    ("2^0.5", "integer exponent"),
    ("x^(1/2)", "integer exponent"),
    ("x^(-(2))", "integer exponent"),
    ("x^1e1", "integer exponent"),
    (f"x^{MAX_EXPR_POWER + 1}", f"at most {MAX_EXPR_POWER}"),
    (f"x^-{MAX_EXPR_POWER + 1}", f"at most {MAX_EXPR_POWER}"),
    ("x^99999999999999999999", f"at most {MAX_EXPR_POWER}"),
    ("1e999999", "exponent of magnitude at most"),
    ("", "empty"),
    ("   ", "empty"),
    ("(x", 'expected ")"'),
    ("x)", "unbalanced"),
    ("2x", "write 2*x"),
    ("x y", "an operator before"),
    ("sin x", "is a function"),
    ("sin()", "a number, x"),
    ("min(1)", "two or more"),
    ("sin(1, 2)", "takes 1 argument"),
    ("lambda: 1", "unexpected character"),
    ("lambda", "unknown name"),
    ("[1]", "unexpected character"),
    ("x; 1", "unexpected character"),
    ("x\n+1", "unexpected character"),
    ("x # comment", "unexpected character"),
    ("é", "unexpected character"),
    ("x\u200b", "unexpected character"),
    ("1 // 2", "a number, x"),
    ("x == 1", "unexpected character"),
    ("x % 2", "unexpected character"),
    ("'x'", "unexpected character"),
])
def test_refused_syntax(text: str, fragment: str) -> None:
    e = assert_refused(text)
    assert fragment in e.expected, e.expected


@pytest.mark.parametrize(("text", "D"), [
    ("log(x)", 1), ("1/x", 1), ("sqrt(x - 1)", 1), ("tan(2*x)", 1), ("sin(x)/x", 1),
    ("x^-1", 1), ("log(x - 2)", 1), ("1/(x - 1/2)", 1), ("1/(x - 0.3)", 1), ("log(0)", 1),
    ("sqrt(-1)", 1), ("1/sin(x - 1/3)", 1), ("1/(1 - x)", 1), ("sqrt(1/3 - x)", 1),
    ("tan(x)", 2), ("1/(x - 5)", 10), ("exp(exp(exp(exp(x + 10))))", 1), ("(1e400)^100", 1),
])
def test_refused_undefined_or_unbounded(text: str, D: int) -> None:
    e = assert_refused(text, Fraction(D))
    assert "defined and bounded on [0, D]" in e.expected


@pytest.mark.parametrize("text", [
    "sqrt(x)", "sqrt(x*(1-x))", "log(1 + x)", "1/(1 + x^2)", "1/(1e-6 + (x - 0.3)^2)",
    "sqrt(1 - x)", "x^-2 + 1 - x^-2 + 1/(x+1)^2", "tan(x)", "abs(log(x + 1e-300))",
])
def test_accepted_on_unit_interval(text: str) -> None:
    if "x^-2 + 1" in text:  # x^-2 is unbounded at 0: this one must be refused
        assert_refused(text)
    else:
        assert parse(text) is not None  # accepted: parse_u0 returned a tree, raised nothing


def test_escaping_in_messages() -> None:
    e = assert_refused('x + "\x1b[31m"\n')
    assert "\x1b" not in str(e)
    assert "\\u001b" in str(e)


# -- limits, at the limit and one past ------------------------------------------------------------

def test_length_limit() -> None:
    parse("x" + " " * (MAX_EXPR_CHARS - 1))
    e = assert_refused("x" + " " * MAX_EXPR_CHARS)
    assert f"at most {MAX_EXPR_CHARS} characters" in e.expected


def test_paren_depth_limit() -> None:
    k = MAX_EXPR_DEPTH
    parse("(" * k + "x" + ")" * k)
    e = assert_refused("(" * (k + 1) + "x" + ")" * (k + 1))
    assert f"nesting at most {MAX_EXPR_DEPTH}" in e.expected


def test_unary_depth_limit() -> None:
    k = MAX_EXPR_DEPTH
    parse("-" * k + "x")  # k signs: depth k, tree height k
    assert_refused("-" * (k + 1) + "x")


def test_tree_height_limit() -> None:
    n = MAX_EXPR_DEPTH
    parse("+".join(["x"] * (n + 1)))  # a left-deep chain of n additions: height n
    e = assert_refused("+".join(["x"] * (n + 2)))
    assert "nesting at most" in e.expected


def test_call_depth_limit() -> None:
    k = MAX_EXPR_DEPTH
    parse("abs(" * k + "x" + ")" * k)
    assert_refused("abs(" * (k + 1) + "x" + ")" * (k + 1))


def test_node_limit() -> None:
    group = "(" + "+".join(["x"] * 25) + ")"  # 49 nodes
    text = "+".join([group] * 10)  # 10 * 49 + 9 = 499 nodes
    parse(text)
    parse("-" + text)  # one negation more: 500 nodes
    e = assert_refused("-" + text.replace("(x", "(-x", 1))  # 501 nodes
    assert f"at most {MAX_EXPR_NODES}" in e.expected


def test_exponent_limit() -> None:
    parse(f"x^{MAX_EXPR_POWER}")
    parse(f"(x + 1)^-{MAX_EXPR_POWER}")
    assert_refused(f"x^{MAX_EXPR_POWER + 1}")
