"""Control laws of the paper, one module each, as float kernels for the simulator.

- :mod:`certify.laws.unquantized`: nominal predictor feedback, eq. nominalU.
- :mod:`certify.laws.fixed`: the quantized predictor law with a fixed zoom mu (Figs. 3 and 4).
- :mod:`certify.laws.switched_state`: Theorem 1, eqs. control_quantizer, predictor_quantizer,
  switching_parameter, event first_time_t0.
- :mod:`certify.laws.switched_input`: Theorem 2, eqs. control_quantizerinput,
  switching_parameterinput, event bound_in_time_t0input.
- :mod:`certify.laws.zoom`: the zoom schedule shared by both switched laws.
- :mod:`certify.laws.quantizer`: the float uniform quantizer of eq. quantizer_simus.

Everything here is an *estimate* (IEEE doubles): it simulates, it never proves.
"""

from __future__ import annotations

from certify.laws.registry import LAWS, Law, LawInfo

__all__ = ["LAWS", "Law", "LawInfo"]
