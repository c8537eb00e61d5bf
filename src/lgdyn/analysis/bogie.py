"""Seed 000's truck gear: its modes named by their kinetic energy, and the negative damping
each band tolerates.

Seed 000 ("Complex combinations of chatter and shimmy"): "Studies of this type help
to establish the amount of negative damping that can be tolerated by both the
chatter motion and the high frequency squeal motion of the landing gear.  Also
mode shapes and frequencies of the several low frequency chatter motions can be
established together with the margin of stability of each mode."  For a
:class:`~lgdyn.system.model.BlockModel` built on the
:class:`~lgdyn.components.structures.bogie.BogieTruck` (``examples/bogie_chatter.toml``):

* :func:`bogie_modes` gives every oscillatory root with its shape (the seven
  coordinates' complex amplitudes, normalised to the largest) and its kinetic
  energy shares over the groups of :data:`GROUPS`, each coordinate's rate weighted
  by the inertia that moves with it (``docs/bogie_chatter.md``; the inertial
  coupling of lateral and roll through the truck's depth below the pivot is left
  out of the shares, which only name the modes).  A mode is named by its largest
  group: ``fore-aft``, ``lateral``, ``roll``, ``yaw``, ``end bending``, or
  ``squeal in phase`` / ``squeal anti-phase`` when the two brakes' stationary parts
  hold the most (the sign of ``Re(beta_1 conj(beta_3))``).  The **stability margin**
  of a mode is its damping ratio ``-Re s/|s|`` (and its decay rate ``-Re s``).
* :func:`tolerable_negative_damping` finds the lining slope ``mu'`` (set on both
  brakes together) at which the least stable root of a frequency band crosses
  into the right half-plane, with the operating point solved again at every
  slope, and the negative damping ``g = -n N r_b^2 mu'`` of one brake there.  It
  scans ``slope_count`` slopes from 0 to ``lowest_slope`` and refines the first
  sign change by Brent's method to ``1e-10``; it can miss a loss and recovery of
  stability between two samples, and no dense-scan check of it is run for the truck
  (each slope costs an operating point; ``docs/bogie_chatter.md``).
* :func:`chatter_orbit` and :func:`orbit_floquet` test a parametric (Mathieu) resonance
  of the sideways modes driven by the chatter: the linearisation about the periodic
  orbit ``x(t) = x_0 + A Re(v e^{i omega t})`` (the chatter mode ``v`` at the operating
  point, fore-aft half amplitude ``A``, the speed held), its monodromy matrix by
  :func:`magnus_monodromy`, and each Floquet multiplier named by the kinetic energy of
  its eigenvector as :func:`bogie_modes` names a mode.  The orbit is the linear mode, so
  the Jacobian along it is right to first order in ``A`` (the principal tongue's width);
  the ``A^2`` terms it misses set the widths of the higher tongues.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from lgdyn.components.brakes.lining import BrakeLining
from lgdyn.components.excitation import TorquePulse
from lgdyn.components.tires.moreland_braking import MorelandBrakingTire
from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
from lgdyn.core.types import FloatArray
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.linear import LinearSystem
from lgdyn.system.model import BlockModel, Operating

#: The truck gear's coordinates, in the structure's order.
COORDINATES = ("fore_aft", "lateral", "roll", "end_bending", "yaw", "forward_wind_up",
               "aft_wind_up")
#: The groups a mode's kinetic energy is shared over.
GROUPS = ("fore-aft", "lateral", "roll", "end bending", "yaw", "forward brake", "aft brake")
#: Frequency bands [Hz]: seed 000's chatter (5-15 Hz, here everything under 60 Hz: the
#: truck's several low-frequency motions) and squeal (150-500 Hz, here above 150 Hz).
CHATTER_BAND = (0.0, 60.0)
SQUEAL_BAND = (150.0, np.inf)
FOUND = "found"
STABLE = "stable"
UNSTABLE = "unstable"


@dataclass(frozen=True)
class BogieParts:
    """Where the truck model keeps its parts: the block names."""

    gear: str = "gear"
    forward_tire: str = "forward_tire"
    aft_tire: str = "aft_tire"
    forward_lining: str = "forward_brake"
    aft_lining: str = "aft_brake"


@dataclass(frozen=True)
class BogieMode:
    """One oscillatory root: ``eigenvalue`` [1/s], its shape and energy shares."""

    eigenvalue: complex
    name: str
    shares: dict[str, float]
    shape: dict[str, complex]

    @property
    def frequency_hz(self) -> float:
        """Damped frequency [Hz]."""
        return float(abs(self.eigenvalue.imag) / (2.0 * np.pi))

    @property
    def damping_ratio(self) -> float:
        """``-Re s / |s|``: the mode's stability margin."""
        return float(-self.eigenvalue.real / abs(self.eigenvalue))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: root, frequency, damping ratio, name, shares, shape magnitudes and
        phases [deg]."""
        return {"root": [self.eigenvalue.real, self.eigenvalue.imag],
                "frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio,
                "name": self.name, "energy_shares": dict(self.shares),
                "shape_magnitude": {k: float(abs(v)) for k, v in self.shape.items()},
                "shape_phase_deg": {k: float(np.degrees(np.angle(v)))
                                    for k, v in self.shape.items()}}


def _value(model: BlockModel, path: str) -> float:
    return float(model.value(path))


def group_inertias(model: BlockModel, parts: BogieParts = BogieParts()) -> dict[str, float]:
    """The inertia weighing each coordinate's rate in the shares [kg or kg m^2]: the pivot's
    translations carry the strut, the truck and four tires; the roll and yaw the truck's
    and the tires' inertia about the pivot; the stators their polar inertia on their
    absolute rotation ``theta + s_i``."""
    gear, tire = parts.gear, parts.forward_tire

    def g(name: str) -> float:
        return _value(model, f"{gear}.{name}")

    tire_mass = 2.0 * _value(model, f"{tire}.mass")
    spacing = _value(model, f"{tire}.tire_spacing")
    turning = 2.0 * (_value(model, f"{tire}.diametral_inertia")
                     + 0.5 * tire_mass * 0.25 * spacing**2)
    depth = g("axle_depth")
    mass = g("strut_mass") + g("truck_mass") + 2.0 * tire_mass
    roll = (g("end_inertia") + g("truck_roll_inertia") + g("truck_mass") * depth**2
            + 2.0 * (turning + tire_mass * depth**2))
    yaw = (g("truck_yaw_inertia") + turning * 2.0
           + tire_mass * (g("forward_axle") ** 2 + g("aft_axle") ** 2))
    return {"fore-aft": mass, "lateral": mass, "roll": roll, "end bending": g("end_inertia"),
            "yaw": yaw, "forward brake": g("stator_inertia"), "aft brake": g("stator_inertia")}


def _name(shares: dict[str, float], shape: dict[str, complex]) -> str:
    top = max(shares, key=shares.__getitem__)
    brakes = shares["forward brake"] + shares["aft brake"]
    if brakes >= max(v for k, v in shares.items() if "brake" not in k):
        forward = shape["end_bending"] + shape["forward_wind_up"]
        aft = shape["end_bending"] + shape["aft_wind_up"]
        in_phase = (forward * np.conj(aft)).real >= 0.0
        return "squeal in phase" if in_phase else "squeal anti-phase"
    return top


def _energy_shares(rate: np.ndarray, weights: dict[str, float]) -> dict[str, float]:
    """Each group's share of the kinetic energy of the coordinates' rates ``rate`` (in
    :data:`COORDINATES`' order), the stators on their absolute rotation."""
    velocity = dict(zip(COORDINATES, rate, strict=True))
    absolute = {"fore-aft": velocity["fore_aft"], "lateral": velocity["lateral"],
                "roll": velocity["roll"], "end bending": velocity["end_bending"],
                "yaw": velocity["yaw"],
                "forward brake": velocity["end_bending"] + velocity["forward_wind_up"],
                "aft brake": velocity["end_bending"] + velocity["aft_wind_up"]}
    energy = {g: weights[g] * abs(absolute[g]) ** 2 for g in GROUPS}
    total = sum(energy.values())
    return {g: float(e / total) if total > 0.0 else 0.0 for g, e in energy.items()}


def bogie_modes(system: LinearSystem, model: BlockModel,
                parts: BogieParts = BogieParts()) -> tuple[BogieMode, ...]:
    """Every oscillatory root of ``system`` (positive imaginary part), by frequency."""
    names = system.state_names
    try:
        positions = [names.index(f"{parts.gear}.{c}") for c in COORDINATES]
        rates = [names.index(f"{parts.gear}.{c}_rate") for c in COORDINATES]
    except ValueError:
        raise ParameterError("parts.gear", f"no bogie_truck {parts.gear!r} among the states "
                                           f"{', '.join(names)}") from None
    weights = group_inertias(model, parts)
    values, vectors = np.linalg.eig(system.matrix)
    modes = []
    for k in np.argsort(values.imag):
        value = complex(values[k])
        if not value.imag > 1e-9 * abs(value):
            continue
        position = vectors[positions, k]
        shares = _energy_shares(vectors[rates, k], weights)
        reference = position[int(np.argmax(np.abs(position)))]
        shape = {c: complex(v / reference) for c, v in zip(COORDINATES, position, strict=True)}
        modes.append(BogieMode(eigenvalue=value, name=_name(shares, shape), shares=shares,
                               shape=shape))
    return tuple(modes)


def least_stable(modes: tuple[BogieMode, ...], band: tuple[float, float]) -> BogieMode:
    """The mode of ``band`` [Hz] with the largest real part."""
    inside = [m for m in modes if band[0] <= m.frequency_hz < band[1]]
    if not inside:
        raise ParameterError("band", f"no oscillatory root between {band[0]} and {band[1]} Hz")
    return max(inside, key=lambda m: m.eigenvalue.real)


@dataclass(frozen=True)
class BandMargin:
    """Result of :func:`tolerable_negative_damping` for one band at one speed."""

    band: tuple[float, float]
    slopes: np.ndarray
    growth_rates: np.ndarray
    critical_slope: float
    tolerable_damping: float
    mode: BogieMode | None
    status: str


def _slopes(model: BlockModel, slope: float, parts: BogieParts) -> BlockModel:
    return model.with_values({f"{parts.forward_lining}.friction_slope": slope,
                              f"{parts.aft_lining}.friction_slope": slope})


def modes_at(model: BlockModel, speed: float, slope: float | None = None,
             parts: BogieParts = BogieParts()) -> tuple[BogieMode, ...]:
    """The modes at the operating point at ``speed`` (with both linings' slope ``slope``
    where given), its adjusted parameters set."""
    varied = model if slope is None else _slopes(model, slope, parts)
    point = varied.operating_point(speed)
    adjusted = varied.with_values(point.parameters)
    return bogie_modes(adjusted.linearise(speed), adjusted, parts)


def tolerable_negative_damping(model: BlockModel, speed: float, band: tuple[float, float],
                               *, lowest_slope: float = -0.02, slope_count: int = 21,
                               parts: BogieParts = BogieParts()) -> BandMargin:
    """The slope at which the least stable root of ``band`` loses stability, and the
    negative damping ``g = -n N r_b^2 mu'`` of the forward brake there."""
    if not (np.isfinite(speed) and speed > 0.0):
        raise ParameterError("speed", "need a finite speed > 0 [m/s]")
    speed = float(speed)
    if not (np.isfinite(lowest_slope) and lowest_slope < 0.0):
        raise ParameterError("lowest_slope", "need a finite negative slope [s/m]")
    if slope_count < 3:
        raise ParameterError("slope_count", "need at least 3 slopes")
    slopes = np.linspace(0.0, lowest_slope, slope_count)

    def growth(slope: float) -> float:
        return least_stable(modes_at(model, speed, slope, parts), band).eigenvalue.real

    rates = np.array([growth(float(s)) for s in slopes])
    if rates[0] >= 0.0:
        return BandMargin(band, slopes, rates, np.nan, np.nan, None, UNSTABLE)
    crossing = np.flatnonzero(rates >= 0.0)
    if crossing.size == 0:
        return BandMargin(band, slopes, rates, np.nan, np.nan, None, STABLE)
    k = int(crossing[0])
    critical = bracketed_root(growth, float(slopes[k - 1]), float(slopes[k]), rtol=1e-10)
    varied = _slopes(model, critical, parts)
    point = varied.operating_point(speed)
    lining = parts.forward_lining
    clamp = float(point.parameters.get(f"{lining}.clamp_force",
                                       varied.value(f"{lining}.clamp_force")))
    damping = -(_value(model, f"{lining}.friction_faces") * clamp
                * _value(model, f"{lining}.friction_radius") ** 2 * critical)
    mode = least_stable(modes_at(model, speed, critical, parts), band)
    return BandMargin(band, slopes, rates, critical, damping, mode, FOUND)


def find_parts(model: BlockModel) -> BogieParts | None:
    """The parts of a model with one ``bogie_truck`` block (``None`` without one): the
    structure, and the tire blocks (``moreland_braking_tire`` or its footprint variant)
    and linings connected to its ports."""
    gears = [n for n, b in model.blocks.items() if type(b).type_name == "bogie_truck"]
    if len(gears) != 1:
        return None
    gear = gears[0]

    def at(port: str, kind: type) -> str | None:
        for source, target in model.connections:
            for mine, other in ((source, target), (target, source)):
                block = other.partition(".")[0]
                if mine == f"{gear}.{port}" and block in model.blocks \
                        and isinstance(model.blocks[block], kind):
                    return block
        return None

    names = (at("forward", MorelandBrakingTire), at("aft", MorelandBrakingTire),
             at("forward_stator", BrakeLining), at("aft_stator", BrakeLining))
    if any(name is None for name in names):
        return None
    forward_tire, aft_tire, forward_lining, aft_lining = names
    assert forward_tire and aft_tire and forward_lining and aft_lining
    return BogieParts(gear=gear, forward_tire=forward_tire, aft_tire=aft_tire,
                      forward_lining=forward_lining, aft_lining=aft_lining)


def name_modes(model: BlockModel, speed: float, eigenvalues: list[complex]
               ) -> list[str | None]:
    """A name for each of ``eigenvalues`` (those of ``lgdyn eig``, one of each conjugate
    pair): the :func:`bogie_modes` name of the nearest oscillatory root, within 1e-6 of
    its size; ``None`` for the real roots and for a model without a truck gear."""
    parts = find_parts(model)
    names: list[str | None] = [None] * len(eigenvalues)
    if parts is None:
        return names
    modes = modes_at(model, speed, parts=parts)
    for k, value in enumerate(eigenvalues):
        if abs(value.imag) <= 1e-9 * abs(value) or not modes:
            continue
        target = complex(value.real, abs(value.imag))
        nearest = min(modes, key=lambda m: abs(m.eigenvalue - target))
        if abs(nearest.eigenvalue - target) <= 1e-6 * abs(target):
            names[k] = nearest.name
    return names


def fixed_clamp(model: BlockModel, speed: float) -> BlockModel:
    """The model with the clamp forces of its braking point at ``speed`` [m/s] held (a
    stop at constant brake pressure), started from that point's states: from rest
    Newton's method finds the locked-wheel skid, the other steady state at these clamp
    forces (docs/bogie_chatter.md)."""
    point = model.operating_point(speed)
    fixed = model.with_values(point.parameters)
    guess = dict(zip(point.state_names, (float(v) for v in point.states), strict=True))
    return BlockModel(blocks=fixed.blocks, connections=fixed.connections,
                      operating=Operating(guess=guess))


def with_torque_pulse(model: BlockModel, moment: float, start: float, duration: float,
                      parts: BogieParts = BogieParts()) -> BlockModel:
    """The model with a brake-torque pulse on both axles (seed 000's Fig 11 excitation):
    ``+moment`` [N m] on each brake's stators, ``-moment`` on its wheel (the lining's
    torque raised), from ``start`` for ``duration`` [s].  ``moment = 0`` gives the same
    compiled kernel with no excitation."""
    blocks = dict(model.blocks)
    connections = list(model.connections)
    wheels = {"forward": _wheel_of(model, parts.forward_tire),
              "aft": _wheel_of(model, parts.aft_tire)}
    for axle, wheel in wheels.items():
        blocks[f"{axle}_pulse_stator"] = TorquePulse(moment=moment, start=start, duration=duration)
        blocks[f"{axle}_pulse_rotor"] = TorquePulse(moment=-moment, start=start, duration=duration)
        connections += [(f"{axle}_pulse_stator.moment", f"{parts.gear}.{axle}_stator.my"),
                        (f"{axle}_pulse_rotor.moment", f"{wheel}.spin_moment")]
    return BlockModel(blocks=blocks, connections=tuple(connections),
                      operating=model.operating)


def _wheel_of(model: BlockModel, tire: str) -> str:
    """The wheel block whose spin rate the tire ``tire`` reads."""
    for source, target in model.connections:
        if target == f"{tire}.spin_rate" and source.endswith(".spin_rate"):
            return source.partition(".")[0]
    raise ParameterError(tire, "no wheel drives this tire's spin_rate")


#: The gear's structural dampers (the brake rods' take-out damping is the brake's own).
STRUCTURAL_DAMPERS = ("fore_aft_damping", "end_bending_damping", "lateral_damping",
                      "roll_damping", "yaw_damping")


def halved_damping(model: BlockModel, slope: float, parts: BogieParts = BogieParts()
                   ) -> BlockModel:
    """Seed 000's Fig 11 conditions: every structural damper of the gear at half its value
    ("the system damping ... at about one half the expected value") and both linings'
    friction slope at ``slope`` [s/m] ("the negative damping from the brake lining ...
    set relatively high").  The take-out damping is kept: halved too, the anti-phase
    squeal's boundary ``g* = c_s`` falls below the lining's negative damping and that
    mode is unstable before any pulse (docs/bogie_chatter.md)."""
    values = {f"{parts.gear}.{k}": 0.5 * _value(model, f"{parts.gear}.{k}")
              for k in STRUCTURAL_DAMPERS}
    values |= {f"{parts.forward_lining}.friction_slope": slope,
               f"{parts.aft_lining}.friction_slope": slope}
    return model.with_values(values)


#: The groups that reflection in the truck's x-z plane reverses: a symmetric truck's
#: sideways motion.
SIDEWAYS = ("lateral", "roll", "yaw")


def magnus_monodromy(jacobians: Callable[[FloatArray], FloatArray], period: float,
                     steps: int) -> FloatArray:
    """The monodromy matrix ``Phi(T)`` of ``y' = J(t) y`` with ``J`` of period ``T``.

    The fourth-order Magnus integrator (Blanes, Casas, Oteo & Ros 2009, "The Magnus
    expansion and some of its applications", Phys. Rep. 470, sec. 5.2; Iserles & Norsett
    1999): on each of ``steps`` equal steps ``h``, ``J`` at the two Gauss-Legendre nodes
    ``t_1,2 = t_n + (1/2 -+ sqrt(3)/6) h`` and
    ``Phi_{n+1} = expm(h/2 (J_1 + J_2) + sqrt(3)/12 h^2 [J_2, J_1]) Phi_n``.  Exact for a
    constant ``J``; the exponential keeps it stable on stiff decaying roots.
    ``jacobians(times)`` gives ``J`` at an array of times, shape ``(len(times), n, n)``.
    """
    if not (np.isfinite(period) and period > 0.0):
        raise ParameterError("period", "need a finite period > 0 [s]")
    if steps < 1:
        raise ParameterError("steps", "need at least one step")
    h = period / steps
    starts = h * np.arange(steps)
    offset = np.sqrt(3.0) / 6.0
    nodes = np.column_stack((starts + (0.5 - offset) * h, starts + (0.5 + offset) * h))
    matrices = np.asarray(jacobians(nodes.ravel()), dtype=float)
    first, second = matrices[0::2], matrices[1::2]
    exponents = (0.5 * h * (first + second)
                 + np.sqrt(3.0) / 12.0 * h * h * (second @ first - first @ second))
    phi = np.eye(matrices.shape[-1])
    for step in scipy.linalg.expm(exponents):
        phi = step @ phi
    return phi


@dataclass(frozen=True)
class ChatterOrbit:
    """The chatter mode at an operating point, the speed held: the orbit's centre
    ``states`` (the full state), the kept states' indices ``free`` (all but the speed),
    the mode's ``eigenvalue`` and its eigenvector ``vector`` over the kept states, scaled
    to a fore-aft component of 1."""

    model: BlockModel
    speed: float
    states: np.ndarray
    free: np.ndarray
    state_names: tuple[str, ...]
    eigenvalue: complex
    vector: np.ndarray
    matrix: FloatArray
    evaluator: Evaluator
    parts: BogieParts

    @property
    def period(self) -> float:
        """The chatter's period ``2 pi / Im s`` [s]."""
        return float(2.0 * np.pi / abs(self.eigenvalue.imag))

    def orbit(self, amplitude: float, times: FloatArray) -> np.ndarray:
        """The full state at ``times`` on the orbit of fore-aft half amplitude
        ``amplitude`` [m], shape ``(N, len(times))``; the speed held."""
        ring = np.real(self.vector[:, None] * np.exp(1j * abs(self.eigenvalue.imag) * times))
        states = np.repeat(self.states[:, None], len(times), axis=1)
        states[self.free] += amplitude * ring
        return states

    def jacobians(self, amplitude: float, times: FloatArray) -> FloatArray:
        """The Jacobian over the kept states along the orbit, ``(len(times), n, n)``."""
        full = self.evaluator.linearise(self.orbit(amplitude, times)).matrix
        return np.asarray(full[:, self.free][:, :, self.free])


def chatter_orbit(model: BlockModel, speed: float, band: tuple[float, float] = (5.0, 10.0),
                  parts: BogieParts = BogieParts()) -> ChatterOrbit:
    """The fore-aft chatter mode of ``band`` [Hz] at the operating point at ``speed``
    [m/s], the speed held (the quasi-steady braking point: the deceleration's load on the
    strut kept, its change of speed left out)."""
    point = model.operating_point(speed)
    adjusted = model.with_values(point.parameters)
    evaluator = Evaluator(adjusted.diagram())
    names = evaluator.state_names
    held = names.index(f"{model.speed_block}.speed")
    free = np.array([k for k in range(len(names)) if k != held])
    states = np.asarray(point.states, dtype=float)
    full = np.asarray(evaluator.linearise(states).matrix)
    matrix = full[np.ix_(free, free)]
    kept = tuple(names[k] for k in free)
    system = LinearSystem(matrix=matrix, state_names=kept, constraint_count=0,
                          deflation_rate=np.zeros(()))
    chatter = [m for m in bogie_modes(system, adjusted, parts)
               if band[0] <= m.frequency_hz < band[1] and m.name == "fore-aft"]
    if not chatter:
        raise ParameterError("band", f"no fore-aft chatter mode between {band[0]} and "
                                     f"{band[1]} Hz at {speed} m/s")
    values, vectors = np.linalg.eig(matrix)
    k = int(np.argmin(np.abs(values - chatter[0].eigenvalue)))
    vector = vectors[:, k] / vectors[kept.index(f"{parts.gear}.fore_aft"), k]
    return ChatterOrbit(model=adjusted, speed=float(speed), states=states, free=free,
                        state_names=kept, eigenvalue=complex(values[k]), vector=vector,
                        matrix=matrix, evaluator=evaluator, parts=parts)


@dataclass(frozen=True)
class OrbitFloquet:
    """The Floquet multipliers about a chatter orbit of fore-aft half amplitude
    ``amplitude`` [m], by decreasing modulus; ``depth`` is the modulation depth of the
    tires' forward speed, the pivot's peak fore-aft velocity over the speed; each
    multiplier's ``names`` (its eigenvector's largest kinetic-energy group, as
    :func:`bogie_modes`) and ``sideways`` share (lateral, roll and yaw)."""

    amplitude: float
    depth: float
    period: float
    multipliers: np.ndarray
    names: tuple[str, ...]
    sideways: np.ndarray

    @property
    def growth_rates(self) -> FloatArray:
        """``ln|mu| / T`` [1/s] of each multiplier."""
        with np.errstate(divide="ignore"):
            return np.log(np.abs(self.multipliers)) / self.period

    def least_stable(self, sideways: bool = True) -> int:
        """Index of the largest multiplier whose eigenvector is mostly sideways (or mostly
        not)."""
        chosen = np.flatnonzero((self.sideways > 0.5) == sideways)
        if chosen.size == 0:
            raise ParameterError("sideways", "no multiplier of that kind")
        return int(chosen[np.argmax(np.abs(self.multipliers[chosen]))])


def orbit_floquet(orbit: ChatterOrbit, amplitude: float, steps: int = 128) -> OrbitFloquet:
    """The monodromy about ``orbit`` at fore-aft half amplitude ``amplitude`` [m] over one
    chatter period (``steps`` Magnus steps, two Jacobians each, one batched NumPy
    linearisation) and its multipliers, named."""
    period = orbit.period
    phi = magnus_monodromy(lambda times: orbit.jacobians(amplitude, times), period, steps)
    values, vectors = np.linalg.eig(phi)
    order = np.argsort(-np.abs(values))
    values, vectors = values[order], vectors[:, order]
    names = orbit.state_names
    gear = orbit.parts.gear
    rates = [names.index(f"{gear}.{c}_rate") for c in COORDINATES]
    weights = group_inertias(orbit.model, orbit.parts)
    labels, sideways = [], []
    for k in range(len(values)):
        shares = _energy_shares(vectors[rates, k], weights)
        labels.append(_name(shares, {c: complex(v) for c, v in
                                     zip(COORDINATES, vectors[rates, k], strict=True)}))
        sideways.append(sum(shares[g] for g in SIDEWAYS))
    depth = abs(amplitude * orbit.eigenvalue.imag) / orbit.speed
    return OrbitFloquet(amplitude=float(amplitude), depth=float(depth), period=period,
                        multipliers=values, names=tuple(labels), sideways=np.array(sideways))
