"""The public API of certify is pinned: its names, what each one is, and that it stays light."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

import certify

ROOT = Path(__file__).resolve().parents[2]


def test_public_names_are_pinned() -> None:
    assert certify.__all__ == [
        "CertifyError", "CheckResult", "OutputError", "Plant", "SpecError", "Truth", "Verdict",
        "__version__", "check", "read_plant", "run_check", "simulate",
    ]
    assert issubclass(certify.SpecError, certify.CertifyError)
    assert issubclass(certify.SpecError, ValueError)
    assert inspect.isclass(certify.Plant) and hasattr(certify.Plant, "from_statespace")


def test_check_and_simulate_are_the_functions_despite_submodules() -> None:
    import certify.check as _submodule  # noqa: F401 - importing must not replace the function
    from certify.check import run_check

    assert inspect.isfunction(certify.check) and certify.check.__module__ == "certify.api.check"
    assert inspect.isfunction(certify.simulate)
    assert certify.run_check is run_check


def test_each_public_name_is_the_library_object() -> None:
    from certify import errors, result
    from certify.api import plant
    from certify.check import run_check
    from certify.numeric import truth
    from certify.spec import reader

    assert certify.run_check is run_check
    assert certify.read_plant is reader.read_plant
    assert certify.Plant is plant.Plant
    assert certify.CheckResult is result.CheckResult
    assert certify.Verdict is result.Verdict
    assert certify.Truth is truth.Truth
    assert (certify.CertifyError, certify.SpecError, certify.OutputError) == (
        errors.CertifyError, errors.SpecError, errors.OutputError)
    # one exception root; each child is also the matching builtin
    assert issubclass(certify.SpecError, certify.CertifyError)
    assert issubclass(certify.SpecError, ValueError)
    assert issubclass(certify.OutputError, OSError)


def test_version_is_the_package_version() -> None:
    m = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M)
    assert m is not None and certify.__version__ == m[1]


def test_unknown_names_are_attribute_errors() -> None:
    with pytest.raises(AttributeError, match="no attribute 'law_by_name'"):
        certify.law_by_name  # noqa: B018 - the lookup itself is the test
    from certify import laws

    assert not hasattr(laws, "law_by_name")  # the CLI's names come from LAWS


def test_truth_cannot_be_used_as_a_bool() -> None:
    for t in certify.Truth:
        with pytest.raises(TypeError, match="three-valued"):
            bool(t)
    assert not hasattr(certify.Truth.UNKNOWN, "negate")  # UNKNOWN never turns into FALSE


def test_laws_registry_names_every_kernel_law_once() -> None:
    from certify.laws import LAWS, Law

    assert sorted(info.law for info in LAWS) == sorted(Law)
    assert len({info.cli_name for info in LAWS}) == len(LAWS)


def test_run_check_is_reachable_from_the_root() -> None:
    r = certify.run_check(certify.read_plant(str(ROOT / "examples/paper_theorem1_holds.json")))
    assert r.verdict is certify.Verdict.CERTIFIED
