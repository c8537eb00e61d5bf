"""The tires' smoothed saturation and aligning cut-off against the exact laws (issue 12
item 4): the closed-form error bound ``L w ln 2`` (lgdyn.components.tires._smoothing),
the exact law at ``w = 0`` bit for bit, the slope by the complex step, and the block's
bad input (the assembled gear's field: tests/test_continuation_smoothing_tire.py)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from lgdyn.components.nonlinear.tire_forces import (
    aligning_half_sine,
    saturated_side_force,
    seed001_cubic_side_force,
)
from lgdyn.components.tires._force_law import SIDE_FORCE_LAWS
from lgdyn.components.tires._smoothing import smooth_clip, smooth_plus
from lgdyn.components.tires.relaxation import Relaxation
from lgdyn.core.errors import ParameterError

C_FALPHA = 180000.0           # Somieski's cornering stiffness [N/rad]
C_MALPHA = 18000.0            # and aligning stiffness [N m/rad]
DELTA = math.radians(5.0)     # saturation angle
ALPHA_G = math.radians(10.0)  # aligning cut-off
#: A grid with the corners on it (the bound is reached there).
SLIPS = np.sort(np.concatenate([np.linspace(-0.6, 0.6, 24001),
                                [-ALPHA_G, -DELTA, DELTA, ALPHA_G]]))
WIDTHS = (2e-2, 5e-3, 1e-3, 1e-4)
LN2 = math.log(2.0)


def law(alpha, name, smoothing, normal=9000.0, friction=0.8):
    """The side-force law ``name`` of the registry, the linear one saturated at DELTA."""
    p = SimpleNamespace(cornering_stiffness=C_FALPHA, normal_force=normal,
                        friction_coefficient=friction, shape_factor=1.3, curvature_factor=0.0,
                        saturation_smoothing=smoothing)
    return SIDE_FORCE_LAWS[name](alpha, DELTA if name == "linear" else 0.0, p)


@pytest.mark.parametrize("width", WIDTHS)
def test_smooth_clip_is_within_w_ln2_of_the_clip_and_reaches_it_at_the_corner(width):
    error = smooth_clip(SLIPS, DELTA, width) - np.clip(SLIPS, -DELTA, DELTA)
    assert np.max(np.abs(error)) <= width * LN2 * (1.0 + 1e-12)
    # at the corner: -w ln 2 + w ln(1 + exp(-2 d / w)), closed form
    corner = smooth_clip(np.array([DELTA]), DELTA, width)[0] - DELTA
    assert corner == pytest.approx(-width * LN2 + width * math.log1p(math.exp(-2 * DELTA / width)),
                                   rel=1e-12, abs=1e-17)
    # odd, increasing, inside [-d, d]
    smooth = smooth_clip(SLIPS, DELTA, width)
    np.testing.assert_allclose(smooth, -smooth[::-1], rtol=0, atol=1e-15)
    assert np.all(np.diff(smooth) >= 0.0)      # flat to rounding only far beyond d
    assert np.all(np.diff(smooth)[np.abs(SLIPS[1:]) < DELTA] > 0.0)
    assert np.all(np.abs(smooth) <= DELTA * (1.0 + 1e-15))   # < d, to rounding far out


def test_smooth_plus_bound_and_its_far_tail():
    z = np.linspace(-1.0, 1.0, 20001)
    w = 1e-2
    gap = smooth_plus(z, w) - np.maximum(z, 0.0)
    assert np.all(gap >= 0.0) and np.max(gap) == pytest.approx(w * LN2, rel=1e-12)
    # to rounding: ln(1 + tiny) keeps the absolute accuracy only (1e-14 of w)
    np.testing.assert_allclose(gap, w * np.log1p(np.exp(-np.abs(z) / w)), rtol=1e-12,
                               atol=1e-14 * w)


@pytest.mark.parametrize("width", WIDTHS)
def test_smoothed_laws_are_within_their_bound_of_the_exact_laws(width):
    linear = law(SLIPS, "linear", width) - saturated_side_force(SLIPS, C_FALPHA, DELTA)
    assert np.max(np.abs(linear)) <= C_FALPHA * width * LN2 * (1.0 + 1e-12)
    cubic = law(SLIPS, "cubic", width) - seed001_cubic_side_force(SLIPS, C_FALPHA, 9000.0, 0.8)
    # the cubic's slope on [0, alpha_n] is at most C_Falpha (mu = 0.8 < 5/3)
    assert np.max(np.abs(cubic)) <= C_FALPHA * width * LN2 * (1.0 + 1e-12)
    clipped = smooth_clip(SLIPS, ALPHA_G, width)
    moment = aligning_half_sine(clipped, C_MALPHA, ALPHA_G) - aligning_half_sine(
        SLIPS, C_MALPHA, ALPHA_G)
    assert np.max(np.abs(moment)) <= C_MALPHA * width * LN2 * (1.0 + 1e-12)
    # and the bound is not loose by much: the corner's error is most of it
    assert np.max(np.abs(linear)) > 0.9 * C_FALPHA * width * LN2


def test_zero_smoothing_is_the_exact_law_bit_for_bit():
    for name in ("linear", "cubic"):
        exact = law(SLIPS, name, 0.0)
        reference = (saturated_side_force(SLIPS, C_FALPHA, DELTA) if name == "linear"
                     else seed001_cubic_side_force(SLIPS, C_FALPHA, 9000.0, 0.8))
        assert np.array_equal(exact, reference)


def test_complex_step_slope_is_the_sigmoid_form():
    width = 1e-2
    x = np.linspace(-0.3, 0.3, 601)
    slope = np.imag(law(x + 1e-30j, "linear", width)) / 1e-30
    sigmoid = 1.0 / (1.0 + np.exp(-(x - DELTA) / width)) + 1.0 / (
        1.0 + np.exp(-(-x - DELTA) / width))
    np.testing.assert_allclose(slope, C_FALPHA * (1.0 - sigmoid), rtol=1e-12, atol=1e-9)
    # at straight running the cornering stiffness is scaled by tanh(d / 2w)
    assert slope[300] == pytest.approx(C_FALPHA * math.tanh(DELTA / (2 * width)), rel=1e-13)


def test_negative_smoothing_is_refused_by_name():
    with pytest.raises(ParameterError, match="saturation_smoothing"):
        Relaxation(cornering_stiffness=C_FALPHA, relaxation_length=0.3,
                   saturation_smoothing=-1e-3)
