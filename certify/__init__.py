"""certify: rigorous certificates for switched predictor feedback under quantization.

Implements the hypotheses and constants of Theorems 1 and 2 of Koudohode & Bekiaris-Liberis,
*Simultaneous compensation of input delay and state/input quantization for linear systems via
switched predictor feedback*.
"""

from certify.errors import CertifyError, OutputError, SpecError
from certify.numeric.truth import Truth
from certify.spec.plant import Plant
from certify.spec.reader import read_plant

__version__ = "0.1.0"

__all__ = ["CertifyError", "OutputError", "Plant", "SpecError", "Truth", "__version__", "read_plant"]
