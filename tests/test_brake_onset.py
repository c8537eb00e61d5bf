"""The onset of squeal in a time simulation of the brake chatter example.

The compiled nonlinear block equations, integrated from the steady braking point
nudged in the wind-up rate (``tests/brake_onset.py``), against the linearisation:
the wind-up rate's oscillation must decay at the example's lining slope and grow past
the squeal boundary, each at its squeal root's real part.  Tolerance 5 %: the aircraft
slows by 0.3 m/s over the fitted 0.1 s, the chatter mode's share of the wind-up rate
bends the envelope a little, and the fit of the logs of 25 maxima (from the dense
output) has its own scatter; measured 1.9 % and 0.6 %.
"""

from __future__ import annotations

import pytest

from tests.brake_onset import growth_rate, onset


def test_squeal_onset_in_time() -> None:
    result = onset(samples=401)
    assert result.solution.status_names == ["ok", "ok"]
    stable, unstable = (growth_rate(result, run) for run in (0, 1))
    assert result.modes[0].squeal.real < 0.0 < result.modes[1].squeal.real
    assert result.modes[1].chatter.real < 0.0
    assert stable == pytest.approx(result.modes[0].squeal.real, rel=0.05)
    assert unstable == pytest.approx(result.modes[1].squeal.real, rel=0.05)
