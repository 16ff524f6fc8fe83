"""Properties of ``run_check``: soundness against float refutation, coordinate invariance,
and independence from how a number is written."""

from __future__ import annotations

import json
from fractions import Fraction

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from certify.check import run_check
from certify.result import Verdict
from certify.spec.reader import parse_plant_bytes
from tests.reference.profile import examples

small = st.fractions(min_value=-2, max_value=2, max_denominator=4)
pos = st.fractions(min_value=Fraction(1, 5), max_value=3, max_denominator=5)


def _doc(A, B, K, D, mode, Delta, design, X0, u0):
    return {
        "format": "certify/plant@1", "name": "generated",
        "A": [[str(x) for x in r] for r in A], "B": [str(x) for x in B],
        "K": [str(x) for x in K], "D": str(D),
        "quantizer": {"mode": mode, "type": "uniform", "M": "2", "Delta": str(Delta)},
        "design": {k: (str(v) if isinstance(v, Fraction) else v) for k, v in design.items()},
        "initial": {"X0": [str(x) for x in X0], "u0": str(u0)},
    }


@st.composite
def stable_plants(draw, explicit: bool):
    """Stabilizing designs built directly: A in companion form from chosen poles' polynomial
    shifted, K placing the closed-loop poles at chosen negative rationals (no filtering)."""
    n = draw(st.integers(1, 3))
    poles = sorted({-draw(st.fractions(min_value=Fraction(1, 2), max_value=3,
                                       max_denominator=2)) for _ in range(n)})
    n = len(poles)
    # open-loop companion matrix with arbitrary last row; B = e_n; K = desired - open
    open_row = [draw(small) for _ in range(n)]
    desired = np.poly([float(p) for p in poles])  # exact for these small rationals? use Fractions:
    coeffs = [Fraction(1)]
    for p in poles:  # multiply by (s - p)
        coeffs = [a - p * b for a, b in zip(coeffs + [Fraction(0)], [Fraction(0)] + coeffs)]
    del desired
    A = [[Fraction(1) if j == i + 1 else Fraction(0) for j in range(n)] for i in range(n - 1)]
    A.append(open_row)
    B = [Fraction(0)] * (n - 1) + [Fraction(1)]
    # closed-loop last row = -coeffs[n], ..., -coeffs[1]
    target = [-coeffs[n - j] for j in range(n)]
    K = [target[j] - open_row[j] for j in range(n)]
    D = draw(st.fractions(min_value=Fraction(1, 10), max_value=1, max_denominator=10))
    mode = draw(st.sampled_from(["state", "input"]))
    Delta = Fraction(1, 10 ** draw(st.integers(2, 14)))
    decay = -max(poles)
    if explicit:
        design = {"lambda": draw(pos) * 100, "sigma": decay / 2, "M_sigma": "auto",
                  "epsilon": draw(pos) / 2, "nu": draw(pos) / 2, "mu0": Fraction(1),
                  "tau": Fraction(1)}
    else:
        design = {"lambda": "auto", "sigma": "auto", "M_sigma": "auto", "epsilon": "auto",
                  "nu": "auto", "mu0": Fraction(1), "tau": Fraction(1)}
    X0 = [draw(small) for _ in range(n)]
    return _doc(A, B, K, D, mode, Delta, design, X0, draw(small))


def _float_refutes(doc) -> bool:
    """A float computation of the small-gain and Omega conditions with a wide margin (x2)."""
    r = run_check(parse_plant_bytes(json.dumps(doc).encode(), "f.json"))
    p = r.params
    A = np.array([[float(Fraction(x)) for x in row] for row in doc["A"]])
    B = np.array([float(Fraction(x)) for x in doc["B"]])
    K = np.array([float(Fraction(x)) for x in doc["K"]])
    D, lam, sig, Ms = (float(p[k]) for k in ("D", "lambda", "sigma", "M_sigma"))
    eps, nu = float(p["epsilon"]), float(p["nu"])
    nB = np.linalg.norm(B)
    sg = np.exp(D) / (1 + lam) * (Ms / sig * nB + 1)
    phi = (1 + eps) / (1 + lam) * np.exp(D * (nu + 1))
    sg2 = phi * (Ms / sig * nB * (1 + eps) + 1)
    nA, nK = np.linalg.norm(A, 2), np.linalg.norm(K)
    nAcl = np.linalg.norm(A + np.outer(B, K), 2)
    M1 = nK * np.exp(nA * D) * max(1, D * nB) + 1
    M2 = 1 / (nK * np.exp(nAcl * D) * max(1, D * nB) + 1)
    M3 = nK * np.exp(nA * D) * (1 + nB * D)
    refuted = sg > 2 or phi > 2 or sg2 > 2
    if not refuted and phi < 1 and sg2 < 1:
        vp = (1 + eps) * phi / (1 - phi) * Ms / sig * nB
        a = 1 / ((1 - phi) * (1 - vp))
        M0 = (max(a * np.exp(D), a * phi * Ms)
              + max(Ms / (1 - vp), (1 + eps) * a * np.exp(D) * Ms / sig * nB))
        n = len(B)
        step = float(Fraction(doc["quantizer"]["Delta"]))
        dP = step / 2 * ((np.sqrt(n) + 1) if doc["quantizer"]["mode"] == "state" else 1)
        Om = (1 + lam) * (1 + M0) ** 2 * dP * M3 / (M2 * 2)
        refuted = Om > 2
        del M1
    return refuted and r.verdict is Verdict.CERTIFIED


