"""Time-domain simulation: one ``simulate`` entry point, batched and compiled."""

from lgdyn.simulation.barrier import Barrier
from lgdyn.simulation.history import TimeHistory, extrema
from lgdyn.simulation.simulate import simulate

__all__ = ["Barrier", "TimeHistory", "extrema", "simulate"]
