"""Symbolic derivation of the beam tire (docs/models.md, Sperling's theory 12).

Run with a Python that has sympy (``python3 docs/derivations/beam_tire.py``);
each step prints what it proves and raises if it does not hold.  The
numerical checks of the result are in ``tests/test_beam.py`` (a
finite-difference beam, the string limit, the realisations).
"""

from __future__ import annotations

import sympy as sp


def check(label: str, expression: sp.Expr) -> None:
    """Print ``label`` and assert that ``expression`` simplifies to zero."""
    value = sp.simplify(expression)
    print(f"{label}: {value}")
    assert value == 0, label


x, xi, t = sp.symbols("x xi t", real=True)
EI, S, c, h, V = sp.symbols("EI S c_B h V", positive=True)
L, l_b = sp.symbols("L l_b", positive=True)

# 1. Free beam: EI v'''' - S v'' + c_B v = 0 (massless, so static).  Its decaying
#    exponents ahead of the leading edge (xi = x - h >= 0) are the roots with a positive
#    real part of EI lam^4 - S lam^2 + c_B = 0.
#    The squares lam^2 are the two roots mu of EI mu^2 - S mu + c_B: their sum is S/EI
#    and their product c_B/EI (Vieta).  lam_1, lam_2 are both real and positive or a
#    conjugate pair with positive real part, so lam_1 lam_2 = +sqrt(c_B/EI) > 0, and
#    (lam_1 + lam_2)^2 = lam_1^2 + lam_2^2 + 2 lam_1 lam_2.
mu = sp.symbols("mu")
mu1, mu2 = sp.solve(EI * mu**2 - S * mu + c, mu)
check("mu_1 + mu_2 - S/EI", mu1 + mu2 - S / EI)
check("mu_1 mu_2 - c_B/EI", sp.expand(mu1 * mu2) - c / EI)
q = sp.sqrt(c / EI)
p2 = S / EI + 2 * q

# 2. With S = c_B L^2 and EI = c_B l_b^4: a = (lam1 + lam2)/(lam1 lam2), b = 1/(lam1 lam2).
a2 = sp.simplify((p2 / q**2).subs({S: c * L**2, EI: c * l_b**4}))
b = sp.simplify((1 / q).subs({EI: c * l_b**4}))
check("a^2 - (L^2 + 2 l_b^2)", a2 - (L**2 + 2 * l_b**2))
check("b - l_b^2", b - l_b**2)

# 3. The free beam fitted to the edge values v_1, v_1': its curvature at the edge, and
#    its soil reactions (integrals of v and x v over x > h), in terms of a and b.
l1, l2 = sp.symbols("lambda_1 lambda_2", positive=True)
A1, A2, v1, s1 = sp.symbols("A_1 A_2 v_1 v_1p")
free = A1 * sp.exp(-l1 * xi) + A2 * sp.exp(-l2 * xi)
fit = sp.solve([free.subs(xi, 0) - v1, sp.diff(free, xi).subs(xi, 0) - s1], [A1, A2])
free = free.subs(fit)
a_, b_ = (l1 + l2) / (l1 * l2), 1 / (l1 * l2)
check("b v'' + a v' + v at the edge", b_ * sp.diff(free, xi, 2).subs(xi, 0) + a_ * s1 + v1)
force = sp.integrate(sp.expand(free), (xi, 0, sp.oo), conds="none")
moment = sp.integrate(sp.expand((xi + h) * free), (xi, 0, sp.oo), conds="none")
check("integral v - (a v_1 + b v_1')", force - (a_ * v1 + b_ * s1))
check("integral x v - (h (a v_1 + b v_1') + (a^2 - b) v_1 + a b v_1')",
      moment - (h * (a_ * v1 + b_ * s1) + (a_**2 - b_) * v1 + a_ * b_ * s1))

# 4. Contact line: no point slides, dv/dt - V dv/dx + dy_c/dt + x dpsi/dt - V psi = 0,
#    solved by the trace v = Y_1(t - (h - x)/V) - y_c - x psi (any Y_1).
y_c, psi, Y1 = (sp.Function(n)(t) for n in ("y_c", "psi", "Y_1"))
trace = Y1.subs(t, t - (h - x) / V) - y_c - x * psi
check("rolling constraint on the trace",
      sp.diff(trace, t) - V * sp.diff(trace, x) + sp.diff(y_c, t) + x * sp.diff(psi, t)
      - V * psi)

# 5. Leading edge: v, v', v'' continuous.  The trace gives v' = Y_1'/V - psi and
#    v'' = Y_1''/V^2 there; with step 3's b v'' + a v' + v = 0 the leading point obeys
#    (b/V^2) Y_1'' + (a/V) Y_1' + Y_1 = y_c + (h + a) psi.
a, bb = sp.symbols("a b", positive=True)
edge = trace.subs(x, h)
law = (bb * sp.diff(trace, x, 2) + a * sp.diff(trace, x) + trace).subs(x, h)
check("leading-edge law", sp.expand(law - (bb * sp.diff(Y1, t, 2) / V**2
                                           + a * sp.diff(Y1, t) / V + Y1 - y_c
                                           - (h + a) * psi)))
check("v_1 = Y_1 - y_c - h psi", edge - (Y1 - y_c - h * psi))

# 6. Steady slip (y_c = 0, psi = alpha, Y_1 constant): Y_1 = (h + a) alpha; the trace
#    is straight along the path.  The soil reactions: the free beams (step 3, mirrored
#    behind: the force with -v_2' for v_1', the moment negated) and the contact line.
alpha = sp.symbols("alpha")
Y = (h + a) * alpha
line = Y - x * alpha  # v on the contact line
lead, lead_slope = line.subs(x, h), sp.diff(line, x)
trail, trail_slope = line.subs(x, -h), sp.diff(line, x)


def ahead(v_: sp.Expr, s_: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    return a * v_ + bb * s_, h * (a * v_ + bb * s_) + (a**2 - bb) * v_ + a * bb * s_


f_ahead, m_ahead = ahead(lead, lead_slope)
f_behind, m_behind = ahead(trail, -trail_slope)
side_force = c * (f_ahead + sp.integrate(line, (x, -h, h)) + f_behind)
moment_z = c * (m_ahead + sp.integrate(x * line, (x, -h, h)) - m_behind)
check("C_Falpha - 2 c_B (a + h)^2", side_force / alpha - 2 * c * (a + h) ** 2)
check("C_Malpha - 2 c_B [h (a^2 + a h + h^2/3) + a b]",
      -moment_z / alpha - 2 * c * (h * (a**2 + a * h + h**2 / 3) + a * bb))

# 7. The string limit: EI -> 0 gives a -> L, b -> 0, and the leading-edge law becomes
#    the string's eq 3.11, (L/V) Y_1' + Y_1 = y_c + (h + L) psi.
check("a(EI = 0) - L", sp.sqrt(a2).subs(l_b, 0) - L)
check("b(EI = 0)", b.subs(l_b, 0))
print("all steps hold")
