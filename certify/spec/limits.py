"""Input limits: every bound on what certify accepts, as one named constant each.

Each limit is tested at the limit and one past it (tests/unit/test_spec_limits.py).  They keep
hostile or mistaken inputs from costing unbounded time or memory; a legitimate plant file is far
inside all of them.
"""

from __future__ import annotations

from typing import Final

from certify.errors import SpecError

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_DEPTH",
    "MAX_RAW_DEPTH",
    "MAX_DIMENSION",
    "MAX_SAMPLES",
    "MAX_NAME_CHARS",
    "MAX_SIMULATION_STEPS",
    "MAX_NUMBER_CHARS",
    "MAX_EXPONENT",
    "MAX_EXPR_CHARS",
    "MAX_EXPR_DEPTH",
    "MAX_EXPR_NODES",
    "MAX_EXPR_POWER",
    "MAX_SUP_EVALS",
    "MAX_SUP_WORK",
    "MAX_BISECTIONS",
    "MAX_MAGNITUDE_BITS",
    "MAX_PRECISION_BITS",
    "MIN_PRECISION_BITS",
    "validate_precision_bits",
]

#: Largest plant file accepted (bytes).
MAX_FILE_BYTES: Final = 1 << 20
#: Deepest JSON nesting accepted (objects and arrays; the top-level object is depth 1).  A valid
#: plant nests at most 4 deep.
MAX_DEPTH: Final = 8
#: Nesting refused on the raw text, before the JSON parser runs (it recurses per level).
MAX_RAW_DEPTH: Final = 64
#: Largest state dimension n.
MAX_DIMENSION: Final = 64
#: Most samples of a piecewise-linear u0.
MAX_SAMPLES: Final = 10_000
#: Longest plant name (characters).
MAX_NAME_CHARS: Final = 200
#: Most time steps of a simulation (horizon / dt).
MAX_SIMULATION_STEPS: Final = 10_000_000
#: Longest number literal or rational string (characters), checked before any arithmetic; an
#: exact borderline value p/q may need several hundred digits.
MAX_NUMBER_CHARS: Final = 2000
#: Largest |decimal exponent| written in a number: 1e999999 is rejected, never turned into inf.
MAX_EXPONENT: Final = 400
#: Longest u0 expression (characters).
MAX_EXPR_CHARS: Final = 1000
#: Deepest nesting of a u0 expression: both the nesting of parentheses, signs and calls, and the
#: height of its tree (so a chain a + b + ... has at most this many terms).
MAX_EXPR_DEPTH: Final = 64
#: Most nodes of a u0 expression tree.
MAX_EXPR_NODES: Final = 500
#: Largest |n| in x^n.
MAX_EXPR_POWER: Final = 100
#: Most interval evaluations spent bounding sup |u0| over [0, D].
MAX_SUP_EVALS: Final = 4000
#: Most node evaluations (interval evaluations times tree nodes) spent bounding sup |u0|: keeps a
#: large expression from costing more than about a second.
MAX_SUP_WORK: Final = 200_000
#: Most bisections of [0, D]: a piece of width D / 2^MAX_BISECTIONS that still cannot be bounded
#: means u0 is undefined, unbounded or singular there.
MAX_BISECTIONS: Final = 60
#: Largest magnitude of any intermediate value of u0: |v| < 2^MAX_MAGNITUDE_BITS.
MAX_MAGNITUDE_BITS: Final = 65536
#: Highest working precision (bits) any option may request (a future --max-prec).
MAX_PRECISION_BITS: Final = 65536
#: Lowest working precision (bits) any option may request.
MIN_PRECISION_BITS: Final = 64


def validate_precision_bits(bits: int, source: str = "--max-prec") -> int:
    """``bits`` if it is an allowed precision, else a SpecError naming the option."""
    if isinstance(bits, bool) or not isinstance(bits, int) or not (
            MIN_PRECISION_BITS <= bits <= MAX_PRECISION_BITS):
        raise SpecError(source, "", str(bits)[:40], f"a precision between {MIN_PRECISION_BITS} "
                        f"and {MAX_PRECISION_BITS} bits")
    return bits