@settings(max_examples=examples(15), suppress_health_check=[HealthCheck.too_slow])
@given(stable_plants(explicit=True))
def test_float_refuted_never_certified(doc) -> None:
    assert not _float_refutes(doc)


def _signed_permutation(doc, perm, signs):
    n = len(perm)
    Q = [[Fraction(signs[i]) if perm[i] == j else Fraction(0) for j in range(n)] for i in range(n)]
    A = [[Fraction(x) for x in r] for r in doc["A"]]
    B = [Fraction(x) for x in doc["B"]]
    K = [Fraction(x) for x in doc["K"]]
    X0 = [Fraction(x) for x in doc["initial"]["X0"]]
    QA = [[sum(Q[i][k] * A[k][j] for k in range(n)) for j in range(n)] for i in range(n)]
    QAQt = [[sum(QA[i][k] * Q[j][k] for k in range(n)) for j in range(n)] for i in range(n)]
    QB = [sum(Q[i][k] * B[k] for k in range(n)) for i in range(n)]
    KQt = [sum(K[k] * Q[j][k] for k in range(n)) for j in range(n)]
    QX0 = [sum(Q[i][k] * X0[k] for k in range(n)) for i in range(n)]
    out = json.loads(json.dumps(doc))
    out["A"] = [[str(x) for x in r] for r in QAQt]
    out["B"] = [str(x) for x in QB]
    out["K"] = [str(x) for x in KQt]
    out["initial"]["X0"] = [str(x) for x in QX0]
    return out


@settings(max_examples=examples(10), suppress_health_check=[HealthCheck.too_slow])
@given(stable_plants(explicit=True), st.randoms(use_true_random=False))
def test_signed_permutation_changes_nothing(doc, rnd) -> None:
    n = len(doc["B"])
    perm = list(range(n))
    rnd.shuffle(perm)
    signs = [rnd.choice([-1, 1]) for _ in range(n)]
    first = run_check(parse_plant_bytes(json.dumps(doc).encode(), "a0.json"))
    # the same exact M_sigma for both (an auto M_sigma is a rounded certified upper bound, whose
    # last digits may depend on the floating-point path)
    doc = json.loads(json.dumps(doc))
    ms = first.params["M_sigma"]
    doc["design"]["M_sigma"] = f"{ms.numerator}/{ms.denominator}"
    r1 = run_check(parse_plant_bytes(json.dumps(doc).encode(), "a.json"))
    r2 = run_check(parse_plant_bytes(json.dumps(_signed_permutation(doc, perm, signs)).encode(),
                                     "b.json"))
    assert r1.verdict is r2.verdict
    assert [c.verdict for c in r1.checks] == [c.verdict for c in r2.checks]
    for name, c1 in r1.constants.items():
        c2 = r2.constants[name]
        assert c1.meaningful == c2.meaningful, name
        if c1.meaningful:
            # same exact inputs up to an orthogonal change of basis: the enclosures must overlap
            assert c1.lower <= c2.upper and c2.lower <= c1.upper, (name, c1, c2)


@settings(max_examples=examples(5), suppress_health_check=[HealthCheck.too_slow])
@given(stable_plants(explicit=False))
def test_number_spelling_irrelevant(doc) -> None:
    """"0.5", "1/2" and "5e-1" give identical results."""
    results = []
    for spelling in ("0.5", "1/2", "5e-1"):
        d = json.loads(json.dumps(doc))
        d["design"]["mu0"] = spelling
        results.append(run_check(parse_plant_bytes(json.dumps(d).encode(), "s.json")))
    base = results[0]
    from certify.certificate.writer import build_certificate

    def cert(r):
        c = build_certificate(r)
        c.pop("plant")  # the plant exactly as written (and its hash) differs by construction
        return json.dumps(c, sort_keys=True)

    for r in results[1:]:
        assert cert(r) == cert(base)
        assert r.params == base.params
        assert r.constants == base.constants
        assert r.checks == base.checks
        assert r.verdict is base.verdict
