"""The sliding max/min of u and max of |w| over the delay window (block suffix maxima) against
the brute-force maximum over the window at every step, ties and signed zeros included."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from certify.simulate.window import (
    new_suffixes,
    push_w,
    u_max,
    u_min,
    w_max,
    w_start,
    window_push,
    window_start,
)

VALUES = st.sampled_from([0.0, -0.0, 1.0, -1.0, 2.5, -2.5, 1e300, -1e300, 3.0, 0.5])


@given(N=st.integers(1, 9), stream=st.lists(VALUES, min_size=1, max_size=60),
       wstream=st.lists(VALUES, min_size=1, max_size=60))
def test_window_extrema_equal_the_brute_force(N: int, stream: list[float],
                                              wstream: list[float]) -> None:
    L = N + 1
    s = [stream[j % len(stream)] for j in range(3 * L + 5)]  # u of stream index j
    w = [wstream[j % len(wstream)] for j in range(3 * L + 5)]  # w of stream index j
    R = np.array(s[:L])  # the ring: stream j at slot j mod L
    d = new_suffixes(L)
    win = window_start(d, R)
    w_start(d, np.array(w[:L]))
    for k in range(len(s) - N):
        if k > 0:
            R[(k + N) % L] = s[k + N]  # the kernel stores the entering value, then pushes
            win = window_push(R, d.smax, d.smin, win, s[k + N])
            win = push_w(d.wr, d.sw, win, abs(w[k + N]))
        seg = s[k:k + N + 1]
        assert u_max(d.smax, win) == max(seg)
        assert u_min(d.smin, win) == min(seg)
        assert w_max(d.sw, win) == max(abs(v) for v in w[k:k + N + 1])
        assert win.o == k % L
