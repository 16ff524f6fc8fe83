"""The exception tree of certify.

One root, :class:`CertifyError`; each child also subclasses the matching builtin so callers may
catch either.  A failed proof is never an exception: it is a verdict value
(:mod:`certify.numeric.truth`).
"""

from __future__ import annotations

__all__ = ["CertifyError", "SpecError", "OutputError"]


class CertifyError(Exception):
    """Root of every error certify raises on purpose."""


class SpecError(CertifyError, ValueError):
    """A plant file (or a command-line value) is malformed.

    ``pointer`` is the JSON pointer of the offending field (``""`` for the whole document),
    ``value`` a short, printable rendering of the offending value.
    """

    def __init__(self, source: str, pointer: str, value: str, expected: str) -> None:
        self.source = source
        self.pointer = pointer
        self.value = value
        self.expected = expected
        where = pointer if pointer else "(document)"  # "/" would be the key "" (RFC 6901)
        super().__init__(f"{source}: {where} = {value}: {expected}")

    def __reduce__(self) -> tuple[type[SpecError], tuple[str, str, str, str]]:
        # a worker process's SpecError (certify sweep --workers) reaches the parent whole
        return type(self), (self.source, self.pointer, self.value, self.expected)


class OutputError(CertifyError, OSError):
    """Writing a result failed (disk full, permission, ...); earlier outputs are intact."""

