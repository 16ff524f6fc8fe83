"""Exact linear algebra of the checker: LDL^T, Routh-Hurwitz, stabilizability."""

from __future__ import annotations

import random
from fractions import Fraction

import numpy as np

from certify.checker.exact import charpoly, hurwitz_poly, is_psd, stabilizable


def _q(m: list[list[int]]) -> list[list[Fraction]]:
    return [[Fraction(x) for x in r] for r in m]


def test_psd_decisions() -> None:
    assert is_psd(_q([[1, 1], [1, 1]]))  # singular PSD
    assert is_psd(_q([[0, 0], [0, 1]]))
    assert not is_psd(_q([[1, 2], [2, 1]]))  # indefinite
    assert not is_psd(_q([[0, 1], [1, 0]]))  # zero pivot with a non-zero row
    assert not is_psd(_q([[1, 0], [1, 1]]))  # not symmetric
    assert not is_psd(_q([[-1]]))


def test_psd_agrees_with_eigenvalues_on_random_matrices() -> None:
    rng = random.Random(4)
    for _ in range(300):
        n = rng.randint(1, 4)
        b = [[rng.randint(-3, 3) for _ in range(n)] for _ in range(n)]
        s = (np.array(b) @ np.array(b).T - rng.randint(0, 3) * np.eye(n, dtype=int)).tolist()
        w = np.linalg.eigvalsh(np.array(s, float))
        if abs(w).min() > 1e-9:  # away from the boundary, floats decide reliably
            assert is_psd(_q(s)) == bool(w.min() > 0)


def test_routh_hurwitz_agrees_with_eigenvalues() -> None:
    rng = random.Random(7)
    for _ in range(400):
        n = rng.randint(1, 5)
        a = [[rng.randint(-3, 3) for _ in range(n)] for _ in range(n)]
        top = float(np.linalg.eigvals(np.array(a, float)).real.max())
        if abs(top) > 1e-6:
            assert hurwitz_poly(charpoly(_q(a))) == (top < 0)


def test_stabilizable() -> None:
    assert stabilizable(_q([[-1, 1], [0, 1]]), [Fraction(0), Fraction(1)])  # the paper's
    # unstable and uncontrollable
    assert not stabilizable(_q([[1, 0], [0, -1]]), [Fraction(0), Fraction(1)])
    # the uncontrollable part is stable
    assert stabilizable(_q([[-1, 0], [0, 1]]), [Fraction(0), Fraction(1)])
    assert not stabilizable(_q([[0, 0], [0, -1]]), [Fraction(0), Fraction(1)])  # 0 is not stable
