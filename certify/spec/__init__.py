"""Plant files: the exact, validated input of every command."""

from certify.spec.plant import Plant
from certify.spec.reader import read_plant

__all__ = ["Plant", "read_plant"]
