"""The reproducibility footer: versions, precision, SHA-256 sums, the command line."""

from __future__ import annotations

from dataclasses import dataclass

from certify.versions import distribution_version, python_version

__all__ = ["Provenance", "LIBRARIES", "library_versions"]

#: Libraries whose versions a report records (in this order).
LIBRARIES = ("python-flint", "numpy", "scipy", "mpmath", "sympy", "matplotlib", "jinja2")


@dataclass(frozen=True)
class Provenance:
    certify_version: str
    libraries: tuple[tuple[str, str], ...]  # (name, version), Python first
    precision_bits: int  # the precision at which every decision was taken
    report_bits: int  # the precision of the reported enclosures
    plant_sha256: str
    certificate_sha256: str
    command: str  # the command line, shell-quoted (user text: escaped by the renderer)


def library_versions() -> tuple[tuple[str, str], ...]:
    out = [("Python", python_version())]
    for name in LIBRARIES:
        out.append((name, distribution_version(name) or "not installed"))
    return tuple(out)
