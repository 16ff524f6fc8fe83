"""eq. (expABK) in the checker: refutations, proofs, and evidence that must fail."""

from __future__ import annotations

from fractions import Fraction as F  # noqa: N817 - F keeps the 60 matrix literals short

from certify.checker.expbound import ONE, dissipative, expm, lyapunov, proved, refuted

# the paper's A+BK + sigma I with sigma = 1: e^{Gt} = Pi + e^{-t}(I - Pi), sup |e^{Gt}| = sqrt 2
G = [[F(0), F(1)], [F(0), F(-1)]]
PI = [[F(1), F(1)], [F(0), F(0)]]
EV = {"Pi": PI, "pi_norm": F(14142135623730951, 10**16), "P": [[F(1), F(0)], [F(0), F(1)]],
      "c_lo": F(1), "c_hi": F(1)}


def test_refutation_at_t0_and_far_out() -> None:
    assert refuted(G, F(1, 2), F(0), [F(1), F(0)])  # the paper's M_sigma = 0.5 fails at t = 0
    assert not refuted(G, F(1), F(0), [F(1), F(0)])  # |I e1| = 1 is not > 1 ...
    assert refuted(G, F(1), F(0), [F(1), F(0)], strict=False)  # ... but is >= 1
    assert refuted(G, F(14142, 10000), F(20), [F(1), F(1)])
    assert not refuted(G, F(14143, 10000), F(20), [F(1), F(1)])


def test_expm_encloses_the_closed_form() -> None:
    mid, rad = expm(G, F(3))  # integers over 2^K
    # e^{G 3} = [[1, 1 - e^-3], [0, e^-3]]
    e3 = 0.049787068367863944
    assert abs(mid[1][1] / ONE - e3) < 1e-15 and abs(mid[0][1] / ONE - (1 - e3)) < 1e-15
    assert 0 <= rad < ONE // 10**30


def test_proofs() -> None:
    assert proved(G, F(2), {**EV, "segments": [(F(1, 8), 200)]})
    assert proved(G, F(15, 10), {**EV, "segments": [(F(1, 16), 400)]})
    assert proved(G, F(1415, 1000), {**EV, "segments": [(F(1, 64), 2000)]})


def test_false_claims_are_never_proved() -> None:
    for segs in ([(F(1, 64), 4000)], [(F(1, 1024), 3000)], [(F(1, 2), 60)]):
        assert not proved(G, F(1414, 1000), {**EV, "segments": segs})  # below sqrt 2
    assert not proved(G, F(99, 100), {**EV, "segments": [(F(1, 64), 100)]})  # below |I| = 1


def test_bad_evidence_is_refused() -> None:
    segs = [(F(1, 8), 200)]
    assert not proved(G, F(2), {**EV, "segments": segs, "P": [[F(1), F(2)], [F(2), F(1)]]})
    assert not proved(G, F(2), {**EV, "segments": segs, "c_lo": F(2)})  # P - 2I not PSD
    assert not proved(G, F(2), {**EV, "segments": segs, "pi_norm": F(14, 10)})  # < |Pi|
    assert not proved(G, F(2), {**EV, "segments": segs, "Pi": [[F(1), F(0)], [F(0), F(0)]]})
    assert not proved(G, F(2), {**EV, "segments": [(F(4), 10)]})  # remainder too large
    assert not proved(G, F(2), {**EV, "segments": [(F(1, 8), 3)]})  # ends before the tail


def test_dissipative_is_exact() -> None:
    assert dissipative([[F(-1, 2), F(1)], [F(-1), F(-3, 2)]])  # F + F^T = diag(-1, -3)
    assert dissipative([[F(0), F(1)], [F(-1), F(0)]])  # skew-symmetric: F + F^T = 0
    # F + F^T = [[-2, 2], [2, -2]] = -2 (1, -1)^T (1, -1): semidefinite and singular
    assert dissipative([[F(-1), F(1)], [F(1), F(-1)]])
    # one ulp-sized positive part is enough to refuse
    assert not dissipative([[F(1, 10**30), F(0)], [F(0), F(-1)]])
    # F + F^T = [[-1, 2], [2, -3]] has determinant -1: indefinite
    assert not dissipative([[F(-1, 2), F(2)], [F(0), F(-3, 2)]])


def test_lyapunov_is_exact() -> None:
    G = [[F(0), F(1)], [F(-4), F(0)]]  # x'' = -4 x: |e^{Gt}| = 2 at t = pi/4, never above
    P = [[F(4), F(0)], [F(0), F(1)]]  # the energy: G^T P + P G = 0
    assert lyapunov(G, P, F(1), F(4), F(2))  # sqrt(c_hi / c_lo) = 2 <= M = 2
    assert not lyapunov(G, P, F(1), F(4), F(199, 100))  # the bound it proves is 2, not less
    assert not lyapunov(G, P, F(2), F(4), F(2))  # P - 2 I is not PSD
    assert not lyapunov(G, [[F(4), F(1, 10**20)], [F(0), F(1)]], F(1), F(4), F(3))  # not P^T
    assert not lyapunov(G, [[F(1), F(0)], [F(0), F(1)]], F(1), F(1), F(5))  # G^T + G indefinite


