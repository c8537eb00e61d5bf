"""Compiled nonlinear right-hand sides, composed from component kernels.

A structure that supports the time domain gives ``kernels = (kinematics,
dynamics)`` and ``kernel_parameters()``; a tire gives ``kernel`` and
``kernel_parameters()`` (see :mod:`lgdyn.components.structures.torsion` and
:mod:`lgdyn.components.tires.relaxation`).  :func:`right_hand_side` joins
one pair into a right-hand side for :mod:`lgdyn.core.integrate` (a C function
pointer), compiled once per pair of types and process.  The parameter vector of a run is

    p = (V, large_angle, M_ext, t_ext, T_ext, structure params..., tire params...,
         n_r, ds, y_r[0], ..., y_r[n_r - 1])

with the external yaw moment ``M_ext`` [N m] applied from ``t_ext`` for
``T_ext`` seconds (a torque impulse), and a lateral runway profile ``y_r``
[m] sampled every ``ds`` [m] from the start (``n_r = 0``: none).  The tire
sees the contact's lateral velocity relative to the local ground track,
``dy_c/dt - V dy_r/dx`` at the distance run, ``V t``; the profile is linear
between samples, and 0 beyond its ends.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

from lgdyn.components.base import Structure, Tire
from lgdyn.core.integrate import rhs_cfunc
from lgdyn.core.types import FloatArray

HEADER = 5


def supports_time_domain(structure: Structure, tire: Tire) -> bool:
    """Whether both components provide compiled kernels."""
    return hasattr(type(structure), "kernels") and hasattr(type(tire), "kernel")


@numba.njit(cache=True)
def ground_slope(profile: FloatArray, distance: float) -> float:  # pragma: no cover
    """Slope ``dy_r/dx`` of a profile ``(n_r, ds, y_r...)`` at ``distance`` [m]."""
    count = int(profile[0])
    if count < 2:
        return 0.0
    position = distance / profile[1]
    i = math.floor(position)
    if i < 0 or i >= count - 1:
        return 0.0
    return (profile[3 + i] - profile[2 + i]) / profile[1]


@functools.cache
def _compose(kinematics: Any, dynamics: Any, tire_kernel: Any, n: int, structure_size: int,
             tire_size: int) -> Callable[..., None]:
    offset = 2 * n
    tire_start = HEADER + structure_size
    profile_start = tire_start + tire_size

    @numba.njit
    def gear_rhs(t: float, x: FloatArray, p: FloatArray,
                 dx: FloatArray) -> None:  # pragma: no cover
        speed = p[0]
        large = p[1] > 0.5
        external = p[2] if p[3] <= t < p[3] + p[4] else 0.0
        ps = p[HEADER:tire_start]
        pt = p[tire_start:profile_start]
        y_c, dy_c, dx_c, psi, rate = kinematics(x, ps, speed, large)
        dy_c -= speed * ground_slope(p[profile_start:], speed * t)
        force, moment = tire_kernel(x, offset, pt, y_c, dy_c, dx_c, psi, rate, speed, large, dx)
        dynamics(t, x, ps, force, moment, external, large, dx)

    return gear_rhs


@functools.cache
def _outputs(kinematics: Any, tire_kernel: Any, n: int, structure_size: int) -> Any:
    offset = 2 * n
    tire_start = HEADER + structure_size

    @numba.njit
    def gear_outputs(states: FloatArray, params: FloatArray,
                     out: FloatArray) -> None:  # pragma: no cover
        scratch = np.empty(states.shape[2])
        for b in range(states.shape[0]):
            p = params[b]
            ps, pt = p[HEADER:tire_start], p[tire_start:]
            for j in range(states.shape[1]):
                x = states[b, j]
                if not np.isfinite(x[0]):
                    out[b, j, 0] = np.nan
                    out[b, j, 1] = np.nan
                    continue
                y_c, dy_c, dx_c, psi, rate = kinematics(x, ps, p[0], p[1] > 0.5)
                force, moment = tire_kernel(x, offset, pt, y_c, dy_c, dx_c, psi, rate, p[0],
                                            p[1] > 0.5, scratch)
                out[b, j, 0] = force
                out[b, j, 1] = moment

    return gear_outputs


def tire_outputs(structure: Structure, tire: Tire, states: FloatArray,
                 params: FloatArray) -> FloatArray:
    """Side force [N] and aligning moment [N m] of the nonlinear tire, ``(B, T, 2)``."""
    kinematics, _ = type(structure).kernels  # type: ignore[attr-defined]
    size = np.shape(structure.kernel_parameters())[-1]  # type: ignore[attr-defined]
    function = _outputs(kinematics, type(tire).kernel,  # type: ignore[attr-defined]
                        len(structure.coordinate_names), size)
    out = np.empty((*states.shape[:2], 2))
    function(np.ascontiguousarray(states), np.ascontiguousarray(params), out)
    return out


@functools.cache
def _pointer(function: Any) -> Any:
    return rhs_cfunc(function)


@functools.cache
def _switches(structure_switch: Any, structure_count: int, tire_switch: Any, n: int,
              structure_size: int) -> Any:
    offset = 2 * n
    tire_start = HEADER + structure_size

    @numba.njit
    def gear_switches(t: float, x: FloatArray, p: FloatArray,
                      g: FloatArray) -> None:  # pragma: no cover
        structure_switch(x, p[HEADER:tire_start], g, 0)
        tire_switch(x, offset, p[tire_start:], g, structure_count)  # ignores the profile

    return rhs_cfunc(gear_switches)


def switching_functions(structure: Structure, tire: Tire) -> tuple[Any, int]:
    """The switching-function cfunc of a structure on a tire, and how many values it writes."""
    structure_switch, structure_count = type(structure).switch_kernel  # type: ignore[attr-defined]
    tire_switch, tire_count = type(tire).switch_kernel  # type: ignore[attr-defined]
    size = np.shape(structure.kernel_parameters())[-1]  # type: ignore[attr-defined]
    return (_switches(structure_switch, structure_count, tire_switch,
                      len(structure.coordinate_names), size), structure_count + tire_count)


def array_right_hand_side(structure: Structure, tire: Tire) -> Callable[..., None]:
    """The jitted ``rhs(t, x, p, dx)`` on arrays of a structure on a tire."""
    kinematics, dynamics = type(structure).kernels  # type: ignore[attr-defined]
    size = np.shape(structure.kernel_parameters())[-1]  # type: ignore[attr-defined]
    tire_size = np.shape(tire.kernel_parameters())[-1]  # type: ignore[attr-defined]
    return _compose(kinematics, dynamics, type(tire).kernel,  # type: ignore[attr-defined]
                    len(structure.coordinate_names), size, tire_size)


def right_hand_side(structure: Structure, tire: Tire) -> Any:
    """The right-hand side of a structure on a tire, as the integrator's cfunc."""
    return _pointer(array_right_hand_side(structure, tire))


def parameter_vectors(structure: Structure, tire: Tire, speed: Any, large_angle: bool,
                      torque_pulse: tuple[float, float, float],
                      profile: FloatArray | None = None) -> FloatArray:
    """Parameter vectors ``p`` (see the module docstring), shape ``(*batch, P)``.

    ``profile`` is ``(ds, y_r...)``: the sample spacing [m] and the lateral
    offsets [m] of the runway profile.
    """
    ps = structure.kernel_parameters()  # type: ignore[attr-defined]
    pt = tire.kernel_parameters()  # type: ignore[attr-defined]
    shape = np.broadcast_shapes(np.shape(speed), ps.shape[:-1], pt.shape[:-1])
    header = np.empty((*shape, HEADER))
    header[..., 0] = speed
    header[..., 1] = 1.0 if large_angle else 0.0
    header[..., 2:5] = torque_pulse
    tail = np.zeros(2) if profile is None else np.concatenate(
        [[float(np.size(profile) - 1)], np.asarray(profile, dtype=float)])
    return np.concatenate([header, np.broadcast_to(ps, (*shape, ps.shape[-1])),
                           np.broadcast_to(pt, (*shape, pt.shape[-1])),
                           np.broadcast_to(tail, (*shape, tail.size))], axis=-1)
