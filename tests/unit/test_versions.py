"""The cheap version look-up gives what importlib.metadata and platform give."""

from __future__ import annotations

import platform
from importlib import metadata

import pytest

from certify.versions import NUMERICS, distribution_version, library_versions, python_version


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


def test_the_certificate_and_the_report_name_the_same_versions() -> None:
    """One record of versions: the report's footer is the certificate's "libraries" plus the
    rendering libraries, the same names with the same versions."""
    from certify.certificate.writer import build_certificate
    from certify.check import run_check
    from certify.report.provenance import library_versions as report_versions
    from certify.spec.reader import read_plant

    cert = build_certificate(run_check(read_plant("examples/dc_motor_lqr.json")))
    report = dict(report_versions())
    assert list(cert["libraries"]) == ["python", *NUMERICS]
    assert {k: report[k] for k in cert["libraries"]} == cert["libraries"]
    assert set(report) - set(cert["libraries"]) == {"matplotlib", "jinja2"}
    assert report["matplotlib"] == metadata.version("matplotlib")
