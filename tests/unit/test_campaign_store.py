"""The case log: one complete line per row, torn last line repaired, sharding by group."""

from __future__ import annotations

from pathlib import Path

import pytest

from certify.campaign.jobs import shards_for
from certify.campaign.shrink import round_sig
from certify.campaign.store import CaseLog, load_rows, repair, sorted_rows
from certify.errors import OutputError


def test_torn_last_line_is_ignored_then_truncated(tmp_path: Path) -> None:
    p = tmp_path / "cases.jsonl"
    with CaseLog(str(p)) as log:
        log.append({"index": 0, "x": 1})
        log.append({"index": 1, "x": [1, 2]})
    good = p.read_bytes()
    with open(p, "ab") as f:
        f.write(b'{"index": 2, "x"')
    assert [r["index"] for r in load_rows(str(p))] == [0, 1]
    assert [r["index"] for r in repair(str(p))] == [0, 1]
    assert p.read_bytes() == good
    assert repair(str(tmp_path / "absent.jsonl")) == []


def test_reading_and_repairing_share_their_errors(tmp_path: Path) -> None:
    """load_rows and repair read the log alike: none yet is no rows (nothing created), an
    unreadable one is an OutputError naming it."""
    absent = tmp_path / "absent.jsonl"
    assert load_rows(str(absent)) == [] == repair(str(absent)) and not absent.exists()
    (tmp_path / "cases_dir").mkdir()
    for read in (load_rows, repair):
        with pytest.raises(OutputError, match="cannot read .*cases_dir"):
            read(str(tmp_path / "cases_dir"))  # a directory: not a readable file


def test_sorted_rows_keeps_the_first_of_a_duplicate() -> None:
    rows = [{"index": 2, "v": "a"}, {"index": 0}, {"index": 2, "v": "b"}]
    assert sorted_rows(rows) == [{"index": 0}, {"index": 2, "v": "a"}]


def test_shards_never_span_a_group_and_cover_every_index() -> None:
    idx = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 14, 15, 16]
    sh = shards_for(idx, 1, 4)
    assert sorted(i for s in sh for i in s.indices) == idx
    for s in sh:
        assert len(s.indices) <= 4 and len({i // 8 for i in s.indices}) == 1
        assert list(s.indices) == list(range(s.indices[0], s.indices[-1] + 1))


def test_round_sig() -> None:
    from fractions import Fraction

    assert round_sig(Fraction(123456, 1000), 2) == Fraction(120)
    assert round_sig(Fraction(-1, 3), 1) == Fraction(-3, 10)
    assert round_sig(Fraction(0), 3) == 0


def test_a_batch_is_one_write_of_complete_lines(tmp_path: Path) -> None:
    p = tmp_path / "cases.jsonl"
    with CaseLog(str(p)) as log:
        log.extend([{"index": 0}, {"index": 1}])
        log.extend([])
        log.append({"index": 2})
    assert [r["index"] for r in load_rows(str(p))] == [0, 1, 2]
    assert p.read_bytes().count(b"\n") == 3
