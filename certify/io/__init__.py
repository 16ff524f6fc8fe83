"""Input/output safety: the one atomic output mechanism every command uses."""

from certify.io.output import OutputDir, sigterm_as_interrupt

__all__ = ["OutputDir", "sigterm_as_interrupt"]
