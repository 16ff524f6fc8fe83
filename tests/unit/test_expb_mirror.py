"""The flint mirror of the checker's eq. (expABK) test: its own PSD certificates are exercised
(not only the elimination it falls back to), and tampered generator evidence is rejected by the
mirror and by the checker alike."""

from __future__ import annotations

import random
from fractions import Fraction as F  # noqa: N817 - as in the checker's tests

import numpy as np
import pytest

from certify.checker import exact
from certify.checker import expbound as checker
from certify.constants import expb_mirror as mirror
from tests.reference.chain import chain_closed


def _no_elimination(m: list[list[int]]) -> bool:
    raise AssertionError("the exact elimination was not expected here")


def test_certificates_decide_without_the_elimination(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(mirror, "is_psd_int", _no_elimination)
    n = 32
    rng = random.Random(3)
    b = [[rng.randint(-(2**40), 2**40) for _ in range(n)] for _ in range(n)]
    m = [[sum(b[i][r] * b[j][r] for r in range(n)) + (i == j) for j in range(n)]
         for i in range(n)]
    assert mirror.psd_int(m)  # B B^T + I: positive definite, proved by the congruence
    m[5][5] -= sum(b[5][r] ** 2 for r in range(n)) + 2  # a negative direction near e_5
    assert not mirror.psd_int(m)  # refuted by an exact v^T m v < 0


def test_float_cholesky_accepting_a_non_psd_matrix_changes_nothing() -> None:
    # B B^T - I with B of rank 4 < 5 and entries ~2^70: the -1 is below binary64's resolution,
    # so a float Cholesky often succeeds; the exact congruence test must still refuse
    rng = random.Random(1)
    fooled = 0
    for _ in range(40):
        b = [[rng.randint(-(2**70), 2**70) for _ in range(4)] for _ in range(5)]
        m = [[sum(b[i][r] * b[j][r] for r in range(4)) - (i == j) for j in range(5)]
             for i in range(5)]
        assert exact.is_psd_int(m) is False
        assert mirror.psd_int(m) is False
        try:
            np.linalg.cholesky(np.array([[float(x) for x in r] for r in m]))
            fooled += 1
        except np.linalg.LinAlgError:
            pass
    assert fooled > 0  # the case above was really exercised


def _evidence(G: list[list[F]], M: F) -> dict[str, object]:
    from certify.constants.exp_bound import enclose_exp_sup
    from certify.constants.expb_checkable import partition_proof
    from certify.constants.expb_spectrum import shifted

    Gm = tuple(tuple(r) for r in G)
    sup = enclose_exp_sup(Gm, F(0))
    assert sup.tail is not None and sup.horizon is not None
    proof = partition_proof(shifted(Gm, F(0)), sup.tail, M)
    assert proof is not None
    return {"Pi": [list(r) for r in proof.Pi], "P": [list(r) for r in proof.P],
            "pi_norm": proof.pi_norm, "c_lo": proof.c_lo, "c_hi": proof.c_hi,
            "segments": list(proof.segments)}


def test_tampered_generator_evidence_is_rejected_by_both_paths() -> None:
    # the slow non-normal loop of the n2_slow_mode plant, S = 2.6008...: the generator's
    # evidence for M = 27/10 passes both; each tampering fails both
    G = [[F(19, 40), F(1)], [F(-1, 2), F(-41, 40)]]
    M = F(27, 10)
    ev = _evidence(G, M)
    assert mirror.proved(G, M, ev) and checker.proved(G, M, ev)
    segs = ev["segments"]
    assert isinstance(segs, list)
    P = ev["P"]
    assert isinstance(P, list)
    bad_p = [list(r) for r in P]
    bad_p[0][1] = bad_p[1][0] = bad_p[0][1] + F(1, 10)  # no longer a Lyapunov matrix of G
    h, c = segs[-1]
    tampered = {
        "one piece short": {**ev, "segments": segs[:-1] + ([(h, c - 1)] if c > 1 else [])},
        "coarser steps": {**ev, "segments": [(hh * 4, cc // 4) for hh, cc in segs]},
        "P": {**ev, "P": bad_p},
        "c_lo": {**ev, "c_lo": ev["c_lo"] * 2},  # type: ignore[operator]
    }
    for name, bad in tampered.items():
        assert not checker.proved(G, M, bad), name
        assert not mirror.proved(G, M, bad), name
    # a bound below S with the untouched evidence
    assert not checker.proved(G, F(26, 10), ev) and not mirror.proved(G, F(26, 10), ev)


def test_one_runs_memo_tests_the_same_evidence_once(monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib

    from certify.constants.exp_bound import enclose_exp_sup
    from certify.constants.expb_checkable import partition_proof
    from certify.constants.expb_spectrum import shifted

    checkable = importlib.import_module("certify.constants.expb_checkable")
    calls: list[F] = []
    real = mirror.proved

    def counted(G: list[list[F]], M: F, ev: dict[str, object]) -> bool:
        calls.append(M)
        return real(G, M, ev)

    monkeypatch.setattr(checkable.checker_test, "proved", counted)
    Gm = ((F(19, 40), F(1)), (F(-1, 2), F(-41, 40)))
    sup = enclose_exp_sup(Gm, F(0))
    assert sup.tail is not None and sup.horizon is not None
    F0 = shifted(Gm, F(0))
    first = partition_proof(F0, sup.tail, F(27, 10), memo=sup.memo)
    n = len(calls)
    again = partition_proof(F0, sup.tail, F(27, 10), memo=sup.memo)
    assert first is not None and again == first and n >= 1 and len(calls) == n
    # without the memo (another run) the checker's test runs again
    partition_proof(F0, sup.tail, F(27, 10))
    assert len(calls) > n


def test_the_bench_chain_at_n_8_gets_the_same_answers() -> None:
    # the 2x2 non-normal blocks of bench/check.py's chain_plant, n = 8, closed loop, sigma = 1/2:
    # the generator's evidence for M just above the enclosure of S and for M below S
    A = chain_closed(8)
    from certify.constants.exp_bound import enclose_exp_sup

    sup = enclose_exp_sup(tuple(tuple(r) for r in A), F(1, 2))
    assert sup.upper is not None
    M = sup.upper * (1 + F(1, 10**6))
    G = [[x + (F(1, 2) if i == j else 0) for j, x in enumerate(r)] for i, r in enumerate(A)]
    ev = _evidence(G, M)
    assert mirror.proved(G, M, ev) and checker.proved(G, M, ev)
    low = sup.lower * (1 - F(1, 10**6))
    assert not mirror.proved(G, low, ev) and not checker.proved(G, low, ev)
