"""The onset of squeal in time: the brake chatter example integrated from its braking point.

Two runs from the steady braking point at 50 m/s, the stators' wind-up rate
nudged by ``KICK``: the example's lining slope (squeal stable) and a steeper
one past the squeal boundary (squeal unstable, chatter still stable).  The
diagram is compiled (:func:`lgdyn.system.codegen.compile_diagram`) and
integrated by :func:`lgdyn.core.solvers.solve` (Dormand-Prince 5(4)); the
extrema of the wind-up rate come from the solver's dense output.  Used by
``tests/test_brake_onset.py`` and ``docs/brake_chatter.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.analysis.brake import BrakeModes, brake_modes
from lgdyn.core.solvers import Solution, Watch, solve
from lgdyn.system.codegen import compile_diagram
from tests.brake_example import load_example

SPEED = 50.0
#: The wind-up rate's nudge [rad/s]: a wind-up of ~6e-6 rad against a steady 6e-3.
KICK = 0.01
#: The lining slopes of the two runs [s/m]: the example's, and one past the squeal
#: boundary (-0.0067 s/m at 50 m/s) but short of the chatter's (-0.0092 s/m).
SLOPES = (-0.004, -0.008)
DURATION = 0.4


@dataclass(frozen=True)
class Onset:
    """The runs, their initial roots, and the state names."""

    solution: Solution
    modes: tuple[BrakeModes, ...]
    state_names: tuple[str, ...]
    slopes: tuple[float, ...]


def onset(samples: int = 4001) -> Onset:
    """Integrate both runs (module docstring)."""
    model, _, _ = load_example()
    initial, vectors, modes = [], [], []
    compiled = None
    names: tuple[str, ...] = ()
    for slope in SLOPES:
        varied = model.with_values({"brake.friction_slope": slope})
        point = varied.operating_point(SPEED)
        adjusted = varied.with_values(point.parameters)
        diagram = adjusted.diagram()
        compiled = compile_diagram(diagram)
        names = point.state_names
        start = point.states.copy()
        start[names.index("strut.wind_up_rate")] += KICK
        initial.append(start)
        vectors.append(compiled.layout.vectors(diagram.blocks))
        modes.append(brake_modes(adjusted.linearise(SPEED), adjusted))
    assert compiled is not None
    times = np.linspace(0.0, DURATION, samples)
    solution = solve(compiled.rhs, np.array(initial), np.array(vectors), times, rtol=1e-10,
                     atol=1e-12, watch=Watch(states=(names.index("strut.wind_up_rate"),),
                                             capacity=1024))
    return Onset(solution=solution, modes=tuple(modes), state_names=names, slopes=SLOPES)


def growth_rate(result: Onset, run: int, until: float = 0.1) -> float:
    """The wind-up rate's amplitude growth [1/s]: a least-squares line through the logs
    of its maxima (from the dense solution) up to ``until`` [s], 25 squeal periods,
    before the decaying squeal sinks under the chatter's share of the wind-up rate."""
    times, values = result.solution.extrema(run, 0)
    peaks = (values > 0.0) & (times <= until)
    slope, _ = np.polyfit(times[peaks], np.log(values[peaks]), 1)
    return float(slope)
