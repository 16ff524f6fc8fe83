"""The evidence a check produces for the independent checker, typed and exact.

Each record is produced once, by the step of :func:`certify.check.run_check` that decides the
claim it supports, in the form :mod:`certify.checker` re-checks (proofs/certificate-format.md,
"hints").  The certificate writer only formats these records; it never computes one.  A step
whose evidence the checker could not re-check does not decide its claim "true".
"""

from __future__ import annotations

from fractions import Fraction

from certify.record import Record

__all__ = [
    "QVector",
    "QMatrix",
    "NormEvidence",
    "DissipativeProof",
    "PartitionProof",
    "LyapunovProof",
    "Witness",
    "JordanChain",
    "ExpUpper",
    "ExpLower",
    "ExpBoundEvidence",
    "U0SupEvidence",
    "CheckEvidence",
]

QVector = tuple[Fraction, ...]
QMatrix = tuple[tuple[Fraction, ...], ...]


class NormEvidence(Record):
    """|M|_2 <= upper (upper^2 I - M^T M is PSD, exactly) and |M v| / |v| <= |M|_2."""

    upper: Fraction
    vector: QVector


class DissipativeProof(Record):
    """-(G + G^T) is PSD exactly: |e^{Gt}| <= 1 for t >= 0 (S = 1, attained at t = 0)."""


class PartitionProof(Record):
    """Spectral projector + Lyapunov tail + a time partition for the checker's chord test."""

    Pi: QMatrix
    pi_norm: Fraction
    P: QMatrix
    c_lo: Fraction
    c_hi: Fraction
    segments: tuple[tuple[Fraction, int], ...]  # (h, count): count pieces of length h


class LyapunovProof(Record):
    """One P for all t: G^T P + P G <= 0, c_lo I <= P <= c_hi I, so S <= sqrt(c_hi / c_lo)."""

    P: QMatrix
    c_lo: Fraction
    c_hi: Fraction


class Witness(Record):
    """|e^{Gt} v| >= value |v| (checked with the checker's own enclosure of e^{Gt})."""

    t: Fraction
    v: QVector
    value: Fraction


class JordanChain(Record):
    """p(G)^2 v = 0 and p(G) v != 0 with p(x) = x^2 + c (c > 0) or p(x) = x (c None).

    The roots of p are simple and on the imaginary axis, and v has a Jordan chain of length 2
    there, so |e^{Gt} v| grows without bound: S = inf and eq. (expABK) fails for every M_sigma.
    """

    c: Fraction | None
    v: QVector


ExpUpper = DissipativeProof | PartitionProof | LyapunovProof
ExpLower = Witness | JordanChain


class ExpBoundEvidence(Record):
    """Evidence for eq. (expABK) with G = A + BK + sigma I and S = sup_t |e^{Gt}|.

    ``upper`` proves S <= ``bound``; ``lower`` shows S >= its value (or S = inf).
    """

    upper: ExpUpper | None = None
    bound: Fraction | None = None
    lower: ExpLower | None = None

    def margin(self, M_sigma: Fraction) -> tuple[Fraction, Fraction] | None:
        """[M_sigma - bound, M_sigma - value]: the enclosure of M_sigma - S this evidence proves."""
        if self.bound is None or not isinstance(self.lower, Witness):
            return None
        return M_sigma - self.bound, M_sigma - self.lower.value


class U0SupEvidence(Record):
    """The pieces [breaks] and the point ``at`` behind the enclosure of sup_{[0, D]} |u0|."""

    breaks: QVector
    at: Fraction


class CheckEvidence(Record):
    norm_A: NormEvidence
    norm_Acl: NormEvidence
    exp_bound: ExpBoundEvidence
    u0_sup: U0SupEvidence | None = None
