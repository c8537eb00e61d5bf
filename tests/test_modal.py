"""Modal quantities and the decay-criterion damping ratio (seed 001, section 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgdyn.core import modal


def test_decay_criterion_ratio_reproduces_quarter_amplitude_after_three_periods() -> None:
    # Independent check: build the free decay x(t) = exp(-zeta w t) cos(wd t) and
    # measure its peak ratio three periods apart.  Closed form, so 1e-12.
    zeta = modal.decay_criterion_damping_ratio(3.0, 0.25)
    omega = 2.0 * math.pi * 7.0
    damped = omega * math.sqrt(1.0 - zeta**2)
    period = 2.0 * math.pi / damped
    ratio = math.exp(-zeta * omega * 3.0 * period)
    assert ratio == pytest.approx(0.25, rel=1e-12)
    assert zeta == pytest.approx(0.0733471041, rel=1e-9)


@pytest.mark.parametrize("periods, ratio", [(1.0, 0.5), (3.0, 0.25), (10.0, 0.9)])
def test_decay_criterion_matches_log_decrement(periods: float, ratio: float) -> None:
    zeta = modal.decay_criterion_damping_ratio(periods, ratio)
    decrement = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta**2)
    assert decrement * periods == pytest.approx(math.log(1.0 / ratio), rel=1e-12)


@pytest.mark.parametrize("periods, ratio", [(0.0, 0.25), (3.0, 0.0), (3.0, 1.5), (-1, 0.2),
                                            (math.nan, 0.2)])
def test_decay_criterion_rejects_impossible_values(periods: float, ratio: float) -> None:
    with pytest.raises(ValueError):
        modal.decay_criterion_damping_ratio(periods, ratio)


def test_damping_ratio_conventions() -> None:
    s = np.array([-3.0 + 4.0j, 2.0, -2.0, 5.0j, 0.0])
    assert modal.damping_ratio(s) == pytest.approx([0.6, -1.0, 1.0, 0.0, 0.0])
    assert modal.frequency_hz(s)[0] == pytest.approx(4.0 / (2.0 * math.pi))


def test_least_damped_summary_batches() -> None:
    s = np.array([[-1.0 + 10.0j, -1.0 - 10.0j, -50.0], [0.5 + 3.0j, 0.5 - 3.0j, -1.0]])
    growth, zeta, freq = modal.least_damped_summary(s)
    assert growth == pytest.approx([-1.0, 0.5])
    assert zeta[0] == pytest.approx(1.0 / math.sqrt(101.0))
    assert freq == pytest.approx([10.0 / (2 * math.pi), 3.0 / (2 * math.pi)])


def test_neutral_roots_are_not_unstable() -> None:
    s = np.array([1e-14 + 0.0j, -1.0 + 30.0j, -1.0 - 30.0j])
    assert modal.unstable_count(s) == 0
    assert modal.unstable_count(s + 1e-3) == 1
    assert modal.unstable_count(s + 2.0) == 3


def test_bracketed_root_survives_a_bracket_lost_to_rounding() -> None:
    from lgdyn.core.roots import bracketed_root

    assert bracketed_root(lambda x: x**3 - 2.0, 0.0, 2.0, 1e-12) == pytest.approx(2 ** (1 / 3))
    # Both ends of one sign: the sign change was within rounding of the end nearer zero.
    assert bracketed_root(lambda x: x - 1.0 - 1e-17, 1.0, 3.0, 1e-12) == 1.0
    assert bracketed_root(lambda x: x - 2.0, 2.0, 3.0, 1e-12) == 2.0
