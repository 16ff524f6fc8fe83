"""The cheap version look-up gives what importlib.metadata and platform give."""

from __future__ import annotations

import platform
from importlib import metadata

import pytest

from certify.check import library_versions
from certify.versions import distribution_version, python_version


def test_python_version_is_platforms() -> None:
    assert python_version() == platform.python_version()


@pytest.mark.parametrize("name", ["python-flint", "python_flint", "numpy", "mpmath", "scipy",
                                  "sympy", "Jinja2", "pytest"])
def test_distribution_version_is_importlib_metadatas(name: str) -> None:
    assert distribution_version(name) == metadata.version(name)


def test_an_absent_distribution_is_none() -> None:
    assert distribution_version("certify-no-such-distribution") is None


def test_the_certificate_records_the_same_versions() -> None:
    got = dict(library_versions())
    assert got["python"] == platform.python_version()
    for lib in ("python-flint", "mpmath", "numpy", "scipy", "sympy"):
        assert got[lib] == metadata.version(lib)
