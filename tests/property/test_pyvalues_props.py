"""A plant given as Python values reads exactly like the same plant as a file."""

from __future__ import annotations

import json
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from certify.spec.reader import parse_plant_bytes, read_plant

finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6)
numbers = st.one_of(
    st.integers(-10**30, 10**30),
    st.fractions(max_denominator=10**12),
    finite,
    finite.map(np.float64),
    st.integers(-10**6, 10**6).map(np.int64),
    st.decimals(allow_nan=False, allow_infinity=False, places=6, min_value=-10**6,
                max_value=10**6),
)


def _exact(v: object) -> Fraction:
    """What the value means exactly: a float by its shortest decimal text."""
    if isinstance(v, (float, np.floating)):
        return Fraction(repr(float(v)))
    if isinstance(v, Decimal):
        return Fraction(str(v))
    return Fraction(int(v)) if isinstance(v, (int, np.integer)) else Fraction(v)


@given(st.lists(numbers, min_size=4, max_size=4))
def test_python_numbers_read_exactly(vals: list[object]) -> None:
    base = json.loads(Path("examples/paper_theorem1_holds.json").read_text())
    base["A"] = [[vals[0], vals[1]], [vals[2], vals[3]]]
    p = read_plant(base)
    got = [x for row in p.A for x in row]
    assert got == [_exact(v) for v in vals]
    # the same as writing the numbers as exact strings in a file
    text = dict(base, A=[[str(_exact(v)) for v in vals[:2]], [str(_exact(v)) for v in vals[2:]]])
    f = parse_plant_bytes(json.dumps(text).encode(), "x.json")
    assert f.A == p.A
