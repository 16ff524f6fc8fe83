"""Plant files: the exact, validated input of every command."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from certify.spec.plant import Plant
    from certify.spec.reader import read_plant

__all__ = ["Plant", "read_plant"]


def __getattr__(name: str) -> Any:
    """Lazy: ``certify.spec.limits`` is importable without the reader's numpy and flint."""
    if name == "Plant":
        from certify.spec.plant import Plant

        return Plant
    if name == "read_plant":
        from certify.spec.reader import read_plant

        return read_plant
    raise AttributeError(f"module 'certify.spec' has no attribute {name!r}")
