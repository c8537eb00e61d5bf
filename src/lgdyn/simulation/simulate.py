"""``simulate``: time histories of a gear, many runs at once.

Every run of a batch (speeds, parameter values, initial states, broadcast
together) is integrated by the compiled Dormand-Prince 5(4) scheme of
:mod:`lgdyn.core.integrate` with error control.  A gear whose parts are
written as blocks integrates its nonlinear block equations, compiled
(:mod:`lgdyn.system.time_domain`), with its excitations as blocks; a gear
with a rolling constraint or fuselage modes integrates ``x' = A x`` with its
linearisation.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from lgdyn.components.excitation import CosineBarrier, LateralProfile, TorquePulse
from lgdyn.core.errors import ParameterError
from lgdyn.core.integrate import STATUS_NAMES, integrate, linear_rhs
from lgdyn.core.types import FloatArray, Value
from lgdyn.simulation.barrier import Barrier
from lgdyn.simulation.history import TimeHistory
from lgdyn.system import GearModel
from lgdyn.system.assembly import port_outputs
from lgdyn.system.dynamics import legacy_kernels, legacy_right_hand_side, legacy_tire_outputs
from lgdyn.system.templates import Excitation, expandable
from lgdyn.system.time_domain import time_domain


def simulate(
    model: GearModel,
    speed: Value,
    t_end: float,
    initial: Mapping[str, Value],
    *,
    samples: int = 4001,
    rtol: float = 1e-8,
    atol: float = 1e-12,
    growth_limit: float = 1e6,
    torque_pulse: tuple[float, float, float] | None = None,
    events: bool = True,
    runway_profile: tuple[FloatArray, FloatArray] | None = None,
    barrier: Barrier | None = None,
) -> TimeHistory:
    """Simulate the gear from an initial state.

    Parameters
    ----------
    model
        The gear and tire; array-valued parameters give a batch.
    speed
        Forward speed [m/s], scalar or array broadcasting with the parameters.
    t_end
        Duration [s], > 0.
    initial
        Initial state by state name, e.g. ``{"gear.yaw": 0.05}`` [SI]; the
        other states start at 0.  Values may be arrays (a batch).
    samples
        Output points, evenly spaced over ``[0, t_end]``.
    rtol, atol
        Error tolerances of the integrator.
    growth_limit
        A run whose state norm exceeds this multiple of its initial norm (of
        1e-3 for a run started at rest by a torque pulse) is stopped and
        reported as ``"diverged"``.
    torque_pulse
        ``(moment [N m], start [s], duration [s])`` of a yaw torque impulse.
    runway_profile
        ``(distance [m], lateral offset [m])`` of the runway's lateral
        unevenness, distances increasing from 0; it is resampled evenly at its
        smallest spacing and run over at the forward speed.
    barrier
        Seed 001's cosine barrier under the left tire of a dual-wheel gear
        (:mod:`lgdyn.simulation.barrier`); needs the tires' vertical stiffness
        and static load in ``[dual_wheels]``.  The history then carries both
        tires' vertical forces, and lift-off is a located event.
    events
        Locate the switches of non-smooth elements (clearance and freeplay
        edges, saturation knees, aligning cutoff) so that no step straddles
        one; without, the error control merely shrinks steps across them.

    Returns
    -------
    TimeHistory
        States, and per run the status ``"ok"``, ``"diverged"`` or ``"failed"``.

    Notes
    -----
    A gear with a rolling constraint (the rigid wheel) integrates its
    deflated system matrix, on which the constraint set is invariant; the
    initial rates are first made consistent with the constraint (the
    smallest change; the displacements are kept), and the forces include the
    constraint reactions.
    """
    if not (np.isfinite(t_end) and t_end > 0.0):
        raise ParameterError("t_end", f"must be a duration > 0 s (got {t_end!r})")
    if not 2 <= samples <= 10_000_000:
        raise ParameterError("samples", f"must lie in [2, 1e7] (got {samples})")
    if not (0.0 < rtol < 1.0 and atol > 0.0):
        raise ParameterError("rtol", "tolerances must satisfy 0 < rtol < 1 and atol > 0")
    system = model.linearise(speed)
    names = system.state_names
    unknown = [k for k in initial if k not in names]
    if unknown:
        raise ParameterError(unknown[0], f"no such state; states: {', '.join(names)}")
    values = {k: np.asarray(v, dtype=float) for k, v in initial.items()}
    for key, value in values.items():
        if not np.all(np.isfinite(value)):
            raise ParameterError(key, "initial values must be finite")
    batch = np.broadcast_shapes(system.matrix.shape[:-2], *(v.shape for v in values.values()))
    n = len(names)
    x0 = np.zeros((*batch, n))
    for key, value in values.items():
        x0[..., names.index(key)] = value
    if system.constraint_count:
        coordinates = model.structure_matrices().mass.shape[-1]
        x0 = _onto_constraints(system.constraint_rows, x0, coordinates)  # type: ignore[arg-type]
    pulse = (0.0, 0.0, 0.0) if torque_pulse is None else tuple(map(float, torque_pulse))
    if len(pulse) != 3 or not all(np.isfinite(pulse)) or pulse[1] < 0.0 or pulse[2] < 0.0:
        raise ParameterError("torque_pulse", "give (moment N*m, start >= 0 s, duration >= 0 s)")
    if not np.any(x0) and pulse[0] * pulse[2] == 0.0 and runway_profile is None \
            and barrier is None:
        raise ParameterError("initial", "give a non-zero initial state, e.g. gear.yaw=3deg, "
                                        "or a torque pulse")
    times = np.linspace(0.0, float(t_end), int(samples))
    blockwise = (expandable(model.gear, model.tire, model.dual, model.fuselage)
                 and not system.constraint_count)
    if barrier is not None and not (blockwise and model.dual is not None):
        raise ParameterError("barrier", "the barrier is crossed by one tire of a dual-wheel "
                             "gear: give [dual_wheels] on a structure and tire written as "
                             "blocks, without fuselage modes")
    domain = None
    if blockwise:
        excitation = Excitation(
            pulse=None if torque_pulse is None else TorquePulse(
                moment=pulse[0], start=pulse[1], duration=pulse[2]),
            profile=_profile(runway_profile),
            barrier=None if barrier is None else _barrier(barrier, model))
        domain = time_domain(model, np.asarray(speed, dtype=float), excitation)
        if domain.state_names != names:
            raise AssertionError("the block diagram's states differ from the linear model's")
        rhs = domain.compiled.rhs
        switches, switch_count = domain.compiled.switches, domain.compiled.switch_count
        if not events or not switch_count:
            switches, switch_count = None, 0
        params = domain.parameters
        batch = np.broadcast_shapes(batch, params.shape[:-1])
        x0 = np.broadcast_to(x0, (*batch, n))
        params = np.broadcast_to(params, (*batch, params.shape[-1])).reshape(-1, params.shape[-1])
    elif legacy_kernels(model):  # the tires not yet written as blocks (slip)
        rhs, switches, switch_count, params = legacy_right_hand_side(
            model, speed, pulse, _profile(runway_profile), events)
        batch = np.broadcast_shapes(batch, params.shape[:-1])
        x0 = np.broadcast_to(x0, (*batch, n))
        params = np.broadcast_to(params, (*batch, params.shape[-1])).reshape(-1, params.shape[-1])
    else:
        settings = model.gear.nonlinear_in_use() + model.tire.nonlinear_in_use()
        if settings:
            raise ParameterError(
                settings[0], "this nonlinear setting needs a gear and tire written as blocks, "
                "without fuselage modes or a rolling constraint; this model simulates "
                "linearly only"
            )
        if (model.kinematics != "small_angle" or torque_pulse is not None
                or runway_profile is not None):
            raise ParameterError(
                "run.kinematics", f"large-angle kinematics, torque pulses and runway profiles "
                f"need a gear and tire written as blocks, without fuselage modes or a rolling "
                f"constraint; {model.gear.type_name!r} on {model.tire.type_name!r} "
                f"simulates its linear model only"
            )
        rhs, switches, switch_count = linear_rhs, None, 0
        params = np.broadcast_to(system.matrix, (*batch, n, n)).reshape(-1, n * n)
    flat = x0.reshape(-1, n)
    norms = np.linalg.norm(flat, axis=-1)
    limits = growth_limit * np.where(norms > 0.0, norms, 1e-3)
    vertical = None
    states, codes, counts = integrate(rhs, flat, params, times, rtol=rtol, atol=atol,
                                      divergence_norm=limits, switches=switches,
                                      switch_count=switch_count)
    status = np.array([STATUS_NAMES[c] for c in codes]).reshape(batch)
    if domain is None and rhs is not linear_rhs:
        forces = legacy_tire_outputs(model, states, params).reshape(*batch, times.size, 2)
    elif domain is None:
        forces = port_outputs(model, np.asarray(speed, dtype=float),
                              states.reshape(*batch, times.size, n))
    else:
        history = states.reshape(*batch, times.size, n)
        forces = domain.structure_loads(times, history)
        if barrier is not None:
            loads = domain.signals(times, history, (("dual_wheels", "load_right"),
                                                    ("dual_wheels", "load_left")))
            vertical = np.stack([loads[("dual_wheels", "load_right")],
                                 loads[("dual_wheels", "load_left")]], axis=-1)
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), batch).copy()
    return TimeHistory(times=times, states=states.reshape(*batch, times.size, n),
                       state_names=names, status=status, speed=speeds,
                       steps=counts[:, 0].reshape(batch), events=counts[:, 1].reshape(batch),
                       forces=np.broadcast_to(forces, (*batch, times.size, 2)).copy(),
                       vertical_forces=vertical)


def _onto_constraints(rows: FloatArray, x0: FloatArray, n: int) -> FloatArray:
    """``x0`` with its coordinate rates changed least (2-norm) so that ``L x = 0``.

    A rolling constraint fixes the rates that go with given displacements
    (the rigid wheel rolls where it points), so an initial yaw alone is not
    a state the gear can have; the displacements are kept as given.
    """
    rates = rows[..., n : 2 * n]
    change = np.swapaxes(rates, -1, -2) @ np.linalg.solve(
        rates @ np.swapaxes(rates, -1, -2), rows @ x0[..., None])
    x = np.array(np.broadcast_to(x0, np.broadcast_shapes(x0.shape, rows.shape[:-2]
                                                         + x0.shape[-1:])))
    x[..., n : 2 * n] -= change[..., 0]
    return x


def _profile(profile: tuple[FloatArray, FloatArray] | None) -> LateralProfile | None:
    """The profile block, on an even grid at the samples' smallest spacing."""
    if profile is None:
        return None
    distance, offset = (np.asarray(v, dtype=float) for v in profile)
    if (distance.ndim != 1 or distance.shape != offset.shape or distance.size < 2
            or not np.all(np.isfinite(distance)) or not np.all(np.isfinite(offset))
            or distance[0] != 0.0 or np.any(np.diff(distance) <= 0.0)):
        raise ParameterError("runway_profile", "give increasing distances from 0 m and as "
                                               "many finite lateral offsets")
    spacing = float(np.min(np.diff(distance)))
    count = int(np.floor(distance[-1] / spacing)) + 1
    if count > 1_000_000:
        raise ParameterError("runway_profile", "over a million samples at its finest spacing")
    grid = np.arange(count) * spacing
    return LateralProfile(spacing=spacing, offsets=np.interp(grid, distance, offset))


def _barrier(barrier: Barrier, model: GearModel) -> CosineBarrier:
    """The barrier block; the tires' vertical springs must be given."""
    dual = model.dual
    if dual is None or dual.vertical_stiffness is None or dual.static_load is None:
        raise ParameterError("dual_wheels.vertical_stiffness",
                             "a barrier needs the tires' vertical_stiffness and static_load "
                             "in [dual_wheels]")
    return CosineBarrier(amplitude=0.025 * barrier.height_coefficient, width=barrier.width,
                         start=barrier.start)
