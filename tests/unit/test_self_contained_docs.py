"""The repository documents itself: no pointer to files a clone does not have.

Code, docs, proofs and the README cite the repository's own documents (docs/, proofs/), never a
design file outside it nor a tracker's issue numbers; and every docs/ or proofs/ file they cite
exists.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCANNED = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
           *sorted((ROOT / "proofs").glob("*.md")), *sorted((ROOT / "certify").rglob("*.py"))]
#: outside the repository: the design notes, the style notes, a sibling "shared" directory, and
#: issue numbers of a tracker the repository does not ship
FORBIDDEN = re.compile(r"DESIGN\.md|STYLE\.md|\.\./shared|shared/|\bissues? #?\d+", re.I)
CITED = re.compile(r"\b((?:docs|proofs)/[\w.-]+\.(?:md|py|json))")


def _rel(p: Path) -> str:
    return str(p.relative_to(ROOT))


@pytest.mark.parametrize("path", SCANNED, ids=_rel)
def test_no_reference_outside_the_repository(path: Path) -> None:
    bad = [f"{_rel(path)}:{i}: {line.strip()}" for i, line in
           enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if FORBIDDEN.search(line)]
    assert not bad, "\n".join(bad)


def test_cited_repository_documents_exist() -> None:
    cited = {m for p in SCANNED for m in CITED.findall(p.read_text(encoding="utf-8"))}
    assert "docs/plant-format.md" in cited and "docs/conventions.md" in cited
    missing = sorted(c for c in cited if not (ROOT / c).exists())
    assert not missing, missing


def test_the_scan_would_catch_a_stray_reference() -> None:
    for text in ("see ../shared/DESIGN.md", "as in issue 14", "(Issue #3)", "STYLE.md habit 4"):
        assert FORBIDDEN.search(text), text
    assert not FORBIDDEN.search("the issues this project decided")
