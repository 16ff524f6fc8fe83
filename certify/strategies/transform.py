"""Metamorphic transformations of plant documents.

- :func:`transform_doc`: an orthogonal change of state coordinates x' = Q x, i.e. A -> Q A Q^T,
  B -> Q B, K -> K Q^T, X0 -> Q X0 (u0 is the actuator state: unchanged).  Euclidean and induced
  norms are invariant, so every constant of the theorem that does not involve the quantizer is
  invariant, and certify's Delta_P (a worst case over all vectors, a function of n and the step
  only) is too.  The *simulated* quantizer is componentwise, so a trajectory is carried along
  only by a signed permutation (which maps the quantizer's grid onto itself); a general
  rotation changes which grid cell a state falls in.
- :func:`scale_initial`: X0, u0 and mu0 times c > 0.  The uniform quantizer is homogeneous,
  mu q(x/mu) = c (mu/c) q((x/c)/(mu/c)), and the zoom mu(t) and both events scale with mu0, so the
  whole closed loop scales by c.
"""

from __future__ import annotations

import json
from fractions import Fraction
from typing import Any

from certify.strategies import linalg as la
from certify.strategies.docs import Doc, q
from certify.strategies.source import Source

__all__ = ["orthogonal_matrix", "signed_permutation_matrix", "transform_doc", "scale_initial"]


def orthogonal_matrix(src: Source, n: int) -> la.Mat:
    """An exact rational orthogonal matrix: the Cayley transform of a rational skew matrix
    (entries in {-1, -1/2, 0, 1/2, 1}), times a signed permutation."""
    S = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            S[i][j] = Fraction(src.integer(-2, 2), 2)
            S[j][i] = -S[i][j]
    return la.matmul(signed_permutation_matrix(src, n), la.cayley(S))


def signed_permutation_matrix(src: Source, n: int) -> la.Mat:
    perm = list(range(n))
    for i in range(n - 1, 0, -1):
        j = src.integer(0, i)
        perm[i], perm[j] = perm[j], perm[i]
    return la.signed_permutation(perm, [src.choice((1, -1)) for _ in range(n)])


def _fr(x: Any) -> Fraction:
    return Fraction(str(x))


def transform_doc(doc: Doc, Q: la.Mat) -> Doc:
    """The same plant in coordinates x' = Q x (Q orthogonal: ValueError otherwise)."""
    if not la.is_orthogonal(Q):
        raise ValueError("Q must be orthogonal (Q Q^T = I exactly)")
    A = [[_fr(x) for x in row] for row in doc["A"]]
    B = [_fr(x) for x in doc["B"]]
    K = [_fr(x) for x in doc["K"]]
    X0 = [_fr(x) for x in doc["initial"]["X0"]]
    Qt = la.transpose(Q)
    out: Doc = json.loads(json.dumps(doc))
    out["A"] = [[q(x) for x in row] for row in la.matmul(la.matmul(Q, A), Qt)]
    out["B"] = [q(x) for x in la.matvec(Q, B)]
    out["K"] = [q(x) for x in la.vecmat(K, Qt)]
    out["initial"]["X0"] = [q(x) for x in la.matvec(Q, X0)]
    return out


def scale_initial(doc: Doc, c: Fraction) -> Doc:
    """X0, u0 and mu0 multiplied by c > 0 (u0 in any of its three forms)."""
    if c <= 0:
        raise ValueError("c must be > 0")
    out: Doc = json.loads(json.dumps(doc))
    ini = out["initial"]
    ini["X0"] = [q(_fr(x) * c) for x in ini["X0"]]
    u0 = ini["u0"]
    if isinstance(u0, dict):
        ini["u0"] = {"x": u0["x"], "u": [q(_fr(u) * c) for u in u0["u"]]}
    else:
        try:
            ini["u0"] = q(_fr(u0) * c)
        except ValueError:  # an expression in x
            ini["u0"] = f"({q(c)})*({u0})"
    design = out["design"]
    design["mu0"] = q(_fr(design.get("mu0", "1")) * c)
    return out
