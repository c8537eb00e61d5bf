"""A watched state's turning points are refined on one entry of the dense output.

:func:`lgdyn.core.solvers.events.watched` evaluates only the watched entry
(:func:`~lgdyn.core.solvers.events.dense_entry`) instead of the whole state; a
result may differ from the whole dense output's entry in no bit, or the extrema
of ``simulate`` would move.
"""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn.core.solvers import dopri5, events, radau5, signatures
from lgdyn.core.solvers.signatures import DOPRI5, RADAU5


@pytest.mark.parametrize(("method", "rows"), [(DOPRI5, dopri5.RECORD_ROWS),
                                              (RADAU5, radau5.RECORD_ROWS)])
def test_one_entry_of_the_dense_output_is_the_whole_outputs_entry_bit_for_bit(
        method: int, rows: int) -> None:
    rng = np.random.default_rng(7)
    whole = np.empty(9)
    for _ in range(200):
        # entries spread over decades, so that a regrouped sum would round differently
        record = rng.standard_normal((rows, 9)) * 10.0 ** rng.uniform(-12, 6, (rows, 9))
        theta = float(rng.uniform(0.0, 1.0))
        events.dense(method, record, theta, whole)
        entries = np.array([events.dense_entry(method, record, theta, i) for i in range(9)])
        assert np.array_equal(entries, whole)


def test_a_watched_state_reads_its_entry_of_the_step_that_holds_the_time() -> None:
    rng = np.random.default_rng(3)
    records = rng.standard_normal((3, dopri5.RECORD_ROWS, 4))
    slot_t0 = np.array([0.0, 0.5, 0.0])
    slot_h = np.array([0.5, 0.25, 0.0, 0.5, 0.7, 0.0])  # lengths, then the used ends
    slots = np.array([1, 0])
    watch_states = np.array([2, 0])
    xs, ys, whole = np.empty(4), np.empty(1), np.empty(4)
    no_outputs = signatures.no_function  # the solver's callback when no output is watched
    for time, slot in ((0.3, 0), (0.6, 1)):
        events.dense(DOPRI5, records[slot], (time - slot_t0[slot]) / slot_h[slot], whole)
        for signal, state in enumerate(watch_states):
            value = events.watched(DOPRI5, no_outputs, records, slot_t0, slot_h, slots, time,
                                   np.zeros(1), watch_states, signal, xs, ys)
            assert value == whole[state]
    # past the used end of the newest step (0.7 s): no record holds it
    assert np.isnan(events.watched(DOPRI5, no_outputs, records, slot_t0, slot_h, slots, 0.71,
                                   np.zeros(1), watch_states, 0, xs, ys))
