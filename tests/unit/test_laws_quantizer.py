"""The float quantizer of eq. quantizer_simus and the zoom schedule of eq. switching_parameter."""

from __future__ import annotations

import math

from certify.laws.quantizer import estimate_q, estimate_q_mu
from certify.laws.zoom import estimate_zoom_in_index, estimate_zoom_out_index, zoom_out_mu


def test_saturation_and_rounding() -> None:
    assert estimate_q(5.0, 2.0, 0.02, False, 0.0) == 2.0
    assert estimate_q(-5.0, 2.0, 0.02, False, 0.0) == -2.0
    assert math.isclose(estimate_q(0.033, 2.0, 0.02, False, 0.0), 0.04)
    assert estimate_q(0.009, 2.0, 0.02, False, 0.0) == 0.0
    assert estimate_q(-0.009, 2.0, 0.02, False, 0.0) == 0.0


def test_floor_conventions_differ_at_ties() -> None:
    # h/step + 1/2 an integer: usual floor rounds up, the paper's strict floor rounds down
    assert estimate_q(0.5, 2.0, 1.0, False, 0.0) == 1.0
    assert estimate_q(0.5, 2.0, 1.0, True, 0.0) == 0.0
    assert estimate_q(-0.5, 2.0, 1.0, False, 0.0) == 0.0
    assert estimate_q(-0.5, 2.0, 1.0, True, 0.0) == -1.0


def test_layer_is_continuous_ramp() -> None:
    L = 0.2
    # ramp centred on the threshold 0.5 from 0 to 1
    assert estimate_q(0.5 - 0.1 - 1e-12, 2.0, 1.0, False, L) == 0.0
    assert math.isclose(estimate_q(0.5, 2.0, 1.0, False, L), 0.5)
    assert math.isclose(estimate_q(0.55, 2.0, 1.0, False, L), 0.75)
    assert estimate_q(0.61, 2.0, 1.0, False, L) == 1.0
    # q = 0 on |h| <= (step - L)/2, as certify.quantizers.pair states for P3
    assert estimate_q(0.4 - 1e-9, 2.0, 1.0, False, L) == 0.0  # float edge: rounding at 0.4


def test_dynamic_quantizer_scales() -> None:
    assert math.isclose(estimate_q_mu(10.0, 100.0, 2.0, 0.02, False, 0.0), 10.0)
    assert estimate_q_mu(10.0, 0.1, 2.0, 0.02, False, 0.0) == 0.2  # saturates at M mu


def test_zoom_indices() -> None:
    assert estimate_zoom_out_index(0.0, 0.5) == 1
    assert estimate_zoom_out_index(0.5, 0.5) == 2  # the later closed interval at t = j tau
    assert estimate_zoom_out_index(0.49, 0.5) == 1
    assert estimate_zoom_in_index(0.01, 0.0, 2.0) == 1
    assert estimate_zoom_in_index(2.0, 0.0, 2.0) == 1  # (t0, t0 + T] is closed on the right
    assert estimate_zoom_in_index(2.01, 0.0, 2.0) == 2
    assert math.isclose(zoom_out_mu(2, 2.0, 1.5, 0.5, 1.0), 2.0 * math.exp(3.0))
