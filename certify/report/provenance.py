"""The reproducibility footer: versions, precision, SHA-256 sums, the command line."""

from __future__ import annotations

from dataclasses import dataclass

from certify import versions

__all__ = ["Provenance", "LIBRARIES", "library_versions"]

#: Libraries whose versions a report records (in this order): the certificate's, then the
#: report's own.
LIBRARIES = versions.NUMERICS + versions.RENDERING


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
    """The report footer's versions: the same record as the certificate's
    (:func:`certify.versions.library_versions`), plus the rendering libraries."""
    return versions.library_versions(LIBRARIES)
