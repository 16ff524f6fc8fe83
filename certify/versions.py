"""Installed versions of Python and of the libraries, read cheaply (recorded in certificates).

``importlib.metadata`` costs ~20 ms to import (email, zipfile, csv parsers) and ``platform``
another ~5 ms, most of a ``certify check --format json`` start-up beyond numpy and flint.  The
same answer comes from the ``*.dist-info`` directories on ``sys.path`` (what
``importlib.metadata``'s default finder reads, first match in path order) and from
``sys.version``; anything not found that way is asked of ``importlib.metadata`` itself.
"""

from __future__ import annotations

import functools
import os
import re
import sys

__all__ = ["python_version", "distribution_version", "library_versions", "NUMERICS",
           "RENDERING", "ABSENT"]

#: The numerics every verdict rests on: what a certificate records (after Python).
NUMERICS = ("python-flint", "mpmath", "numpy", "scipy", "sympy")
#: What a report adds to them: its figures and its templates.
RENDERING = ("matplotlib", "jinja2")
#: The version recorded for a library that is not installed.
ABSENT = "absent"


def python_version() -> str:
    """``platform.python_version()``: the first word of ``sys.version`` (e.g. ``3.11.7``)."""
    return sys.version.split()[0]


def _normalize(name: str) -> str:
    return re.sub(r"[-_.]+", "_", name).lower()


@functools.cache
def _dist_infos() -> dict[str, str]:
    """Normalized distribution name -> its .dist-info directory (the first on sys.path)."""
    found: dict[str, str] = {}
    for entry in sys.path:
        try:
            names = os.listdir(entry or ".")
        except OSError:  # not a directory (a zip file, a missing entry): left to the fallback
            continue
        for fn in names:
            if fn.endswith(".dist-info"):
                key = _normalize(fn[: -len(".dist-info")].partition("-")[0])
                found.setdefault(key, os.path.join(entry or ".", fn))
    return found


def _metadata_version(dist_info: str) -> str | None:
    try:
        with open(os.path.join(dist_info, "METADATA"), encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("Version:"):
                    return line.split(":", 1)[1].strip()
                if not line.strip():  # the headers end at the first blank line
                    break
    except OSError:
        pass
    return None


@functools.cache
def distribution_version(name: str) -> str | None:
    """The installed version of distribution ``name`` (None when it is not installed)."""
    path = _dist_infos().get(_normalize(name))
    version = _metadata_version(path) if path is not None else None
    if version is not None:
        return version
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


@functools.cache
def library_versions(names: tuple[str, ...] = NUMERICS) -> tuple[tuple[str, str], ...]:
    """``("python", version)`` then ``(name, version)`` for each of ``names`` (``ABSENT`` when
    not installed), read once per process: the one record of versions, in the certificate
    (``NUMERICS``) and in a report's footer (``NUMERICS + RENDERING``)."""
    out = [("python", python_version())]
    out.extend((lib, distribution_version(lib) or ABSENT) for lib in names)
    return tuple(out)
