"""A campaign runs one process per core: it asks for one BLAS thread per process (OpenBLAS
threads spinning between the tiny matrix calls of two workers cost CPU time for nothing)."""

from __future__ import annotations

from pathlib import Path

import pytest

from certify.cli import campaign_cmd
from certify.cli.campaign_cmd import BLAS_THREADS, one_blas_thread
from certify.cli.main import main


def test_unset_counts_become_one_and_the_users_are_kept() -> None:
    env = {"OMP_NUM_THREADS": "4", "PATH": "/bin"}
    assert one_blas_thread(env, numpy_loaded=False) == ["OPENBLAS_NUM_THREADS",
                                                        "MKL_NUM_THREADS"]
    assert env == {"OMP_NUM_THREADS": "4", "PATH": "/bin", "OPENBLAS_NUM_THREADS": "1",
                   "MKL_NUM_THREADS": "1"}
    assert set(BLAS_THREADS) <= set(env)


def test_nothing_is_set_once_numpy_is_loaded() -> None:
    env: dict[str, str] = {}
    assert one_blas_thread(env, numpy_loaded=True) == [] and env == {}


def test_the_campaign_command_asks_before_it_loads_numpy(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[bool] = []
    monkeypatch.setattr(campaign_cmd, "one_blas_thread",
                        lambda environ, loaded: seen.append(loaded) or [])
    assert main(["campaign", "--cases", "0", "--out", str(tmp_path / "c")]) == 2
    assert len(seen) == 1  # called by run(), before the options are even checked
