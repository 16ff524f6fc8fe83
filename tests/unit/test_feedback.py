"""Feedback on long work: a status line on a terminal, nothing on a pipe."""

from __future__ import annotations

import io

import pytest

from certify.cli import feedback


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_status_is_silent_on_a_pipe(monkeypatch: pytest.MonkeyPatch) -> None:
    err = io.StringIO()
    monkeypatch.setattr(feedback.sys, "stderr", err)
    with feedback.status("certify verify: checking"):
        pass
    assert err.getvalue() == ""
    assert list(feedback.bar([1, 2], "x")) == [1, 2]


def test_status_on_a_terminal_says_what_and_how_long(monkeypatch: pytest.MonkeyPatch) -> None:
    err = _Tty()
    monkeypatch.setattr(feedback.sys, "stderr", err)
    with feedback.status("certify verify: checking"):
        pass
    text = err.getvalue()
    assert text.startswith("certify verify: checking ...") and " done (" in text
    assert text.endswith(" s)\n")


def test_status_is_closed_even_on_an_exception(monkeypatch: pytest.MonkeyPatch) -> None:
    err = _Tty()
    monkeypatch.setattr(feedback.sys, "stderr", err)
    with pytest.raises(RuntimeError), feedback.status("work"):
        raise RuntimeError("boom")
    assert err.getvalue().endswith("\n")
