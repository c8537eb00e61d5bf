"""Smoothing of the tires' saturation and aligning cut-off (issue 12 item 4).

Each switching law of a lateral tire is constant (or zero) beyond its corner angle
``d``, so it is the same law of the slip angle clipped to ``[-d, d]``:

* the saturated linear side force ``C_Falpha clip(alpha, -delta, delta)`` (Somieski 1997);
* the half-sine aligning moment ``-C_Malpha (alpha_g/pi) sin(pi clip(alpha, -alpha_g,
  alpha_g)/alpha_g)``, zero beyond ``alpha_g`` because ``sin(+-pi) = 0``;
* seed 001's cubic, ``mu F_z`` beyond ``alpha_n = 2.5 F_z / C_Falpha`` where its slope
  is zero.

The smoothed law is the exact law evaluated at a smoothly clipped slip angle,

    clip_w(x, d) = x - s_w(x - d) + s_w(-x - d),   s_w(z) = w ln(1 + exp(z/w)),

with ``s_w`` the smooth plus function of Chen & Mangasarian (1996)
(:mod:`lgdyn.components.nonlinear.smoothing`, shared with the freeplay), the integral of
the logistic sigmoid (``s_w(z) -> max(z, 0)`` as ``w -> 0``).  ``clip_w`` is odd,
infinitely differentiable, strictly increasing and maps the real line onto
``(-d, d)``; its error is bounded in closed form,

    0 <= s_w(z) - max(z, 0) = w ln(1 + exp(-|z|/w)) <= w ln 2,
    |clip_w(x, d) - clip(x, -d, d)| <= w ln 2,

the bound approached at the corner ``|x| = d`` and falling off as
``w exp(-||x| - d|/w)`` away from it.  A law of Lipschitz constant ``L`` on
``[-d, d]`` is therefore within ``L w ln 2`` of its exact value: ``C_Falpha w ln 2`` for
the side force, ``C_Malpha w ln 2`` for the aligning moment (whose slope is at most
``C_Malpha``).  At straight running ``clip_w``'s slope is ``tanh(d/(2w))``, so the
linearisation's cornering and aligning stiffnesses are scaled by
``1 - 2 exp(-d/w)`` to first order: ``w <= d/20`` keeps them to 4e-9.

``w = 0`` (the default of every tire's ``saturation_smoothing``) selects the exact
law, so a model that does not set it gives the same numbers bit for bit.

Reference: C. Chen and O. L. Mangasarian, "A class of smoothing functions for
nonlinear and mixed complementarity problems", Computational Optimization and
Applications 5 (1996) 97-138 (the smooth plus function ``p(x, beta) = x + ln(1 +
exp(-beta x))/beta``, here with ``beta = 1/w``).
"""

from __future__ import annotations

from typing import Any

from lgdyn.components.nonlinear.smoothing import smooth_clip, smooth_plus
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import nonzero


@kernel
def cubic_knee(cornering_stiffness: Any, normal_force: Any) -> Any:
    """Seed 001's ``alpha_n = 2.5 F_z / C_Falpha`` [rad], where its cubic saturates."""
    return 2.5 * normal_force / nonzero(cornering_stiffness)


__all__ = ["cubic_knee", "smooth_clip", "smooth_plus"]
