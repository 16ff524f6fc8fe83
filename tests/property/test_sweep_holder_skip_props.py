"""The sweep skips its Hölder rung where a float says the rung cannot lower g
(``expb_sweep.Sweep.tighten``): the sweep is then the one that computes every rung, the same
samples, bounds and evidence (the skip is float steering; its docstring derives why the
skipped rung would not have been taken)."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from certify.constants import expb_sweep
from certify.constants.exp_bound import enclose_exp_sup
from tests.reference.chain import chain_closed
from tests.reference.profile import examples

Matrix = tuple[tuple[Fraction, ...], ...]


@st.composite
def stable_closed_loops(draw: st.DrawFn) -> Matrix:
    """Hurwitz rational matrices (n = 2..5), triangular with a non-normal upper part, so that
    |e^{Ft}| rises above 1 and the sweep climbs the ladder."""
    n = draw(st.integers(2, 5))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    diag = [-Fraction(int(rng.integers(1, 17)), 8) for _ in range(n)]
    scale = draw(st.sampled_from([1, 4, 12]))
    return tuple(tuple(diag[i] if i == j else
                       (Fraction(int(rng.integers(-8 * scale, 8 * scale + 1)), 8) if j > i
                        else Fraction(0)) for j in range(n)) for i in range(n))


def _evidence(Acl: Matrix, sigma: Fraction) -> str:
    return json.dumps(enclose_exp_sup(Acl, sigma).evidence, sort_keys=True, default=str)


def _both(Acl: Matrix, sigma: Fraction) -> tuple[str, str]:
    from certify.constants.exp_bound import forget_enclosures

    forget_enclosures()
    skipping = _evidence(Acl, sigma)
    with pytest.MonkeyPatch.context() as m:
        m.setattr(expb_sweep, "_holder_loses", lambda s: False)  # every rung computed
        forget_enclosures()
        every = _evidence(Acl, sigma)
    forget_enclosures()
    return skipping, every


@settings(max_examples=examples(15), deadline=None)
@given(stable_closed_loops(), st.sampled_from([Fraction(0), Fraction(1, 16), Fraction(1, 4)]))
def test_holder_skip_leaves_the_sweep_unchanged(Acl: Matrix, sigma: Fraction) -> None:
    skipping, every = _both(Acl, sigma)
    assert skipping == every


def test_holder_skip_on_a_chain(monkeypatch: pytest.MonkeyPatch) -> None:
    """The chain of 2x2 blocks (n = 8) climbs to the spectral rung at most samples: the skip
    is taken there (not a vacuous comparison), and the sweep is the same."""
    real = expb_sweep._holder_loses
    taken: list[bool] = []

    def counted(s: expb_sweep.Sample) -> bool:
        taken.append(real(s))
        return taken[-1]

    monkeypatch.setattr(expb_sweep, "_holder_loses", counted)
    Acl = tuple(tuple(r) for r in chain_closed(8))
    skipping, every = _both(Acl, Fraction(1, 2))
    assert any(taken) and not all(taken)
    assert skipping == every
