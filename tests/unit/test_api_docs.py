"""docs/api.md and the API's docstrings are doctests: their examples must run as written."""

from __future__ import annotations

import doctest
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_docs_api_md_examples_run(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)  # the examples use paths relative to the repository root
    res = doctest.testfile(str(ROOT / "docs" / "api.md"), module_relative=False,
                           optionflags=FLAGS, verbose=False, report=True)
    assert res.attempted > 10
    assert res.failed == 0


@pytest.mark.parametrize("modname", ["certify.api.plant", "certify.api.check",
                                     "certify.api.simulate"])
def test_api_docstring_examples_run(modname: str, monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib

    monkeypatch.chdir(ROOT)
    mod = importlib.import_module(modname)
    res = doctest.testmod(mod, optionflags=FLAGS, verbose=False, report=True)
    assert res.attempted >= 1 and res.failed == 0, os.fspath(modname)
