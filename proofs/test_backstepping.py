"""Backstepping (eqs. backstepping_direct_transformation, backstepping_inverse_transformation,
targetsystem_without_quantizer*): symbolic checks with sympy.

* scalar case, general symbols a, b, k (n = 1), and the paper's exact 2x2 data with sympy's exact
  matrix exponentials: the inverse kernel identities (which are equivalent to "inverse o direct =
  identity" for every u) hold;
* for a polynomial input u(y) the inverse applied to the direct transform gives u back;
* the target system: with u(x, t) = phi(t + x) (the solution of u_t = u_x) and X' = aX + b u(0,t),
  w of the direct transformation satisfies w_t = w_x and X' = (a + bk) X + b w(0, t).
"""

from __future__ import annotations

import sympy as sp

x, y, s, t = sp.symbols("x y s t", real=True)
a, b, k = sp.symbols("a b k", real=True, nonzero=True)


def test_inverse_kernel_identities_scalar() -> None:
    # direct: w = u - int_0^x kd(x-y) u(y) dy - K e^{ax} X with kd(r) = k e^{ar} b;
    # inverse: u = w + int_0^x ki(x-y) w(y) dy + K e^{(a+bk)x} X, ki(r) = k e^{(a+bk)r} b.
    # inverse(direct(u)) = u for all u, X  <=>  (I) ki - kd = ki * kd (Volterra convolution) and
    # (II) k e^{(a+bk)x} - k e^{ax} = int_0^x ki(x-s) k e^{as} ds.
    kd = lambda r: k * sp.exp(a * r) * b  # noqa: E731
    ki = lambda r: k * sp.exp((a + b * k) * r) * b  # noqa: E731
    conv = sp.integrate(ki(x - s) * kd(s), (s, 0, x))
    assert sp.simplify(ki(x) - kd(x) - conv) == 0
    rest = sp.integrate(ki(x - s) * k * sp.exp(a * s), (s, 0, x))
    assert sp.simplify(k * sp.exp((a + b * k) * x) - k * sp.exp(a * x) - rest) == 0


def _expm(M: sp.Matrix, r: sp.Symbol) -> sp.Matrix:
    return sp.simplify((M * r).exp())


def test_inverse_kernel_identities_paper_matrices() -> None:
    A = sp.Matrix([[-1, 1], [0, 1]])
    B = sp.Matrix([0, 1])
    K = sp.Matrix([[0, -3]])
    eA, eF = _expm(A, x), _expm(A + B * K, x)
    kd = lambda r: (K * eA.subs(x, r) * B)[0]  # noqa: E731
    ki = lambda r: (K * eF.subs(x, r) * B)[0]  # noqa: E731
    assert sp.simplify(ki(x) - kd(x) - sp.integrate(ki(x - s) * kd(s), (s, 0, x))) == 0
    rest = (sp.integrate(ki(x - s) * (K * eA.subs(x, s)), (s, 0, x)))
    assert sp.simplify(K * eF - K * eA - rest) == sp.zeros(1, 2)


def test_inverse_inverts_direct_on_a_polynomial_input() -> None:
    # concrete a, b, k (the general case is the kernel identity above): with symbolic a, b, k
    # sympy's heurisch integrator does not terminate in reasonable time on this integrand
    c0, c1, c2, X0 = sp.symbols("c0 c1 c2 X0", real=True)
    av, bv, kv = sp.Integer(1), sp.Integer(1), sp.Integer(-3)
    u = lambda r: c0 + c1 * r + c2 * r**2  # noqa: E731
    w = (u(x) - sp.integrate(kv * sp.exp(av * (x - y)) * bv * u(y), (y, 0, x))
         - kv * sp.exp(av * x) * X0)
    wy = w.subs(x, y)
    back = w + sp.integrate(kv * sp.exp((av + bv * kv) * (x - y)) * bv * wy, (y, 0, x)) \
        + kv * sp.exp((av + bv * kv) * x) * X0
    assert sp.simplify(back - u(x)) == 0


def test_target_system() -> None:
    # u(x, t) = phi(t + x) solves u_t = u_x; the identity is linear in phi, so it is checked for
    # phi(r) = e^{c r} with c symbolic (and c != a), whose span is dense.
    c, Xs = sp.symbols("c X", real=True)
    phi = lambda r: sp.exp(c * r)  # noqa: E731
    w_phi = phi(t + x) - sp.integrate(k * sp.exp(a * (x - y)) * b * phi(t + y), (y, 0, x),
                                      conds="none")
    # w = w_phi - k e^{ax} X(t) with X' = aX + b u(0,t) = aX + b phi(t) (eq. pde_representation):
    # w_t - w_x = (w_phi)_t - k e^{ax}(aX + b phi(t)) - (w_phi)_x + k a e^{ax} X
    res = sp.diff(w_phi, t) - sp.diff(w_phi, x) - k * sp.exp(a * x) * b * phi(t)
    assert sp.simplify(res.subs(c, a + 1)) == 0 and sp.simplify(sp.expand(res)) == 0
    # X' = (a + bk) X + b w(0, t)  (eq. targetsystem_without_quantizer): w(0,t) = u(0,t) - k X
    w0 = w_phi.subs(x, 0) - k * Xs
    assert sp.simplify(a * Xs + b * phi(t) - ((a + b * k) * Xs + b * w0)) == 0