def test_long_partition_of_a_non_normal_slow_loop() -> None:
    # G = A + BK + sigma I of the n2_slow_mode plant: eigenvalues -1/40 and -21/40, |e^{Gh}| > 1
    # on every step: the local errors are carried forward by K_up >= sup |e^{Gu}| (no product
    # of step norms); the partition is the generator's, here for M = 27/10
    from certify.constants.exp_bound import enclose_exp_sup
    from certify.constants.expb_checkable import partition_proof
    from certify.constants.expb_spectrum import shifted

    G = [[F(19, 40), F(1)], [F(-1, 2), F(-41, 40)]]
    Gm = tuple(tuple(r) for r in G)
    sup = enclose_exp_sup(Gm, F(0))
    assert sup.tail is not None and sup.horizon is not None
    proof = partition_proof(shifted(Gm, F(0)), sup.tail, F(27, 10))
    assert proof is not None
    segs = list(proof.segments)
    parts = {"Pi": [list(r) for r in proof.Pi], "P": [list(r) for r in proof.P],
             "pi_norm": proof.pi_norm, "c_lo": proof.c_lo, "c_hi": proof.c_hi}
    assert proved(G, F(27, 10), {**parts, "segments": segs})
    assert not proved(G, F(26, 10), {**parts, "segments": segs})  # S = 2.6008...
    # the 2-norm tail kappa |e^{GT}| <= M needs T > 50 for this slow mode; the partition ends
    # far earlier on the P-norm tail test, which only the end of the partition may use: cut
    # one piece off and the proof fails
    assert sum(float(h) * c for h, c in segs) < 50
    cut = segs[:-1] + ([(segs[-1][0], segs[-1][1] - 1)] if segs[-1][1] > 1 else [])
    assert not proved(G, F(27, 10), {**parts, "segments": cut})


def test_long_steps_beyond_one_over_norm_g() -> None:
    # a stiff, non-normal loop (|G| ~ 110, S ~ 2.21 at t ~ 0.12, slow mode -1/10): the generator's
    # steps reach |G h| >> 1 where the transient has died out; with a bound below S the same
    # partition is refused
    from certify.constants.exp_bound import enclose_exp_sup
    from certify.constants.expb_checkable import partition_proof
    from certify.constants.expb_spectrum import shifted

    G = [[F(-50), F(100)], [F(0), F(-1, 10)]]
    Gm = tuple(tuple(r) for r in G)
    sup = enclose_exp_sup(Gm, F(0))
    assert sup.tail is not None and sup.horizon is not None and sup.upper is not None
    M = sup.upper * (1 + F(1, 10**6))
    proof = partition_proof(shifted(Gm, F(0)), sup.tail, M)
    assert proof is not None
    segs = list(proof.segments)
    assert max(h for h, _ in segs) * 100 > 1
    parts = {"Pi": [list(r) for r in proof.Pi], "P": [list(r) for r in proof.P],
             "pi_norm": proof.pi_norm, "c_lo": proof.c_lo, "c_hi": proof.c_hi}
    assert proved(G, M, {**parts, "segments": segs})
    assert not proved(G, sup.lower * (1 - F(1, 10**6)), {**parts, "segments": segs})
    # one long step over the peak is refused (its remainder bound exceeds M)
    assert not proved(G, M, {**parts, "segments": [(F(1), 200)]})


def test_jordan_chain_is_checked_exactly() -> None:
    from certify.checker.expbound import jordan

    J = [[F(0), F(1)], [F(0), F(0)]]  # a Jordan block at 0: e^{Jt} e2 = (t, 1)
    assert jordan(J, None, [F(0), F(1)])
    assert not jordan(J, None, [F(1), F(0)])  # an eigenvector: no growth
    assert not jordan(J, None, [F(0), F(1), F(0)])  # wrong length
    assert not jordan([[F(0), F(1)], [F(-1), F(0)]], None, [F(0), F(1)])  # a rotation
    # companion of (x^2 + 1)^2: the double pair +-i
    C = [[F(0), F(1), F(0), F(0)], [F(0), F(0), F(1), F(0)], [F(0), F(0), F(0), F(1)],
         [F(-1), F(0), F(-2), F(0)]]
    assert jordan(C, F(1), [F(0), F(0), F(0), F(1)])
    assert not jordan(C, F(2), [F(0), F(0), F(0), F(1)])  # x^2 + 2 is not a factor
    assert not jordan(C, F(-1), [F(0), F(0), F(0), F(1)])  # c <= 0 is refused


def test_a_witness_for_a_non_positive_bound_needs_only_a_nonzero_vector() -> None:
    G = [[F(-1), F(0)], [F(0), F(-2)]]
    assert refuted(G, F(0), F(5), [F(1), F(0)])  # e^{Gt} invertible: |e^{Gt} v| > 0
    assert refuted(G, F(-3), F(5), [F(0), F(1)], strict=False)
    assert not refuted(G, F(-3), F(5), [F(0), F(0)])
    assert not refuted(G, F(1), F(5), [F(1), F(0)])  # |e^{-5}| < 1
